#include <shatter/material/material_parameters.h>

#include <algorithm>
#include <cmath>

using namespace dealii;

namespace shatter
{
  namespace Material
  {
    double
    MaterialParameters::p_wave_speed() const
    {
      return std::sqrt((lambda() + 2 * shear_modulus()) / density);
    }

    namespace
    {
      /** The subsections of the visco-elasto-plastic model's parts:
       *  Johnson-Cook, Thermal, Mie-Gruneisen, Artificial viscosity,
       *  Lemaitre, Johnson-Cook fracture. */
      void
      declare_model_parts(ParameterHandler &prm)
      {
        prm.enter_subsection("Johnson-Cook");
        prm.declare_entry("A",
                          "0",
                          Patterns::Double(0),
                          "Yield stress A [Pa].");
        prm.declare_entry("B",
                          "0",
                          Patterns::Double(0),
                          "Hardening modulus B [Pa].");
        prm.declare_entry("n",
                          "1",
                          Patterns::Double(0),
                          "Hardening exponent n [-].");
        prm.declare_entry("C",
                          "0",
                          Patterns::Double(0),
                          "Strain-rate coefficient C [-].");
        prm.declare_entry("Reference strain rate",
                          "1",
                          Patterns::Double(0),
                          "Reference plastic strain rate [1/s].");
        prm.declare_entry("m",
                          "1",
                          Patterns::Double(0),
                          "Thermal softening exponent m [-].");
        prm.leave_subsection();

        prm.enter_subsection("Thermal");
        prm.declare_entry("Specific heat",
                          "0",
                          Patterns::Double(0),
                          "Specific heat c [J/(kg K)].");
        prm.declare_entry("Taylor-Quinney coefficient",
                          "0.9",
                          Patterns::Double(0, 1),
                          "Fraction eta_e of plastic work turned into heat [-] "
                          "(0.9, paper eq. 6).");
        prm.declare_entry(
          "Initial temperature",
          "293.15",
          Patterns::Double(0),
          "Initial and Johnson-Cook reference temperature [K].");
        prm.declare_entry("Melting temperature",
                          "1e9",
                          Patterns::Double(0),
                          "Melting temperature T_m of Johnson-Cook [K].");
        prm.leave_subsection();

        prm.enter_subsection("Mie-Gruneisen");
        prm.declare_entry("Bulk sound speed",
                          "0",
                          Patterns::Double(0),
                          "c0 of the Hugoniot U_s = c0 + s u_p [m/s].");
        prm.declare_entry("Hugoniot slope",
                          "0",
                          Patterns::Double(0),
                          "s of the Hugoniot U_s = c0 + s u_p [-].");
        prm.declare_entry("Gruneisen parameter",
                          "0",
                          Patterns::Double(0),
                          "Gamma_0 (Gamma rho = Gamma_0 rho_0) [-].");
        prm.leave_subsection();

        prm.enter_subsection("Artificial viscosity");
        prm.declare_entry("Linear coefficient",
                          "0.06",
                          Patterns::Double(0),
                          "Q1 (LS-DYNA default 0.06) [-].");
        prm.declare_entry("Quadratic coefficient",
                          "1.5",
                          Patterns::Double(0),
                          "Q2 (LS-DYNA default 1.5) [-].");
        prm.declare_entry(
          "Linear term in expansion",
          "false",
          Patterns::Bool(),
          "The linear term Q1 rho l c |tr D| acts in "
          "expansion as well as in compression (Abaqus/"
          "Explicit's linear bulk viscosity b1): it damps "
          "the ringing of the highest mesh frequencies "
          "behind release waves. false: compression only "
          "(LS-DYNA's q). The quadratic term acts in "
          "compression only. Never in cracked brittle material (it "
          "would glue the fragments).");
        prm.leave_subsection();

        prm.enter_subsection("Lemaitre");
        prm.declare_entry(
          "Threshold plastic strain",
          "0",
          Patterns::Double(0),
          "epsilon_D: damage grows beyond this plastic strain [-].");
        prm.declare_entry("Damage strength",
                          "1e6",
                          Patterns::Double(0),
                          "S of dphi = (Y/S)^s depsilon_p [Pa].");
        prm.declare_entry("Damage exponent",
                          "1",
                          Patterns::Double(0),
                          "s of dphi = (Y/S)^s depsilon_p [-].");
        prm.declare_entry("Critical damage",
                          "0.3",
                          Patterns::Double(0, 1),
                          "phi_c: the element fails at this damage [-].");
        prm.leave_subsection();

        prm.enter_subsection("Johnson-Cook fracture");
        for (unsigned int k = 1; k <= 5; ++k)
          prm.declare_entry("D" + std::to_string(k),
                            "0",
                            Patterns::Double(),
                            "Johnson-Cook fracture constant D" +
                              std::to_string(k) + " [-].");
        prm.leave_subsection();
      }

      /** The subsection Brittle: the smeared-crack model and spall. */
      void
      declare_brittle(ParameterHandler &prm)
      {
        prm.enter_subsection("Brittle");
        prm.declare_entry("Tensile strength",
                          "0",
                          Patterns::Double(0),
                          "Median tensile strength sigma_t [Pa] of the "
                          "smeared-crack model (doc/theory.md section 7.6): a "
                          "crack starts where the maximum principal effective "
                          "stress (or the Mohr-Coulomb stress, with a "
                          "'Compressive strength') reaches the element's "
                          "strength, softens with the fracture energy and "
                          "leaves cracked material that carries compression "
                          "and friction; 0: no crack model (spall only, for "
                          "metals).");
        prm.declare_entry(
          "Spall pressure",
          "0",
          Patterns::Double(0),
          "Only without a 'Tensile strength': the element fails "
          "at once when the pressure falls below minus this "
          "[Pa] (spall of metals); 0: no spall criterion.");
        prm.declare_entry("Weibull modulus",
                          "0",
                          Patterns::Double(0),
                          "Weibull modulus m_w of the per-element strength; 0: "
                          "the same strength everywhere [-].");
        prm.declare_entry(
          "Weibull volume",
          "0",
          Patterns::Double(0),
          "Volume V_0 at which 'Tensile strength' is the median "
          "[m^3]: an element of volume V_e gets the median "
          "sigma_t (V_0/V_e)^(1/m_w) (weakest-link size "
          "effect); 0: no size effect.");
        prm.declare_entry("Seed",
                          "1",
                          Patterns::Integer(0),
                          "Seed of the per-element strengths.");
        prm.declare_entry("Fracture energy",
                          "0",
                          Patterns::Double(0),
                          "G_f [J/m^2]: energy dissipated per unit crack area "
                          "(crack band: the softening strain is 2 G_f / (h "
                          "sigma_e), h the element's width across the crack). "
                          "0: from 'Fracture toughness'. One of the two is "
                          "required with a tensile strength.");
        prm.declare_entry("Fracture toughness",
                          "0",
                          Patterns::Double(0),
                          "K_IC [Pa m^0.5]; G_f = K_IC^2 (1 - nu^2) / E when "
                          "'Fracture energy' is 0.");
        prm.declare_entry("Compressive strength",
                          "0",
                          Patterns::Double(0),
                          "Uniaxial compressive strength f_c [Pa]: cracks also "
                          "start where sigma_1 - (sigma_t/f_c) sigma_3 reaches "
                          "the strength (Mohr-Coulomb with a tension cut-off); "
                          "0: tension only.");
        prm.declare_entry("Crack speed ratio",
                          "0.4",
                          Patterns::Double(0, 1),
                          "Cracks cross an element at this fraction of the "
                          "Rayleigh wave speed: the damage rate is at most "
                          "v_c / h (the rate effect of dynamic fragmentation); "
                          "0: no limit [-].");
        prm.declare_entry("Friction coefficient",
                          "0.6",
                          Patterns::Double(0),
                          "Coulomb friction mu of closed cracks: on the crack "
                          "plane of a cracked element the shear traction of "
                          "its compressive stress is at most mu times the "
                          "normal pressure [-].");
        prm.declare_entry(
          "Erosion strain",
          "0.2",
          Patterns::Double(0),
          "A fully cracked element is eroded (removed; its nodes "
          "become particles when all their elements are) when a "
          "principal strain of its elastic-equivalent strain "
          "reaches this in magnitude: its crack has opened by "
          "this fraction of its width, or the rubble is crushed "
          "by it; also when it inverts [-].");
        prm.declare_entry(
          "Erosion time step ratio",
          "0.1",
          Patterns::Double(0, 1),
          "A fully cracked element whose stable step falls below "
          "this fraction of the scene's initial step is eroded "
          "(crushed rubble); 0: off [-].");
        prm.leave_subsection();
      }
    } // namespace

    void
    MaterialParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Model",
                        "",
                        Patterns::Anything(),
                        "Constitutive model (the element kernel). hypoelastic: "
                        "isotropic hypoelasticity, the whole stress by the "
                        "Truesdell rate (paper eq. 5 without plasticity and "
                        "damage); it takes none of the entries below from "
                        "Strength on. visco-elasto-plastic: the paper's "
                        "finite-strain visco-elasto-plastic damage model "
                        "(section 3.4.2, eqs. 5-8): the deviatoric stress by "
                        "the Truesdell rate with the Plasticity, Damage and "
                        "Temperature chosen below, the pressure from the "
                        "Equation of state (or p = -K ln J), the Artificial "
                        "viscosity, and Strength = none for a fluid. "
                        "Required, no default.");
      prm.declare_entry("Density",
                        "",
                        Patterns::Anything(),
                        "Reference density rho_0 [kg/m^3], > 0. Required.");
      prm.declare_entry(
        "Strength",
        "elastic",
        Patterns::Selection("elastic|none"),
        "elastic: a solid, whose deviatoric stress follows the "
        "shear modulus from Young's modulus and Poisson's ratio "
        "(and the plasticity and damage chosen). none: a "
        "strength-free (hydrodynamic) material, a fluid under "
        "shock: no deviatoric stress, the pressure from the "
        "equation of state alone; needs Equation of state = "
        "mie-gruneisen, and neither the elastic constants nor "
        "Plasticity nor Damage.");
      prm.declare_entry("Young's modulus",
                        "",
                        Patterns::Anything(),
                        "Young's modulus E [Pa], > 0. Required with Strength "
                        "= elastic.");
      prm.declare_entry("Poisson's ratio",
                        "",
                        Patterns::Anything(),
                        "Poisson's ratio nu [-], -1 < nu < 0.5. Required with "
                        "Strength = elastic.");
      prm.declare_entry("Plasticity",
                        "none",
                        Patterns::Selection("none|johnson-cook"),
                        "none, or johnson-cook: J2 plasticity with the "
                        "Johnson-Cook flow stress (subsection Johnson-Cook), "
                        "radial return on the Truesdell-updated effective "
                        "deviatoric stress.");
      prm.declare_entry("Equation of state",
                        "none",
                        Patterns::Selection("none|mie-gruneisen"),
                        "Pressure of the hydrodynamic model (paper eq. 8): "
                        "mie-gruneisen (subsection Mie-Gruneisen), or none: "
                        "p = -K ln J when any other part of the hydrodynamic "
                        "model is on (with Model = hypoelastic alone the full "
                        "stress follows the Truesdell rate).");
      prm.declare_entry("Damage",
                        "",
                        Patterns::List(
                          Patterns::Selection("lemaitre|johnson-cook|brittle")),
                        "Damage and failure criteria, any of: lemaitre "
                        "(damage phi on the effective stress, fails at the "
                        "critical damage), johnson-cook (cumulative fracture "
                        "strain, fails at 1), brittle (maximum principal "
                        "stress or spall pressure). Empty: no failure.");
      prm.declare_entry("Temperature",
                        "false",
                        Patterns::Bool(),
                        "Adiabatic heating by plastic work (paper eq. 6) and "
                        "Johnson-Cook thermal softening (subsection Thermal).");
      prm.declare_entry("Artificial viscosity",
                        "false",
                        Patterns::Bool(),
                        "von Neumann-Richtmyer bulk viscosity q in "
                        "compression (subsection Artificial viscosity), in "
                        "the stress, the energy and the time step.");

      declare_model_parts(prm);
      declare_brittle(prm);
    }

    namespace
    {
      double
      required_double(ParameterHandler            &prm,
                      const Parameters::InputFile &input,
                      const std::string           &path,
                      const std::string           &entry,
                      const double                 lower,
                      const double                 upper,
                      const std::string           &range)
      {
        const std::string s = prm.get(entry);
        if (s.empty())
          Parameters::throw_entry_error(input,
                                        path,
                                        entry,
                                        "required; accepted: " + range);
        double value = 0;
        try
          {
            value = Utilities::string_to_double(s);
          }
        catch (...)
          {
            Parameters::throw_entry_error(
              input,
              path,
              entry,
              "'" + s + "' is not a number; accepted: " + range);
          }
        if (!(value > lower && value < upper))
          Parameters::throw_entry_error(input,
                                        path,
                                        entry,
                                        "value " + s +
                                          " out of range; accepted: " + range);
        return value;
      }
    } // namespace

    void
    MaterialParameters::parse_parameters(ParameterHandler            &prm,
                                         const Parameters::InputFile &input,
                                         const std::string           &path)
    {
      model = Parameters::get_required_selection(
        prm, input, path, "Model", "hypoelastic|visco-elasto-plastic");
      const double inf = std::numeric_limits<double>::infinity();
      density          = required_double(
        prm, input, path, "Density", 0, inf, "a density > 0 [kg/m^3]");
      strength = prm.get("Strength") == "elastic";
      if (strength)
        {
          youngs_modulus = required_double(
            prm, input, path, "Young's modulus", 0, inf, "a modulus > 0 [Pa]");
          poissons_ratio = required_double(
            prm, input, path, "Poisson's ratio", -1, 0.5, "-1 < nu < 0.5");
        }
      else
        for (const std::string entry : {"Young's modulus", "Poisson's ratio"})
          if (!prm.get(entry).empty())
            Parameters::throw_entry_error(
              input,
              path,
              entry,
              "a strength-free material (Strength = "
              "none) has no elastic constants: its "
              "pressure comes from the equation of "
              "state; remove the entry, or set "
              "Strength = elastic");

      plasticity        = prm.get("Plasticity") == "johnson-cook";
      eos               = prm.get("Equation of state") == "mie-gruneisen";
      thermal           = prm.get_bool("Temperature");
      viscosity         = prm.get_bool("Artificial viscosity");
      const auto damage = Parameters::parse_names(prm.get("Damage"));
      auto       has    = [&](const std::string &d) {
        return std::find(damage.begin(), damage.end(), d) != damage.end();
      };
      lemaitre    = has("lemaitre");
      jc_fracture = has("johnson-cook");
      brittle     = has("brittle");

      auto positive = [&](const std::string &sub,
                          const std::string &entry,
                          const double       value,
                          const std::string &why) {
        if (!(value > 0))
          Parameters::throw_entry_error(input,
                                        path + "/" + sub,
                                        entry,
                                        "must be > 0 " + why);
      };

      prm.enter_subsection("Johnson-Cook");
      johnson_cook = {prm.get_double("A"),
                      prm.get_double("B"),
                      prm.get_double("n"),
                      prm.get_double("C"),
                      prm.get_double("Reference strain rate"),
                      prm.get_double("m")};
      prm.leave_subsection();
      if (plasticity)
        {
          positive("Johnson-Cook",
                   "A",
                   johnson_cook.A,
                   "with Plasticity = johnson-cook");
          positive("Johnson-Cook",
                   "Reference strain rate",
                   johnson_cook.reference_strain_rate,
                   "[1/s]");
        }

      prm.enter_subsection("Thermal");
      thermal_parameters = {prm.get_double("Specific heat"),
                            prm.get_double("Taylor-Quinney coefficient"),
                            prm.get_double("Initial temperature"),
                            prm.get_double("Melting temperature")};
      prm.leave_subsection();
      if (thermal)
        {
          positive("Thermal",
                   "Specific heat",
                   thermal_parameters.specific_heat,
                   "with Temperature = true [J/(kg K)]");
          if (!(thermal_parameters.melting_temperature >
                thermal_parameters.initial_temperature))
            Parameters::throw_entry_error(
              input,
              path + "/Thermal",
              "Melting temperature",
              "must exceed 'Initial temperature' [K]");
        }

      prm.enter_subsection("Mie-Gruneisen");
      mie_gruneisen = {prm.get_double("Bulk sound speed"),
                       prm.get_double("Hugoniot slope"),
                       prm.get_double("Gruneisen parameter")};
      prm.leave_subsection();
      if (eos)
        positive("Mie-Gruneisen",
                 "Bulk sound speed",
                 mie_gruneisen.c0,
                 "with Equation of state = mie-gruneisen [m/s]");

      prm.enter_subsection("Artificial viscosity");
      viscosity_parameters = {prm.get_double("Linear coefficient"),
                              prm.get_double("Quadratic coefficient"),
                              prm.get_bool("Linear term in expansion")};
      prm.leave_subsection();

      prm.enter_subsection("Lemaitre");
      lemaitre_parameters = {prm.get_double("Threshold plastic strain"),
                             prm.get_double("Damage strength"),
                             prm.get_double("Damage exponent"),
                             prm.get_double("Critical damage")};
      prm.leave_subsection();
      if (lemaitre)
        {
          positive("Lemaitre",
                   "Damage strength",
                   lemaitre_parameters.S,
                   "[Pa]");
          positive("Lemaitre",
                   "Critical damage",
                   lemaitre_parameters.critical_damage,
                   "");
        }

      prm.enter_subsection("Johnson-Cook fracture");
      for (unsigned int k = 0; k < 5; ++k)
        jc_fracture_parameters.D[k] =
          prm.get_double("D" + std::to_string(k + 1));
      prm.leave_subsection();

      parse_brittle(prm, input, path);
      check_parts(prm, input, path);
    }

    void
    MaterialParameters::parse_brittle(ParameterHandler            &prm,
                                      const Parameters::InputFile &input,
                                      const std::string           &path)
    {
      prm.enter_subsection("Brittle");
      brittle_parameters        = {prm.get_double("Tensile strength"),
                                   prm.get_double("Spall pressure"),
                                   prm.get_double("Weibull modulus"),
                                   static_cast<unsigned int>(prm.get_integer("Seed"))};
      auto &b                   = brittle_parameters;
      b.weibull_volume          = prm.get_double("Weibull volume");
      b.fracture_energy         = prm.get_double("Fracture energy");
      const double K_IC         = prm.get_double("Fracture toughness");
      b.compressive_strength    = prm.get_double("Compressive strength");
      b.crack_speed_ratio       = prm.get_double("Crack speed ratio");
      b.friction                = prm.get_double("Friction coefficient");
      b.erosion_strain          = prm.get_double("Erosion strain");
      b.erosion_time_step_ratio = prm.get_double("Erosion time step ratio");
      prm.leave_subsection();
      if (b.fracture_energy == 0 && K_IC > 0)
        b.fracture_energy =
          K_IC * K_IC * (1 - poissons_ratio * poissons_ratio) / youngs_modulus;
      if (brittle && !(b.tensile_strength > 0) && !(b.spall_pressure > 0))
        Parameters::throw_entry_error(
          input,
          path + "/Brittle",
          "Tensile strength",
          "Damage = brittle needs a 'Tensile strength' > 0 "
          "(crack model) or a 'Spall pressure' > 0 [Pa] "
          "(instant spall failure)");
      if (brittle && b.cracking())
        {
          if (!(b.fracture_energy > 0))
            Parameters::throw_entry_error(
              input,
              path + "/Brittle",
              "Fracture energy",
              "a tensile strength needs the fracture "
              "energy: 'Fracture energy' G_f > 0 [J/m^2] "
              "or 'Fracture toughness' K_IC > 0 [Pa m^0.5]");
          if (b.spall_pressure > 0)
            Parameters::throw_entry_error(
              input,
              path + "/Brittle",
              "Spall pressure",
              "with a 'Tensile strength' the crack model "
              "takes hydrostatic tension too; accepted: 0 "
              "(or no tensile strength, for spall alone)");
          if (b.compressive_strength > 0 &&
              !(b.compressive_strength > b.tensile_strength))
            Parameters::throw_entry_error(
              input,
              path + "/Brittle",
              "Compressive strength",
              "must exceed the tensile strength, or 0 "
              "(tension only) [Pa]");
          if (!(b.erosion_strain > 0))
            Parameters::throw_entry_error(input,
                                          path + "/Brittle",
                                          "Erosion strain",
                                          "must be > 0 [-]");
          if (plasticity)
            Parameters::throw_entry_error(
              input,
              path,
              "Plasticity",
              "the crack model (Brittle/Tensile strength "
              "> 0) is for elastic-brittle materials; "
              "accepted: none");
        }
    }

    void
    MaterialParameters::check_parts(ParameterHandler            &prm,
                                    const Parameters::InputFile &input,
                                    const std::string           &path)
    {
      if (!strength)
        {
          if (!eos)
            Parameters::throw_entry_error(
              input,
              path,
              "Equation of state",
              "Strength = none takes its pressure from "
              "the equation of state; accepted: "
              "mie-gruneisen");
          if (plasticity)
            Parameters::throw_entry_error(
              input,
              path,
              "Plasticity",
              "a strength-free material (Strength = none) "
              "has no yield stress; accepted: none");
          if (can_fail())
            Parameters::throw_entry_error(
              input,
              path,
              "Damage",
              "a strength-free material (Strength = none) "
              "has no damage or failure criteria; "
              "accepted: empty");
          // The reference state of the EOS: K = rho_0 c_0^2, G = 0.
          youngs_modulus = 0;
          poissons_ratio = 0.5;
        }
      if (model == "hypoelastic")
        {
          // The hypoelastic kernel has none of the model's parts: a part
          // asked for would be ignored without a word.
          std::vector<std::string> parts;
          if (!strength)
            parts.emplace_back("Strength = none");
          if (plasticity)
            parts.emplace_back("Plasticity = johnson-cook");
          if (eos)
            parts.emplace_back("Equation of state = mie-gruneisen");
          if (can_fail())
            parts.emplace_back("Damage = " + prm.get("Damage"));
          if (thermal)
            parts.emplace_back("Temperature = true");
          if (viscosity)
            parts.emplace_back("Artificial viscosity = true");
          if (!parts.empty())
            {
              std::string list;
              for (const auto &p : parts)
                list += (list.empty() ? "" : ", ") + p;
              Parameters::throw_entry_error(
                input,
                path,
                "Model",
                "'hypoelastic' has no plasticity, equation of state, damage, "
                "temperature or artificial viscosity, but the material sets " +
                  list +
                  "; accepted: visco-elasto-plastic (the paper's model, "
                  "with these parts), or hypoelastic without them");
            }
        }
      if ((lemaitre || jc_fracture) && !plasticity)
        Parameters::throw_entry_error(input,
                                      path,
                                      "Damage",
                                      "lemaitre and johnson-cook damage grow "
                                      "with plastic strain: they need "
                                      "Plasticity = johnson-cook");
    }
  } // namespace Material
} // namespace shatter
