/**
 * @file
 * Isotropic hypoelasticity with the Truesdell rate (paper eq. 5 without
 * plasticity and damage): sigma^{\nabla T} = lambda tr(D) I + 2 G D.
 */
#ifndef shatter_material_hypoelastic_h
#define shatter_material_hypoelastic_h

#include <deal.II/base/symmetric_tensor.h>

#include <shatter/material/material_parameters.h>

namespace shatter
{
  namespace Material
  {
    using namespace dealii;

    /**
     * The law as the element kernel calls it: the stress increment in the
     * mid-step configuration, and the moduli over density for the stable
     * time step.  Small, inline, no state of its own.
     */
    class Hypoelastic
    {
    public:
      explicit Hypoelastic(const MaterialParameters &p)
        : lambda(p.lambda())
        , two_mu(2 * p.shear_modulus())
        , lambda_plus_over_rho0(std::max(p.lambda(), 0.) / p.density)
        , two_mu_over_rho0(2 * p.shear_modulus() / p.density)
      {}

      /**
       * Add dt (lambda tr D I + 2 G D) to @p sigma (element @p e, J = V/V0).
       */
      DEAL_II_ALWAYS_INLINE void
      update(const unsigned int,
             SymmetricTensor<2, 3> &      sigma,
             const SymmetricTensor<2, 3> &D,
             const double                 dt,
             const double) const
      {
        const double trD = trace(D);
        sigma += (dt * two_mu) * D;
        for (unsigned int i = 0; i < 3; ++i)
          sigma[i][i] += dt * lambda * trD;
      }

      /**
       * lambda+/rho and 2G/rho with rho = rho_0 / J [m^2/s^2], for the
       * stable time step of the element kernel.
       */
      DEAL_II_ALWAYS_INLINE auto
      moduli_over_density(const unsigned int, const double J) const
      {
        struct
        {
          double lambda, two_mu;
        } m{lambda_plus_over_rho0 * J, two_mu_over_rho0 * J};
        return m;
      }

    private:
      double lambda, two_mu, lambda_plus_over_rho0, two_mu_over_rho0;
    };
  } // namespace Material
} // namespace shatter

#endif
