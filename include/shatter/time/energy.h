/**
 * @file
 * The global energy balance of a run (LS-DYNA glstat style): what the
 * step's parts add (EnergySources) and the bookkeeping over the run
 * (EnergyAccount) that fills the records (State::EnergyBalance).
 */
#ifndef shatter_time_energy_h
#define shatter_time_energy_h

#include <shatter/state/contact_interfaces.h>
#include <shatter/state/energy_balance.h>
#include <shatter/time/node_kick.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace shatter
{
  namespace Time
  {
    /** The record of the balance at one time (state/energy_balance.h). */
    using State::EnergyBalance;

    /** What the rest of the step adds to a balance (Simulator's sums). */
    struct EnergySources
    {
      double       time = 0;
      unsigned int step = 0;
      /** Internal energy of all elements and of the failed ones [J]. */
      double internal = 0, eroded = 0;
      /** Contact: stored and dissipated, and the frictional part [J]. */
      double contact = 0, friction = 0;
      /** The penalty planes' forces on the bodies [N] (x, y, z per plane). */
      const std::vector<double> *plane_force = nullptr;
      /** Pair potential plus pair damping, and the creation energy [J]. */
      double       particle_potential = 0, particle_creation = 0;
      unsigned int particles = 0;
      /** The scene's rigid planes and bodies (for the walls' forces). */
      unsigned int n_planes = 0, n_bodies = 0;
    };

    /**
     * The bookkeeping of the balance over a run: the work of the kinematic
     * constraints split between the balances at t_n and t_{n+1} (see
     * NodeResult), the energy before the first kick, and the largest error
     * seen.  One record per node pass (book()).
     */
    class EnergyAccount
    {
    public:
      /**
       * The least energy scale of the relative error [J]: the error of a
       * scene at rest is round-off over round-off (velocities of 1e-12
       * m/s, stresses of 1e-16 of the bulk modulus give energies of
       * 1e-25 J, and an "error" of 1).  The simulator sets the elastic
       * energy of its bodies at a uniform strain of 1e-8,
       * 0.5 sum_b m_b c_b^2 1e-16 (c_b the body's P-wave speed): far below
       * any physical energy of a run, far above its round-off.
       */
      void
      set_scale_floor(const double floor)
      {
        scale_floor = floor;
      }

      /** Keep @p v, the velocities before the first kick (once). */
      void
      remember_initial_velocities(const std::vector<double> &v)
      {
        if (!have_initial)
          initial_velocity = v;
      }

      /**
       * Book the node pass @p n (the final half kick at the end of a run
       * when @p final_half_kick) with the rest of the step's @p s; the
       * nodal @p mass gives the initial kinetic energy.  Returns the
       * record.
       */
      const EnergyBalance &
      book(const NodeResult          &n,
           const bool                 final_half_kick,
           const EnergySources       &s,
           const std::vector<double> &mass)
      {
        external += pending_constraint_work + n.constraint_work_first;
        pending_constraint_work = n.constraint_work_second;
        if (final_half_kick)
          {
            external += pending_constraint_work;
            pending_constraint_work = 0;
          }
        auto &r         = record;
        r.time          = s.time;
        r.step          = s.step;
        r.kinetic       = n.kinetic;
        r.internal      = s.internal - s.eroded;
        r.eroded        = s.eroded;
        r.gravitational = n.gravitational;
        r.contact       = s.contact;
        r.friction      = s.friction;
        // The planes' forces: the penalty planes' from the contact pass at
        // x_n, the kinematic walls' from this kick (the last real one at
        // the end of a run).
        if (!final_half_kick)
          last_wall_force = n.wall_force;
        r.plane_force = s.plane_force ? *s.plane_force : std::vector<double>();
        if (!last_wall_force.empty())
          {
            r.plane_force.resize(3 * s.n_planes, 0.);
            for (unsigned int p = 0; p < s.n_planes; ++p)
              for (unsigned int b = 0; b < s.n_bodies; ++b)
                for (const unsigned int particle : {0u, 1u})
                  for (unsigned int d = 0; d < 3; ++d)
                    r.plane_force[3 * p + d] += last_wall_force
                      [State::plane_interface(p, b, particle, s.n_bodies) + d];
          }
        r.particle_potential = s.particle_potential;
        r.particle_creation  = s.particle_creation;
        r.particles          = s.particles;
        r.external_work      = external;
        r.mass               = n.mass;
        for (unsigned int d = 0; d < 3; ++d)
          r.momentum[d] = n.momentum[d];
        if (!have_initial)
          {
            // The energy before the first kick: 1/2 m v_0^2 (the kinetic
            // energy of step 0 already holds the first kick and its
            // constraint work).
            double kinetic0 = 0;
            for (unsigned int i = 0; i < mass.size(); ++i)
              for (unsigned int d = 0; d < 3; ++d)
                kinetic0 += 0.5 * mass[i] * initial_velocity[3 * i + d] *
                            initial_velocity[3 * i + d];
            r.initial_total = kinetic0 + s.internal;
            // The row of t = 0 shows the energy before the first kick: its
            // 1/2 m v_0 . v_{1/2} holds half of the first step's work of
            // the initial forces (a viscosity under an initial velocity
            // field), which the internal energy books only at step 1.
            r.kinetic    = kinetic0;
            r.scale      = std::max(kinetic0 + s.internal, scale_floor);
            have_initial = true;
            initial_velocity.clear();
          }
        r.scale = std::max(r.scale, std::abs(r.kinetic) + std::abs(r.internal));
        const double err = r.error();
        if (std::isfinite(err))
          max_error = std::max(max_error, std::abs(err));
        return r;
      }

      /** The last record. */
      const EnergyBalance &
      balance() const
      {
        return record;
      }
      /** Set the step length of the next record [s]. */
      void
      set_dt(const double dt)
      {
        record.dt = dt;
      }
      /** Largest |relative energy error| booked so far [-]. */
      double
      max_relative_error() const
      {
        return max_error;
      }
      /** Nothing booked yet. */
      bool
      empty() const
      {
        return !have_initial;
      }
      /** The kinematic walls' forces of the last kick (NodeResult). */
      const std::vector<double> &
      wall_force() const
      {
        return last_wall_force;
      }

      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &external &pending_constraint_work &have_initial &initial_velocity
          &record &max_error &last_wall_force;
      }

    private:
      double              external                = 0;
      double              pending_constraint_work = 0;
      bool                have_initial            = false;
      std::vector<double> initial_velocity;
      EnergyBalance       record;
      double              max_error = 0;
      std::vector<double> last_wall_force;
      /** Set up by the run before the first record (not checkpointed: a
       *  restart has its initial record). */
      double scale_floor = 0;
    };
  } // namespace Time
} // namespace shatter

#endif
