/**
 * @file
 * Isotropic hypoelasticity with the Truesdell rate (paper eq. 5 without
 * plasticity and damage): sigma^{\nabla T} = lambda tr(D) I + 2 G D.
 */
#ifndef shatter_material_hypoelastic_h
#define shatter_material_hypoelastic_h

#include <deal.II/base/symmetric_tensor.h>

#include <shatter/material/hydrodynamic.h>
#include <shatter/material/material_parameters.h>

namespace shatter
{
  namespace Material
  {

    /**
     * The law as the element kernel calls it: the stress increment in the
     * mid-step configuration, and the moduli over density for the stable
     * time step.  Small, inline, no state of its own.
     */
    class Hypoelastic
    {
    public:
      /** Called element by element (no transcendental functions). */
      static constexpr bool batched = false;

      Hypoelastic(const MaterialParameters &p, double *stress)
        : stress(stress)
        , lambda(p.lambda())
        , two_mu(2 * p.shear_modulus())
        , lambda_plus_over_rho0(std::max(p.lambda(), 0.) / p.density)
        , two_mu_over_rho0(2 * p.shear_modulus() / p.density)
      {}

      /** The whole Cauchy stress follows the Truesdell rate. */
      DEAL_II_ALWAYS_INLINE double *
      transported(const unsigned int e) const
      {
        return stress + 6 * e;
      }

      DEAL_II_ALWAYS_INLINE bool
      active(const unsigned int) const
      {
        return true;
      }

      /**
       * Add dt (lambda tr D I + 2 G D) to @p sigma in the mid-step
       * configuration; return the strain energy increment
       * dt V_mid (sigma_before + sigma_after) / 2 : D.
       */
      DEAL_II_ALWAYS_INLINE double
      update(const unsigned int,
             dealii::SymmetricTensor<2, 3>       &sigma,
             const dealii::SymmetricTensor<2, 3> &D,
             const double                         dt,
             const double,
             const double V_mid) const
      {
        const dealii::SymmetricTensor<2, 3> before = sigma;
        const double                        trD    = dealii::trace(D);
        sigma += (dt * two_mu) * D;
        for (unsigned int i = 0; i < 3; ++i)
          sigma[i][i] += dt * lambda * trD;
        return 0.5 * dt * V_mid * ((before + sigma) * D);
      }

      /**
       * The stress of the internal forces is the stress itself; lambda+/rho
       * and 2G/rho with rho = rho_0 / J [m^2/s^2] for the time step.
       */
      /** No crack model. */
      DEAL_II_ALWAYS_INLINE bool
      cracked_element(const unsigned int) const
      {
        return false;
      }
      DEAL_II_ALWAYS_INLINE bool
      fully_cracked(const unsigned int) const
      {
        return false;
      }

      /** Hypoelastic elements cannot fail. */
      DEAL_II_ALWAYS_INLINE bool
      erode(const unsigned int, double &) const
      {
        return false;
      }

      DEAL_II_ALWAYS_INLINE LawResult
      finish(const unsigned int,
             double      *t,
             const double J,
             const double,
             const double,
             const double,
             double *force_stress,
             double &,
             double &) const
      {
        for (unsigned int k = 0; k < 6; ++k)
          force_stress[k] = t[k];
        return {lambda_plus_over_rho0 * J, two_mu_over_rho0 * J, 1.};
      }

    private:
      double *stress;
      double  lambda, two_mu, lambda_plus_over_rho0, two_mu_over_rho0;
    };
  } // namespace Material
} // namespace shatter

#endif
