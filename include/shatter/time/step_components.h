/**
 * @file
 * The step's components (time/step_component.h): the element pass (with
 * the global stable-step estimator), contact and the particles, and the
 * factory that makes the list a scene needs.
 */
#ifndef shatter_time_step_components_h
#define shatter_time_step_components_h

#include <shatter/contact/contact.h>
#include <shatter/particles/particles.h>
#include <shatter/scene/all_parameters.h>
#include <shatter/state/setup.h>
#include <shatter/time/global_step.h>
#include <shatter/time/integrator.h>
#include <shatter/time/step_component.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace shatter
{
  namespace Time
  {
    /**
     * The element pass: stresses, internal forces and the element bound
     * (Integrator::element_pass), then the global estimate of the stable
     * step when the scene asks for it.  Counts the failed elements: a new
     * failure changes the topology for the others.
     */
    class ElementStep : public SerializedStepComponent<ElementStep>
    {
    public:
      /**
       * @p check is called with every pass's result before anything uses
       * it (the simulator's blow-up detection); @p global may be null
       * (Simulation/Stable time step = element: it then costs nothing).
       */
      ElementStep(Integrator                                &integrator,
                  std::unique_ptr<GlobalStableStep>          global,
                  const unsigned int                         n_bodies,
                  std::function<void(const ElementResult &)> check);

      StepBounds
      compute(State::State &state,
              const double  dt,
              const double  dt_critical) override;

      void
      add_energy(EnergySources &sources) const override
      {
        sources.internal = internal;
        sources.eroded   = eroded;
      }

      /** Heat @p H [J] another component put into the elements of body
       *  @p body (the kinematic contact's dissipation): internal energy. */
      void
      add_heat(const unsigned int body, const double H)
      {
        internal += H;
        body_internal_[body] += H;
      }

      void
      write_summary(Json::Value        &root,
                    const State::State &state) const override;

      /** The elements' bound for the next step from the element bound
       *  @p dt_bound: the global estimate (never below it) or itself. */
      double
      stable_bound(const double dt_bound);

      /** Whether the number of failed elements changed since the last
       *  call. */
      bool
      topology_changed(const State::State &state) override;

      /** Internal work and eroded energy per body since the start [J]. */
      const std::vector<double> &
      body_internal() const
      {
        return body_internal_;
      }
      const std::vector<double> &
      body_eroded() const
      {
        return body_eroded_;
      }
      const GlobalStableStep *
      global_stable_step() const
      {
        return global.get();
      }

      /**
       * The global step's guard: with the energy error @p error of step
       * @p step at time @p time, if the error's magnitude grew by more
       * than @p threshold over the last 'window' steps while the global
       * estimate is in use, the run falls back to the element bound for
       * good; returns the log line then, else an empty string.
       */
      std::string
      guard(const double       time,
            const unsigned int step,
            const double       error,
            const double       threshold);

      /** The element bound of the last element pass [s]. */
      double
      element_bound() const
      {
        // Before the first step's pass: the bound of the first estimate.
        if (global && !(element_bound_ < std::numeric_limits<double>::max()))
          return global->last_element_step();
        return element_bound_;
      }

      /** Whether the guard can still fire (a global step, not fallen back,
       *  a threshold): the rollback's copies are needed only then. */
      bool
      guard_armed(const double threshold) const
      {
        return global && !global->has_fallen_back() && threshold > 0;
      }

      /** The guard's record of when it fired, kept across a rollback. */
      struct GuardRecord
      {
        double       time = -1, from = 0, to = 0;
        unsigned int step = 0;
      };
      GuardRecord
      guard_record() const
      {
        return {guard_time, guard_from, guard_to, guard_step};
      }
      /** After a rollback: the guard fired (@p r) and the step is the
       *  element bound from now on. */
      void
      restore_guard(const GuardRecord &r)
      {
        guard_time = r.time;
        guard_from = r.from;
        guard_to   = r.to;
        guard_step = r.step;
        recent_errors.clear();
        if (global)
          global->fall_back();
      }

      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &internal &eroded &body_internal_ &body_eroded_ &eroded_by_time_step
          &n_failed &wall_seconds &recent_errors &guard_time &guard_step
            &guard_from &guard_to &element_bound_;
        if (global)
          ar &*global;
      }

    private:
      Integrator                                &integrator;
      std::unique_ptr<GlobalStableStep>          global;
      std::function<void(const ElementResult &)> check;
      double element_bound_ = std::numeric_limits<double>::max();
      /** Internal work of all elements and energy of the failed ones [J]. */
      double              internal = 0, eroded = 0;
      std::vector<double> body_internal_, body_eroded_;
      /** Elements failed by the erosion time-step criterion. */
      std::uint64_t eroded_by_time_step = 0;
      std::size_t   n_failed            = 0;
      /** The guard: the energy errors of the last steps (a ring of
       *  guard_window), and when it fired (time < 0: never). */
      std::vector<double> recent_errors;
      double              guard_time = -1, guard_from = 0, guard_to = 0;
      unsigned int        guard_step             = 0;
      static constexpr unsigned int guard_window = 100;
    };

    /**
     * Contact: the penalty rigid planes and node-to-surface contact between
     * meshes (Contact::ContactSolver), with its energy and friction.
     */
    class ContactStep : public SerializedStepComponent<ContactStep>
    {
    public:
      explicit ContactStep(std::unique_ptr<Contact::ContactSolver> solver);

      /** Where the kinematic contact's heat goes (ElementStep::add_heat). */
      void
      set_heat_sink(std::function<void(unsigned int, double)> sink)
      {
        heat_sink = std::move(sink);
      }

      /** The soft penalty's reference step. */
      void
      start(const double dt_elements) override
      {
        solver_->set_soft_reference_step(dt_elements);
      }

      void
      update_topology(const State::State &state, const double t) override;

      StepBounds
      compute(State::State &state,
              const double  dt,
              const double  dt_critical) override;

      void
      add_energy(EnergySources &sources) const override
      {
        sources.contact     = energy;
        sources.friction    = friction;
        sources.plane_force = &plane_force;
      }

      void
      write_summary(Json::Value        &root,
                    const State::State &state) const override;

      const Contact::ContactSolver &
      solver() const
      {
        return *solver_;
      }
      /** What the last pass found. */
      const Contact::ContactResult &
      result() const
      {
        return last;
      }

      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &*solver_ &energy &friction &max_active &max_mesh_pairs &plane_force
          &last &wall_seconds;
      }

    private:
      std::unique_ptr<Contact::ContactSolver>   solver_;
      std::function<void(unsigned int, double)> heat_sink;
      /** Stored and dissipated by contact, and the frictional part [J]. */
      double       energy = 0, friction = 0;
      unsigned int max_active = 0, max_mesh_pairs = 0;
      /** The penalty planes' forces on the bodies [N] (x, y, z per plane). */
      std::vector<double>    plane_force;
      Contact::ContactResult last;
    };

    /**
     * The particles: nodes all of whose elements have failed, moved by the
     * pair potentials (Particles::ParticleSystem).
     */
    class ParticleStep : public SerializedStepComponent<ParticleStep>
    {
    public:
      explicit ParticleStep(std::unique_ptr<Particles::ParticleSystem> system);

      /** The bodies' names and melting temperatures [K] (0: no
       *  temperature), for the molten mass in the summary. */
      void
      set_bodies(std::vector<std::string> names,
                 std::vector<double>      melting_temperature)
      {
        body_names = std::move(names);
        melting    = std::move(melting_temperature);
      }

      /** New particles (relaxed births after the start). */
      void
      update_topology(const State::State &state, const double t) override;

      StepBounds
      compute(State::State &state,
              const double  dt,
              const double  dt_critical) override;

      void
      add_energy(EnergySources &sources) const override
      {
        sources.particle_potential = potential + dissipation;
        sources.particle_creation  = creation;
        sources.particles          = system_->n_particles();
      }

      void
      write_summary(Json::Value        &root,
                    const State::State &state) const override;

      Particles::ParticleSystem &
      system()
      {
        return *system_;
      }

      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &*system_ &potential &dissipation &creation &wall_seconds;
      }

    private:
      std::unique_ptr<Particles::ParticleSystem> system_;
      /** Pair potential now, pair damping and creation since the start [J]. */
      double                   potential = 0, dissipation = 0, creation = 0;
      std::vector<std::string> body_names;
      std::vector<double>      melting;
    };

    /** The components of a scene, in the order of the step, and typed
     *  views of the ones the outputs read (null when not made). */
    struct StepComponents
    {
      std::vector<std::unique_ptr<StepComponent>> list;
      ElementStep                                *elements  = nullptr;
      ContactStep                                *contact   = nullptr;
      ParticleStep                               *particles = nullptr;
      /** Kinematic rigid walls given to the integrator's node pass. */
      unsigned int n_kinematic_walls = 0;
    };

    /**
     * The one place where the scene's choices become the step's
     * components: the element pass always (with the global estimator when
     * Simulation/Stable time step asks for it), particles when an element
     * can fail, contact with mesh contact or a penalty plane, and the
     * kinematic walls of the node pass.  @p check is the element pass's
     * blow-up check.
     */
    StepComponents
    make_step_components(const AllParameters                       &params,
                         State::State                              &state,
                         const State::Setup                        &setup,
                         Integrator                                &integrator,
                         std::function<void(const ElementResult &)> check);
  } // namespace Time
} // namespace shatter

#endif
