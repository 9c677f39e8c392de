/**
 * @file
 * The choice of the time step (doc/theory.md 5 and 8): the bounds that the
 * element pass, the global estimator, contact and particles report, the
 * rule that turns them into the next step, and what limited each step.
 */
#ifndef shatter_time_time_step_h
#define shatter_time_time_step_h

#include <deal.II/base/types.h>

#include <shatter/time/simulation_parameters.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace shatter
{
  namespace Time
  {
    /**
     * The bounds of the step, reported by the passes, and the step they
     * give.  The passes write the bounds (the element pass dt_critical and
     * dt_element, the global estimator dt_critical_elements, contact and
     * particles their omega^2 into dt_critical and their motion limit into
     * dt_motion); next() chooses the step, accept() books it.
     */
    struct TimeStepControl
    {
      /** What limits the time step: causes, names, steps per cause. */
      enum : unsigned int
      {
        limit_elements,
        limit_contact_stiffness,
        limit_particle_stiffness,
        limit_contact_motion,
        limit_particle_motion,
        n_limits
      };
      static constexpr const char *limit_names[n_limits] = {
        "elements",
        "contact_stiffness",
        "particle_stiffness",
        "contact_motion",
        "particle_motion"};

      /** Weyl bound of elements, contact and particle pairs [s]. */
      double dt_critical = 0;
      /** The elements' part: their bound or the global estimate [s]. */
      double dt_critical_elements = std::numeric_limits<double>::max();
      /** Motion limit of contact or particles [s]. */
      double dt_motion = std::numeric_limits<double>::max();
      /** The element of the smallest element bound. */
      unsigned int dt_element = 0;
      /** The causes (limit_*) of the pair stiffness and of the motion
       *  limit in dt_critical and dt_motion. */
      unsigned int stiffness_cause = limit_contact_stiffness,
                   motion_cause    = limit_contact_motion;
      /** Components that put a pair (omega^2) bound since begin() (within
       *  a step: not in the checkpoint). */
      unsigned int n_pair_bounds = 0;
      /** The last step [s] (0 before the first). */
      double dt_old      = 0;
      double dt_min_seen = std::numeric_limits<double>::max(), dt_max_seen = 0;
      std::array<std::uint64_t, n_limits> limit_counts{};
      unsigned int                        current_limit = limit_elements;

      /**
       * The next step at time @p t of a run with @p sim.  The safety factor
       * times the elements' bound, and within the Weyl bound of elements,
       * contact and particle pairs (dt_critical), in which a pair's
       * omega^2 counts four times.  That bound is itself at most 0.93 of
       * the true Weyl bound whatever the mix (1/sqrt(1 + a) against
       * 1/sqrt(1 + a/4) once it is below 0.9), and a stiff pair alone runs
       * at omega dt <= 1: it gets no second safety factor.  A soft penalty
       * (k = 0.1 m / dt_e^2) is then stable at the elements' step and does
       * not shorten it (LS-DYNA SOFT = 1).  A safety factor above 1 (a
       * stability study) scales both.  Counts what limits it.
       */
      double
      next(const SimulationParameters &sim, const double t)
      {
        const double f_elements = sim.time_step_factor;
        const double f_pairs    = std::max(1., sim.time_step_factor);
        const double dt_pairs   = f_pairs * dt_critical;
        double       dt_new =
          std::min({f_elements * dt_critical_elements, dt_pairs, dt_motion});
        {
          unsigned int cause = limit_elements;
          if (dt_motion < std::min(f_elements * dt_critical_elements, dt_pairs))
            cause = motion_cause;
          else if (dt_pairs < f_elements * dt_critical_elements)
            cause = stiffness_cause;
          ++limit_counts[cause];
          current_limit = cause;
        }
        // Nothing limits the step (no element, no contact or particle pair
        // within reach): a ballistic flight, resolved in 1000 steps.
        if (!(dt_new < 1e300))
          dt_new = 1e-3 * sim.end_time;
        // The step grows by at most 5 % per step: leapfrog with abrupt
        // changes of the step is not time-reversible, and a pair collision
        // whose step jumped between its motion and stiffness limits lost
        // 1.8 % of its kinetic energy (0.1 % with the limit).  It shrinks
        // at once.
        if (dt_old > 0)
          dt_new = std::min(dt_new, 1.05 * dt_old);
        if (sim.maximum_time_step > 0)
          dt_new = std::min(dt_new, sim.maximum_time_step);
        // The end time is reached in equal steps: over its last 20 steps
        // the run divides the remaining time evenly (one shrink of at most
        // 5 %, as the growth limit), instead of clipping the last step.  A
        // clipped step makes the kick's average step differ from both half
        // steps: the kinetic energy 1/2 m v_{n-1/2}.v_{n+1/2} is then no
        // longer the form leapfrog conserves, and a free vibration showed
        // an energy "error" of 1e-3 at that step alone (5e-7 on all
        // others).
        const double remaining = sim.end_time - t;
        if (remaining < 20 * dt_new)
          dt_new =
            remaining / std::max(1., std::ceil(remaining / dt_new - 1e-9));
        return dt_new;
      }

      /** Cap the stable bounds collected for the next step at @p dt (a
       *  run gone back to a copy of its state on the element bound). */
      void
      cap(const double dt)
      {
        dt_critical_elements = std::min(dt_critical_elements, dt);
        dt_critical          = std::min(dt_critical, dt);
      }

      /** Start collecting the bounds of a step's components (add()). */
      void
      begin()
      {
        dt_critical          = std::numeric_limits<double>::max();
        dt_critical_elements = std::numeric_limits<double>::max();
        dt_motion            = std::numeric_limits<double>::max();
        dt_element           = dealii::numbers::invalid_unsigned_int;
        stiffness_cause      = limit_contact_stiffness;
        motion_cause         = limit_contact_motion;
        n_pair_bounds        = 0;
      }
      /**
       * Add the bounds @p b of a component whose omega^2 and motion limit
       * count as @p stiffness and @p motion: a stable step by the minimum
       * (the elements', before any pair bound), an omega^2 by Weyl's sum
       * 1/dt^2 + omega^2, a motion limit by the minimum.  The pair
       * stiffness is the first pair component's, or a later one's whose
       * share of the shortening exceeds that of all before it.
       */
      template <class Bounds>
      void
      add(const Bounds      &b,
          const unsigned int stiffness,
          const unsigned int motion)
      {
        if (b.dt_stable < dt_critical_elements)
          {
            dt_critical_elements = b.dt_stable;
            dt_element           = b.element;
          }
        dt_critical = std::min(dt_critical, b.dt_stable);
        if (b.omega2 >= 0)
          {
            const double before = dt_critical;
            dt_critical =
              1 / std::sqrt(1 / (dt_critical * dt_critical) + b.omega2);
            if (n_pair_bounds == 0 ||
                before - dt_critical > dt_critical_elements - before)
              stiffness_cause = stiffness;
            ++n_pair_bounds;
          }
        if (b.dt_motion < dt_motion)
          {
            dt_motion    = b.dt_motion;
            motion_cause = motion;
          }
      }
      /** Book @p dt as the step taken. */
      void
      accept(const double dt)
      {
        dt_old      = dt;
        dt_min_seen = std::min(dt_min_seen, dt);
        dt_max_seen = std::max(dt_max_seen, dt);
      }

      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &limit_counts &current_limit &dt_critical_elements &stiffness_cause
          &motion_cause &dt_old &dt_critical &dt_element &dt_min_seen
            &dt_max_seen &dt_motion;
      }
    };
  } // namespace Time
} // namespace shatter

#endif
