/**
 * @file
 * Parameters of one material (subsection "Material NAME").
 */
#ifndef shatter_material_material_parameters_h
#define shatter_material_material_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <shatter/base/parameters.h>

#include <string>

namespace shatter
{
  namespace Material
  {
    /**
     * Elastic constants and the constitutive model of a material, SI units.
     * The model names the kernel variant (see time/kernel_factory.cc).
     */
    struct MaterialParameters
    {
      std::string name;
      /** Constitutive model: "hypoelastic" (Truesdell rate, eq. 5). */
      std::string model;
      /** Reference density rho_0 [kg/m^3]. */
      double density;
      /** Young's modulus E [Pa]. */
      double youngs_modulus;
      /** Poisson's ratio nu [-], -1 < nu < 0.5. */
      double poissons_ratio;

      /** Shear modulus G = E / (2 (1 + nu)) [Pa]. */
      double
      shear_modulus() const
      {
        return youngs_modulus / (2 * (1 + poissons_ratio));
      }
      /** Lame's first parameter lambda = E nu / ((1 + nu)(1 - 2 nu)) [Pa]. */
      double
      lambda() const
      {
        return youngs_modulus * poissons_ratio /
               ((1 + poissons_ratio) * (1 - 2 * poissons_ratio));
      }
      /** Bulk modulus K = E / (3 (1 - 2 nu)) [Pa]. */
      double
      bulk_modulus() const
      {
        return youngs_modulus / (3 * (1 - 2 * poissons_ratio));
      }
      /** Dilatational wave speed c_p = sqrt((lambda + 2G)/rho_0) [m/s]. */
      double
      p_wave_speed() const;

      /** Declare the entries of the current subsection. */
      static void
      declare_parameters(ParameterHandler &prm);
      /** Parse and check the current subsection, named @p path. */
      void
      parse_parameters(ParameterHandler &           prm,
                       const Parameters::InputFile &input,
                       const std::string &          path);
    };
  } // namespace Material
} // namespace shatter

#endif
