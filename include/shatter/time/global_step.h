/**
 * @file
 * The global stable time step: the highest frequency of the assembled
 * mesh, estimated by Lanczos iteration on the mass-symmetrised tangent
 * M^{-1/2} K M^{-1/2} (the lumped mass M, the elements' current geometry
 * and tangent moduli), as Abaqus/Explicit's global estimator does.
 *
 * The element-by-element bound dt_e = 2 / max_e omega_e (Irons' theorem,
 * time/element_kernel.h) is rigorous but pessimistic: each element's bound
 * counts only its own mass on its nodes, so the assembled mesh's highest
 * frequency omega_g lies below the stiffest element's, by a factor 1.2-3.7
 * in the step on the meshes measured, most where slivers or crushed
 * elements set the element bound (doc/theory.md 5).  The
 * estimate is repeated every 'Global estimate interval' steps; in between,
 * the global step follows the element bound down
 * (dt_g(t) = dt_g * min(1, dt_e(t) / dt_e at the estimate)) and never falls
 * below it, so the element bound is the guard where the estimate is stale.
 * Failed elements only lower the frequencies (their stiffness leaves K,
 * their mass stays on the nodes).
 */
#ifndef shatter_time_global_step_h
#define shatter_time_global_step_h

#include <shatter/state/state.h>
#include <shatter/time/integrator.h>

#include <limits>
#include <vector>

namespace shatter
{
  namespace Time
  {
    /** The Lanczos estimate of the largest eigenvalue of M^-1 K. */
    struct EigenEstimate
    {
      /** Largest Ritz value [1/s^2]. */
      double ritz = 0;
      /** Its residual norm |K q - theta M q|_{M^-1}: an eigenvalue lies
       *  within it of the Ritz value [1/s^2]. */
      double residual = 0;
      /** The estimate used: ritz + residual [1/s^2]. */
      double
      omega2() const
      {
        return ritz + residual;
      }
      unsigned int iterations = 0;
    };

    class GlobalStableStep
    {
    public:
      /**
       * @p element_mass: rho_0 V_0 of each element (without mass scaling,
       * which is in the nodes' lumped mass) [kg].
       */
      GlobalStableStep(State::State                    &state,
                       const std::vector<ElementRange> &ranges,
                       std::vector<double>              element_mass,
                       unsigned int                     interval);

      /**
       * The stable step for the element pass just made, given its element
       * bound @p dt_elements [s]: a new estimate when due, else the last
       * one following the bound down.
       * Never shorter than @p dt_elements.
       */
      double
      stable_step(double dt_elements);

      /**
       * One Lanczos estimate with the elements' tangent of the last pass
       * (State::Elements::tangent), at most @p max_iterations steps.
       */
      EigenEstimate
      estimate(unsigned int max_iterations = 40);

      /** y = K u with the current geometry and tangent (the assembled
       *  element stiffnesses; u and y 3 per node). */
      void
      stiffness_product(const double *u, double *y) const;

      /** The last estimate's global step 2/omega_g [s] and the element
       *  bound at that time [s]. */
      double
      last_global_step() const
      {
        return dt_global;
      }
      double
      last_element_step() const
      {
        return dt_elements_at;
      }
      unsigned int
      n_estimates() const
      {
        return estimates;
      }
      /** Matrix-vector products of all estimates so far. */
      unsigned int
      n_products() const
      {
        return products;
      }
      /** The last estimate. */
      const EigenEstimate &
      last_estimate() const
      {
        return last;
      }

      /** From now on the element bound alone (the energy guard,
       *  Time::ElementStep::guard). */
      void
      fall_back()
      {
        fallen_back = true;
      }
      bool
      has_fallen_back() const
      {
        return fallen_back;
      }

      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &dt_global &dt_elements_at &since &estimates &products &last
          .ritz &last.residual &last.iterations &fallen_back;
      }

    private:
      State::State                    &state;
      const std::vector<ElementRange> &ranges;
      std::vector<double>              element_mass;
      unsigned int                     interval;
      /** M^{-1/2} per node (0 where the node has no mass). */
      std::vector<double> inverse_sqrt_mass;
      /** Lanczos basis, scratch. */
      std::vector<std::vector<double>> basis;
      std::vector<double>              u, w;

      double        dt_global      = 0;
      double        dt_elements_at = 0;
      unsigned int  since          = 0;
      unsigned int  estimates      = 0;
      unsigned int  products       = 0;
      bool          fallen_back    = false;
      EigenEstimate last;
    };
  } // namespace Time
} // namespace shatter

#endif
