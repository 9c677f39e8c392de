/**
 * @file
 * The record of a run's energy balance at one time (LS-DYNA glstat
 * style): filled by the time loop's bookkeeping (time/energy.h), written
 * by the outputs (history.csv) and kept in checkpoints.
 */
#ifndef shatter_state_energy_balance_h
#define shatter_state_energy_balance_h

#include <algorithm>
#include <cmath>
#include <vector>

namespace shatter
{
  namespace State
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
      double       time     = 0;
      unsigned int step     = 0;
      double       dt       = 0;
      double       kinetic  = 0;
      double       internal = 0; ///< of the elements still in the continuum
      double       eroded   = 0; ///< internal energy of failed elements
      double       gravitational = 0;
      /**
       * Energy taken by contact: stored in the penalty springs plus
       * dissipated by friction (minus the work of the contact forces).
       */
      double contact  = 0;
      double friction = 0; ///< frictional dissipation (part of contact)
      /** Potential energy of the particle pair potentials plus what their
       *  pair damping dissipated. */
      double particle_potential = 0;
      /**
       * Pair energy of particles when they were created (a source, like
       * external work: the paper's conversion puts particles where their
       * potentials are not zero).
       */
      double       particle_creation = 0;
      unsigned int particles         = 0;
      double       external_work     = 0;
      double       initial_total     = 0;
      double       scale             = 0;
      double       mass              = 0;
      double       momentum[3]       = {0, 0, 0};
      /** Force of each rigid plane on the bodies [N], x, y, z. */
      std::vector<double> plane_force;

      /** Checkpoints (shatter/base/archive.h). */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &time &step &dt &kinetic &internal &eroded &gravitational &contact
          &friction &particle_potential &particle_creation &particles
            &external_work &initial_total &scale &mass &momentum &plane_force;
      }

      double
      total() const
      {
        return kinetic + internal + eroded + gravitational + contact +
               particle_potential;
      }

      double
      error() const
      {
        const double source = external_work + particle_creation;
        const double s =
          std::max({std::abs(initial_total + source), scale, 1e-300});
        return (total() - initial_total - source) / s;
      }
    };
  } // namespace State
} // namespace shatter

#endif
