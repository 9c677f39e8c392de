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
#include <shatter/output/writer.h>
#include <shatter/particles/fragments.h>
#include <shatter/particles/particles.h>
#include <shatter/scene/all_parameters.h>
#include <shatter/state/setup.h>
#include <shatter/state/state.h>
#include <shatter/time/energy.h>
#include <shatter/time/time_step.h>
#include <shatter/time/global_step.h>
#include <shatter/time/integrator.h>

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
        return global_step.get();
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
      /** Checksum of the mesh (reference positions, connectivity). */
      std::uint64_t
      mesh_checksum() const;
      double last_checkpoint_wall = 0;

      void
      log(const std::string &line);
      /** A body wholly behind a rigid plane is an input error. */
      void
      check_bodies_against_planes();
      /** Selective mass scaling at the start (Simulation/Mass scaling). */
      void
      apply_mass_scaling(const double target);
      /** The time step's bounds, choice and causes. */
      TimeStepControl time_step;
      /** Added mass of the mass scaling over the initial mass [-]. */
      double added_mass_fraction = 0;
      /** Elements failed by the erosion time-step criterion. */
      std::uint64_t eroded_by_time_step = 0;

      void
      check_element_result(const ElementResult &r);
      void
      record_energy(const NodeResult &n, const bool final_half_kick);
      void
      write_summary(const double wall_loop);
      /**
       * Contact forces at the current positions after an element pass of
       * length @p dt, and the stable time step with contact.
       */
      void
      contact_pass(const double dt);
      /** After an element pass: new failures renew the contact surfaces
       *  and create particles; then the particle forces. */
      void
      failure_and_particle_pass(const double dt);
      std::string
      describe_element(const unsigned int e) const;

      const AllParameters &params;
      RunOptions           options;
      State::State         state_;
      State::Setup         setup_;
      std::unique_ptr<Integrator>     integrator;
      /** The global stable-step estimator (null with Stable time step =
       *  element: it then costs nothing). */
      std::unique_ptr<GlobalStableStep> global_step;
      /** With it: the element pass's bound and this step's global step. */
      void
      apply_global_step();
      /** Fragment statistics at the frames (with the particles). */
      std::unique_ptr<Particles::FragmentAnalysis> fragments;
      Particles::FragmentStatistics                last_fragments;
      /** Rows of history.csv, bodies.csv and contact_forces.csv. */
      void
      write_history();
      /** Write a frame and, with particles, its fragment statistics
       *  (@p last: the final one, which always gets ParaView files). */
      void
      write_frame(const bool last = false);
      /** Particles (null when no element can fail). */
      std::unique_ptr<Particles::ParticleSystem> particles;
      /** Contact (null when the scene has none: it then costs nothing). */
      std::unique_ptr<Contact::ContactSolver> contact;
      std::unique_ptr<Output::Writer> writer_;
      ConditionalOStream              pcout;
      TimerOutput                     timer;

      double        t           = 0;
      unsigned int  n_step      = 0;
      double        internal    = 0;
      double        eroded      = 0;
      EnergyAccount energy_account;
      double        next_frame = 0;
      double        wall_elements = 0, wall_nodes = 0, wall_contact = 0;
      /** Wall time of frames, render states, history and checkpoints [s]. */
      double        wall_output = 0;
      /** n_step when run() started (a restart continues the count). */
      unsigned int  steps_at_run_start = 0;
      /** Contact: energy, dissipation, motion limit of the time step. */
      double        contact_energy = 0, friction_dissipation = 0;
      std::size_t   n_failed       = 0;
      double        particle_potential = 0, particle_creation = 0;
      double        particle_dissipation = 0;
      double        wall_particles = 0;
      unsigned int  max_contacts   = 0;
      unsigned int  max_mesh_pairs = 0;
      std::vector<double> plane_force;
      /** Names of the contact interfaces (contact_forces.csv). */
      std::vector<std::string> contact_interfaces;
      /** Per body: the internal work of its elements and the internal
       *  energy of its failed ones since the start [J] (bodies.csv). */
      std::vector<double> body_internal, body_eroded;
      Contact::ContactResult last_contact;
    public:
      /** What the last contact pass found. */
      const Contact::ContactResult &
      contact_result() const
      {
        return last_contact;
      }
      /** The contact solver (null without contact). */
      const Contact::ContactSolver *
      contact_solver() const
      {
        return contact.get();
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
        return particles.get();
      }
    };
  } // namespace Time
} // namespace shatter

#endif
