/**
 * @file
 * Parameters of one material (subsection "Material NAME").
 */
#ifndef shatter_material_material_parameters_h
#define shatter_material_material_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <shatter/base/parameters.h>

#include <cmath>
#include <string>

namespace shatter
{
  namespace Material
  {
    /**
     * Elastic constants and the constitutive model of a material, SI units.
     * The model names the kernel variant (see time/kernel_factory.cc).
     */
    /** Johnson-Cook flow stress (subsection "Johnson-Cook"). */
    struct JohnsonCookParameters
    {
      double A, B, n, C, reference_strain_rate, m;
    };

    /** Temperature (eq. 6, subsection "Thermal"). */
    struct ThermalParameters
    {
      double specific_heat;       ///< c [J/(kg K)]
      double taylor_quinney;      ///< eta_e [-], 0.9 in the paper
      double initial_temperature; ///< T_0 [K], also the reference T_r
      double melting_temperature; ///< T_m [K]
    };

    /** Mie-Grueneisen EOS with a linear U_s-u_p Hugoniot (eq. 8). */
    struct MieGruneisenParameters
    {
      double c0;     ///< bulk sound speed [m/s]
      double s;      ///< slope of U_s(u_p) [-]
      double gamma0; ///< Grueneisen parameter [-]
    };

    /** von Neumann-Richtmyer artificial bulk viscosity (LS-DYNA form). */
    struct ViscosityParameters
    {
      double linear;    ///< Q1 [-]
      double quadratic; ///< Q2 [-]
      /** The linear term acts in expansion too (Abaqus/Explicit's b1). */
      bool expansion = false;
    };

    /** Lemaitre damage on the effective stress. */
    struct LemaitreParameters
    {
      double threshold_plastic_strain; ///< epsilon_D [-]
      double S;                        ///< damage strength [Pa]
      double exponent;                 ///< s [-]
      double critical_damage;          ///< phi_c [-]
    };

    /** Johnson-Cook fracture strain D1..D5. */
    struct JohnsonCookFractureParameters
    {
      double D[5];
    };

    /**
     * Brittle failure (subsection "Brittle"): with a tensile strength, the
     * smeared rotating-crack model of material/hydrodynamic.h (crack band
     * softening with the fracture energy, crack-speed limited damage,
     * unilateral and frictional cracked material, kinematic erosion); with
     * only a spall pressure, instant failure in hydrostatic tension.
     */
    struct BrittleParameters
    {
      double       tensile_strength; ///< sigma_t: median strength [Pa]
      double       spall_pressure;   ///< p_min > 0: fail when p < -p_min [Pa]
      double       weibull_modulus;  ///< m_w; 0: no scatter
      unsigned int seed;
      /** V_0 of sigma_e = sigma_t (V_0 / V_e)^(1/m_w); 0: no size effect [m^3].
       */
      double weibull_volume  = 0;
      double fracture_energy = 0; ///< G_f [J/m^2] (from K_IC if 0)
      double compressive_strength =
        0; ///< f_c of the Mohr-Coulomb part [Pa]; 0: none
      double crack_speed_ratio = 0; ///< v_c / c_R; 0: no limit [-]
      double friction          = 0; ///< Coulomb friction of closed cracks [-]
      double erosion_strain =
        0.2; ///< kinematic erosion of cracked material [-]
      double erosion_time_step_ratio =
        0.1; ///< of the initial step, cracked material [-]
      /** The smeared-crack model is on (a tensile strength is given). */
      bool
      cracking() const
      {
        return tensile_strength > 0;
      }
    };

    struct MaterialParameters
    {
      std::string name;
      /** Constitutive model: "hypoelastic" (Truesdell rate, eq. 5) or
       *  "visco-elasto-plastic" (the paper's model, eqs. 5-8, with the
       *  parts below). */
      std::string model;

      /** Optional parts of the paper's hydrodynamic model (section 3.4.2). */
      bool                          plasticity  = false; ///< Johnson-Cook
      bool                          thermal     = false; ///< eq. 6
      bool                          eos         = false; ///< Mie-Grueneisen
      bool                          viscosity   = false;
      bool                          lemaitre    = false;
      bool                          jc_fracture = false;
      bool                          brittle     = false;
      JohnsonCookParameters         johnson_cook;
      ThermalParameters             thermal_parameters;
      MieGruneisenParameters        mie_gruneisen;
      ViscosityParameters           viscosity_parameters;
      LemaitreParameters            lemaitre_parameters;
      JohnsonCookFractureParameters jc_fracture_parameters;
      BrittleParameters             brittle_parameters;

      /** Any of the damage and failure criteria. */
      bool
      can_fail() const
      {
        return lemaitre || jc_fracture || brittle;
      }
      /** The smeared-crack brittle model (a kernel variant). */
      bool
      cracking() const
      {
        return brittle && brittle_parameters.cracking();
      }
      /** Rayleigh wave speed c_R (Viktorov's approximation) [m/s]. */
      double
      rayleigh_speed() const
      {
        const double nu = poissons_ratio;
        return (0.862 + 1.14 * nu) / (1 + nu) *
               std::sqrt(shear_modulus() / density);
      }
      /** The paper's visco-elasto-plastic model (the hydrodynamic
       *  kernel: deviator and pressure apart), not plain hypoelasticity. */
      bool
      hydrodynamic() const
      {
        return model == "visco-elasto-plastic";
      }
      /**
       * A solid (Strength = elastic), or a strength-free material
       * (Strength = none): no shear modulus, the bulk modulus that of the
       * equation of state's reference state, rho_0 c_0^2.
       */
      bool strength = true;
      /** Reference density rho_0 [kg/m^3]. */
      double density;
      /** Young's modulus E [Pa] (0 without strength). */
      double youngs_modulus;
      /** Poisson's ratio nu [-], -1 < nu < 0.5 (0.5 without strength). */
      double poissons_ratio;

      /** Shear modulus G = E / (2 (1 + nu)) [Pa] (0 without strength). */
      double
      shear_modulus() const
      {
        return strength ? youngs_modulus / (2 * (1 + poissons_ratio)) : 0.;
      }
      /** Lame's first parameter lambda = E nu / ((1 + nu)(1 - 2 nu)) [Pa]
       *  (K without strength). */
      double
      lambda() const
      {
        return strength ? youngs_modulus * poissons_ratio /
                            ((1 + poissons_ratio) * (1 - 2 * poissons_ratio)) :
                          bulk_modulus();
      }
      /** Bulk modulus K = E / (3 (1 - 2 nu)) [Pa] (rho_0 c_0^2 without
       *  strength). */
      double
      bulk_modulus() const
      {
        return strength ? youngs_modulus / (3 * (1 - 2 * poissons_ratio)) :
                          density * mie_gruneisen.c0 * mie_gruneisen.c0;
      }
      /** Dilatational wave speed c_p = sqrt((lambda + 2G)/rho_0) [m/s]. */
      double
      p_wave_speed() const;

      /** Declare the entries of the current subsection. */
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      /** Parse and check the current subsection, named @p path. */
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input,
                       const std::string           &path);

    private:
      /** parse_parameters(): the subsection Brittle and its checks. */
      void
      parse_brittle(dealii::ParameterHandler    &prm,
                    const Parameters::InputFile &input,
                    const std::string           &path);
      /** parse_parameters(): the parts against each other and against
       *  the Model (a part the kernel would ignore is an error). */
      void
      check_parts(dealii::ParameterHandler    &prm,
                  const Parameters::InputFile &input,
                  const std::string           &path);
    };
  } // namespace Material
} // namespace shatter

#endif
