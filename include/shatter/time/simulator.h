/**
 * @file
 * The driver of a run: set-up from the parameters, the time loop, the
 * monitors (energy balance, blow-up detection, progress), and the outputs.
 */
#ifndef shatter_time_simulator_h
#define shatter_time_simulator_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <shatter/contact/contact.h>
#include <shatter/output/schedule.h>
#include <shatter/output/writer.h>
#include <shatter/particles/fragments.h>
#include <shatter/particles/particles.h>
#include <shatter/scene/all_parameters.h>
#include <shatter/state/setup.h>
#include <shatter/state/state.h>
#include <shatter/time/energy.h>
#include <shatter/time/global_step.h>
#include <shatter/time/integrator.h>
#include <shatter/time/step_components.h>
#include <shatter/time/summary.h>
#include <shatter/time/time_step.h>

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <ostream>
#include <string>

namespace shatter
{
  namespace Time
  {
    /** Run-time options that do not belong to the scene. */
    struct RunOptions
    {
      /** Replace the contents of an existing output directory. */
      bool overwrite = false;
      /** Print the log to standard output. */
      bool verbose = true;
      /** Continue from the checkpoint in the output directory. */
      bool restart = false;
    };

    class Simulator
    {
    public:
      Simulator(const AllParameters &params, const RunOptions &options);
      ~Simulator();

      /** Meshes, state, kernels, outputs, the first element pass. */
      void
      setup();

      /** Run from the current time to the end time. */
      void
      run();

      /** One explicit step. */
      void
      step();

      /**
       * Write the complete state to OUTPUT_DIR/checkpoint.bin (atomically:
       * the previous checkpoint stays until the new one is complete).
       */
      void
      write_checkpoint();

      /** A line in the run's log.txt and, when verbose, on the screen. */
      void
      log(const std::string &line);

      State::State &
      state()
      {
        return state_;
      }
      const State::Setup &
      setup_data() const
      {
        return setup_;
      }
      const EnergyBalance &
      energy() const
      {
        return energy_account.balance();
      }
      double
      time() const
      {
        return t;
      }
      unsigned int
      n_steps() const
      {
        return n_step;
      }
      /** Smallest and largest time step so far [s]. */
      double
      min_time_step() const
      {
        return time_step.dt_min_seen;
      }
      /** The global stable-step estimator (null with Stable time step =
       *  element). */
      const GlobalStableStep *
      global_stable_step() const
      {
        return components.elements->global_stable_step();
      }
      /** The integrator, for tests that drive the kinematics by hand. */
      Integrator &
      integrator_data()
      {
        return *integrator;
      }
      const Output::Writer &
      writer() const
      {
        return *writer_;
      }

    private:
      /** Read OUTPUT_DIR/checkpoint.bin after setup() (RunOptions::restart). */
      void
      read_checkpoint();
      /** The checkpoint's contents, in one list for writing and reading. */
      template <class Archive>
      void
      serialize(Archive &ar);

      /** setup(): what the run has and does, in the log. */
      void
      log_scene();
      /** setup(): the first element pass (mass scaling, erosion limits),
       *  then the other components at t = 0: the first step's bounds. */
      void
      first_passes();
      /** setup(): a warning when the end time would take over a day. */
      void
      warn_run_length();
      /** Selective mass scaling at the start (Simulation/Mass scaling). */
      void
      apply_mass_scaling(const double target);
      /** The time step's bounds, choice and causes. */
      TimeStepControl time_step;
      /** Added mass of the mass scaling over the initial mass [-]. */
      double added_mass_fraction = 0;

      void
      check_element_result(const ElementResult &r);
      void
      record_energy(const NodeResult &n, const bool final_half_kick);
      /** The run's figures after @p wall_loop seconds of the step loop. */
      RunFigures
      run_figures(const double wall_loop) const;
      /** summary.json (time/summary.h). */
      void
      write_summary(const RunFigures &run);
      /** The progress line (the schedule's "progress", every
       *  Output/Progress interval). */
      void
      print_progress(const Output::Moment &m);
      /** The end of a run: the throughput and the paper's Table 1 line. */
      void
      log_table1(const RunFigures &run);
      /**
       * The components from @p first on (0: the element pass first) for a
       * step of length @p dt, their bounds collected in time_step (from
       * those of the components before @p first when it is not 0); a
       * failure renews every component's topology before the next one
       * computes.
       */
      void
      component_passes(const double dt, const unsigned int first);

      const AllParameters        &params;
      RunOptions                  options;
      State::State                state_;
      State::Setup                setup_;
      std::unique_ptr<Integrator> integrator;
      /** The step's components (time/step_components.h): the element pass,
       *  contact and particles when the scene has them. */
      StepComponents components;
      /** Fragment statistics at the frames (with the particles). */
      std::unique_ptr<Particles::FragmentAnalysis> fragments;
      /** Output/Debris cloud's measurements (null without a bumper). */
      std::unique_ptr<Output::CloudMeter> cloud;
      Particles::FragmentStatistics       last_fragments;
      /** Rows of history.csv, bodies.csv and contact_forces.csv. */
      void
      write_history();
      /** Write a frame and, with particles, its fragment statistics
       *  (@p last: the final one, which always gets ParaView files). */
      void
      write_frame(const bool last = false);
      /** The particle system of components.particles (null when no
       *  element can fail) and the contact solver of components.contact
       *  (null when the scene has none), for frames and histories. */
      Particles::ParticleSystem *
      particles() const
      {
        return components.particles ? &components.particles->system() : nullptr;
      }
      const Contact::ContactSolver *
      contact() const
      {
        return components.contact ? &components.contact->solver() : nullptr;
      }
      std::unique_ptr<Output::Writer> writer_;
      dealii::ConditionalOStream      pcout;
      dealii::TimerOutput             timer;

      double        t      = 0;
      unsigned int  n_step = 0;
      EnergyAccount energy_account;
      /** A copy of the whole state in memory for the global step guard's
       *  rollback (the checkpoint's payload). */
      struct Snapshot
      {
        std::string  bytes;
        unsigned int step = 0;
        double       time = 0;
      };
      /** The latest copy and the one before. */
      std::array<Snapshot, 2> snapshots;
      unsigned int            next_snapshot = 0, last_snapshot_step = 0;
      double                  last_snapshot_wall = 0;
      bool                    rollback_pending   = false;
      /** Inside run()'s loop (the rollback is only there). */
      bool        running = false;
      std::string guard_message;
      /** Whether the run went back to a copy, and to which step. */
      bool         rolled_back    = false;
      unsigned int rolled_back_to = 0;
      /** A copy at least a guard window old, or nullptr. */
      const Snapshot *
      usable_snapshot() const;
      /** Take a copy when one is due and the guard can still fire
       *  (Simulation/Global step guard rollback). */
      void
      take_snapshot();
      /** The guard fired: back to usable_snapshot(), on the element bound
       *  from there. */
      void
      roll_back();
      /** The schedule of the Output subsection's outputs (setup). */
      void
      build_schedule();
      /** Run the observers of @p phase due now; their wall seconds. */
      double
      run_schedule(const Output::Phase phase);
      /** The outputs' schedule (frames, history, probes, checkpoints,
       *  progress: Output::Schedule) and how it times its work. */
      Output::Schedule         schedule;
      Output::Schedule::Timing timing;
      /** The wall clock at the start of run()'s loop [s]. */
      double wall_run_start = 0;
      double wall_nodes     = 0;
      /** Wall time of frames, render states, history and checkpoints [s]. */
      double wall_output = 0;
      /** n_step when run() started (a restart continues the count). */
      unsigned int steps_at_run_start = 0;
      /** Names of the contact interfaces (contact_forces.csv). */
      std::vector<std::string> contact_interfaces;

    public:
      /** What the last contact pass found (with contact). */
      const Contact::ContactResult &
      contact_result() const
      {
        return components.contact->result();
      }
      /** The contact solver (null without contact). */
      const Contact::ContactSolver *
      contact_solver() const
      {
        return contact();
      }
      /** Largest |relative energy error| seen so far [-]. */
      double
      max_relative_energy_error() const
      {
        return energy_account.max_relative_error();
      }
      /** Fragment statistics at the last frame. */
      const Particles::FragmentStatistics &
      fragment_statistics() const
      {
        return last_fragments;
      }
      /** The particle system (null when no element can fail). */
      const Particles::ParticleSystem *
      particle_system() const
      {
        return particles();
      }
    };
  } // namespace Time
} // namespace shatter

#endif
