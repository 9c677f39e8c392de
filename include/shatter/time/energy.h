/**
 * @file
 * The global energy balance of a run (LS-DYNA glstat style).
 */
#ifndef shatter_time_energy_h
#define shatter_time_energy_h

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace shatter
{
  namespace Time
  {
    /**
     * Energies at one time [J].  The total is E = kinetic + internal +
     * gravitational; the balance is E = E_0 + W_ext, with W_ext the work of
     * the kinematic constraints (and later of contact and external loads).
     * The relative energy error is
     *   (E - E_0 - W_ext) / max(|E_0 + W_ext|, max_t (kinetic + internal)),
     * i.e. glstat's "energy ratio" minus one, with a scale that stays
     * meaningful for a body that starts at rest.
     */
    struct EnergyBalance
    {
      double time          = 0;
      unsigned int step    = 0;
      double dt            = 0;
      double kinetic       = 0;
      double internal      = 0; ///< of the elements still in the continuum
      double eroded        = 0; ///< internal energy of failed elements
      double gravitational = 0;
      /**
       * Energy taken by contact: stored in the penalty springs plus
       * dissipated by friction (minus the work of the contact forces).
       */
      double contact       = 0;
      double friction      = 0; ///< frictional dissipation (part of contact)
      double external_work = 0;
      double initial_total = 0;
      double scale         = 0;
      double mass          = 0;
      double momentum[3]   = {0, 0, 0};
      /** Force of each rigid plane on the bodies [N], x, y, z. */
      std::vector<double> plane_force;

      double
      total() const
      {
        return kinetic + internal + eroded + gravitational + contact;
      }

      double
      error() const
      {
        const double s = std::max({std::abs(initial_total + external_work),
                                   scale,
                                   1e-300});
        return (total() - initial_total - external_work) / s;
      }
    };
  } // namespace Time
} // namespace shatter

#endif
