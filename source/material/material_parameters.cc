#include <shatter/material/material_parameters.h>

#include <cmath>

namespace shatter
{
  namespace Material
  {
    double
    MaterialParameters::p_wave_speed() const
    {
      return std::sqrt((lambda() + 2 * shear_modulus()) / density);
    }

    void
    MaterialParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Model",
                        "",
                        Patterns::Anything(),
                        "Constitutive model. hypoelastic: isotropic "
                        "hypoelasticity with the Truesdell stress rate "
                        "(paper eq. 5 without plasticity and damage). "
                        "Required, no default.");
      prm.declare_entry("Density",
                        "",
                        Patterns::Anything(),
                        "Reference density rho_0 [kg/m^3], > 0. Required.");
      prm.declare_entry("Young's modulus",
                        "",
                        Patterns::Anything(),
                        "Young's modulus E [Pa], > 0. Required.");
      prm.declare_entry("Poisson's ratio",
                        "",
                        Patterns::Anything(),
                        "Poisson's ratio nu [-], -1 < nu < 0.5. Required.");
    }

    namespace
    {
      double
      required_double(ParameterHandler &           prm,
                      const Parameters::InputFile &input,
                      const std::string &          path,
                      const std::string &          entry,
                      const double                 lower,
                      const double                 upper,
                      const std::string &          range)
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
            Parameters::throw_entry_error(input,
                                          path,
                                          entry,
                                          "'" + s +
                                            "' is not a number; accepted: " +
                                            range);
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
    MaterialParameters::parse_parameters(ParameterHandler &           prm,
                                         const Parameters::InputFile &input,
                                         const std::string &          path)
    {
      model =
        Parameters::get_required_selection(prm, input, path, "Model", "hypoelastic");
      const double inf = std::numeric_limits<double>::infinity();
      density          = required_double(
        prm, input, path, "Density", 0, inf, "a density > 0 [kg/m^3]");
      youngs_modulus = required_double(
        prm, input, path, "Young's modulus", 0, inf, "a modulus > 0 [Pa]");
      poissons_ratio = required_double(prm,
                                       input,
                                       path,
                                       "Poisson's ratio",
                                       -1,
                                       0.5,
                                       "-1 < nu < 0.5");
    }
  } // namespace Material
} // namespace shatter
