
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/utilities.h>

#include <shatter/base/archive.h>
#include <shatter/base/checkpoint_file.h>
#include <shatter/base/exceptions.h>
#include <shatter/base/format.h>
#include <shatter/base/wall_clock.h>
#include <shatter/output/json.h>
#include <shatter/state/diagnostics.h>
#include <shatter/state/mass_scaling.h>
#include <shatter/time/checkpointer.h>
#include <shatter/time/simulator.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

using namespace dealii;

namespace shatter
{
  namespace Time
  {
    namespace
    {
      /** The schedule's timing outside run(): the work, untimed. */
      void
      plain_timing(const std::string &, const std::function<void()> &work)
      {
        work();
      }
    } // namespace

    namespace
    {
      using Format::number;

      using WallClock::now;
    } // namespace

    Simulator::Simulator(const AllParameters &params, const RunOptions &options)
      : params(params)
      , options(options)
      , pcout(std::cout, options.verbose)
      , timer(pcout, TimerOutput::never, TimerOutput::wall_times)
    {}

    Simulator::~Simulator() = default;

    void
    Simulator::log(const std::string &line)
    {
      pcout << line << std::endl;
      // Warnings reach the user also with --quiet.
      if (!options.verbose && line.rfind("warning:", 0) == 0)
        std::cerr << "shatter: " << line << std::endl;
      if (writer_)
        writer_->log(line);
    }

    void
    Simulator::setup()
    {
      TimerOutput::Scope scope(timer, "setup");
      State::build(params.scene, params.file_name, state_, setup_);
      State::check_bodies_against_planes(params.scene,
                                         params.file_name,
                                         state_,
                                         setup_);
      writer_ =
        std::make_unique<Output::Writer>(params.output,
                                         params.simulation.output_directory,
                                         options.overwrite,
                                         setup_,
                                         state_,
                                         options.restart);
      writer_->set_scene_hash(params.physics_hash());
      integrator = std::make_unique<Integrator>(
        state_,
        setup_.velocity_functions,
        make_element_ranges(setup_, params.scene.materials, state_),
        params.scene.gravity);

      components = make_step_components(
        params, state_, setup_, *integrator, [this](const ElementResult &r) {
          check_element_result(r);
        });
      if (components.particles)
        fragments = std::make_unique<Particles::FragmentAnalysis>(state_);
      if (!params.output.cloud_bumper.empty())
        {
          unsigned int        bumper = 0;
          std::vector<double> melting;
          for (unsigned int b = 0; b < setup_.bodies.size(); ++b)
            {
              const auto &m = params.scene.materials[setup_.bodies[b].material];
              if (setup_.bodies[b].name == params.output.cloud_bumper)
                bumper = b;
              melting.push_back(m.hydrodynamic() && m.thermal ?
                                  m.thermal_parameters.melting_temperature :
                                  0.);
            }
          cloud =
            std::make_unique<Output::CloudMeter>(state_,
                                                 bumper,
                                                 params.output.cloud_axis_point,
                                                 params.output.cloud_direction,
                                                 std::move(melting));
        }
      {
        // The energy error's least scale: the bodies' elastic energy at a
        // uniform strain of 1e-8 (time/energy.h, set_scale_floor).
        double m_c2 = 0;
        for (const auto &b : setup_.bodies)
          {
            const double c = params.scene.materials[b.material].p_wave_speed();
            for (unsigned int i = b.node_begin; i < b.node_end; ++i)
              m_c2 += state_.nodes.mass[i] * c * c;
          }
        energy_account.set_scale_floor(0.5e-16 * m_c2);
      }
      if (components.n_kinematic_walls > 0)
        log("active: " + std::to_string(components.n_kinematic_walls) +
            " kinematic rigid wall(s) in the node pass");
      if (params.contact.mesh_contact || !params.scene.rigid_planes.empty())
        {
          writer_->set_rigid_planes(params.scene.names.rigid_planes);
          std::vector<std::string> body_names;
          for (const auto &b : setup_.bodies)
            body_names.push_back(b.name);
          contact_interfaces = Contact::ContactSolver::interface_names(
            body_names,
            params.scene.names.rigid_planes,
            params.contact.mesh_contact);
        }

      log_scene();
      first_passes();
      warn_run_length();
      // The scene is read, checked and meshed: from here on the run
      // writes (and --overwrite removes the previous run's files).
      writer_->start();
      auto write_render_prm = [&] {
        if (params.output.write_render_states)
          {
            std::filesystem::create_directories(writer_->directory() +
                                                "/render");
            Output::write_atomically(writer_->directory() +
                                       "/render/render.prm",
                                     params.render.to_prm());
          }
      };
      build_schedule();
      if (options.restart)
        {
          // Everything above rebuilt what the checkpoint does not hold
          // (meshes, kernels, contact surfaces); the state comes from it.
          read_checkpoint();
          write_render_prm();
          return;
        }
      write_render_prm();
      write_frame();
    }

    void
    Simulator::build_schedule()
    {
      // The outputs in the order they run within a phase; their intervals
      // come from the Output subsection (Output::Schedule::interval_of).
      using Output::Phase;
      schedule = Output::Schedule();
      timing   = plain_timing;
      // Probes before the step: positions and stresses at t (the state the
      // last element pass saw; at step 0 the initial state), velocities at
      // t - dt/2 (leapfrog's; the initial ones at step 0).
      schedule.add("probes",
                   params.output,
                   Phase::before_step,
                   [this](const Output::Moment &m) {
                     writer_->write_probes(state_, m.time, m.step);
                   });
      schedule.add("history",
                   params.output,
                   Phase::after_kick,
                   [this](const Output::Moment &) { write_history(); });
      schedule.add(
        "frames",
        params.output,
        Phase::after_step,
        [this](const Output::Moment &) { write_frame(); },
        "output");
      schedule.add(
        "checkpoint",
        params.output,
        Phase::after_step,
        [this](const Output::Moment &) { write_checkpoint(); },
        "checkpoint");
      schedule.add("progress",
                   params.output,
                   Phase::after_step,
                   [this](const Output::Moment &m) { print_progress(m); });
    }

    double
    Simulator::run_schedule(const Output::Phase phase)
    {
      return schedule.run(phase, Output::Moment{t, n_step, now()}, timing, [] {
        return now();
      });
    }

    void
    Simulator::log_scene()
    {
      log("shatter: scene " + params.file_name + ", " +
          std::to_string(MultithreadInfo::n_threads()) + " thread(s)");
      const auto &q = setup_.quality;
      log("mesh: " + std::to_string(q.cells) + " tetrahedra, " +
          std::to_string(q.vertices) + " vertices, edges " +
          number(q.min_edge) + " .. " + number(q.max_edge) +
          " m, min dihedral angle " + number(q.min_dihedral_angle) +
          " deg at " +
          State::describe_element(state_, setup_, q.min_dihedral_element));
      for (const auto &b : setup_.bodies)
        if (b.volume.exact > 0)
          log("mesh volume of Body " + b.name + ": " + number(b.volume.meshed) +
              " m^3 of the body's " + number(b.volume.exact) +
              (b.volume.standard_error > 0 ?
                 " +- " + number(b.volume.standard_error) +
                   " m^3 (sampled in " + number(b.volume.seconds) + " s)" :
                 std::string(" m^3")) +
              ", " + number(100 * b.volume.meshed / b.volume.exact) + " %");
      for (const auto &w : setup_.warnings)
        log("warning: " + w);
      if (params.simulation.time_step_factor > 1)
        {
          // Above 1 the step exceeds the stable estimate (a bound on the
          // largest eigenfrequency of each element): leapfrog may become
          // unstable; the energy check stops it when it does.
          setup_.warnings.push_back(
            params.file_name + ": 'Simulation/Time step safety factor' = " +
            number(params.simulation.time_step_factor) +
            " is above 1: the step exceeds the stable estimate and the run may "
            "become unstable (the energy check, 'Simulation/Maximum energy "
            "error', stops it when it does). Use 0 < factor <= 1.");
          log("warning: " + setup_.warnings.back());
        }
      for (const auto &r : integrator->element_ranges())
        log("active: " + r.description + ", elements " +
            std::to_string(r.begin) + ".." + std::to_string(r.end) + " in " +
            std::to_string(r.block_offsets.size() - 1) + " blocks of " +
            std::to_string(r.colour_offsets.size() - 1) + " colours");
      log("active: leapfrog time integration, time step factor " +
          number(params.simulation.time_step_factor));
      if (params.scene.gravity.norm() > 0)
        log("active: gravity");
      if (!state_.constraints.empty())
        log(
          "active: " + std::to_string(params.scene.boundary_conditions.size()) +
          " kinematic boundary condition(s)");

      if (contact())
        {
          if (params.contact.mesh_contact)
            log("active: node-to-surface contact (" +
                std::string(params.contact.self_contact ? "with" : "without") +
                " self contact), " + std::to_string(contact()->n_segments()) +
                " master segments, " + std::to_string(contact()->n_slaves()) +
                " slave nodes, friction " + number(params.contact.friction));
        }
      for (const auto &p : params.scene.rigid_planes)
        log("active: rigid plane " + p.name + " (" +
            (p.enforcement ==
                 Contact::RigidPlaneParameters::Enforcement::kinematic ?
               std::string("kinematic wall") +
                 (p.velocity.norm() > 0 ? ", moving" : "") :
               std::string("penalty")) +
            "), friction " + number(p.friction));
    }

    void
    Simulator::first_passes()
    {
      // First element pass at t = 0 (dt = 0): forces of the initial stress
      // and the first stable time step.
      state_.elements.erosion_min_ratio =
        params.simulation.erosion_volume_ratio;
      if (params.simulation.erosion_volume_ratio > 0)
        log("active: erosion by compression below a volume ratio of " +
            number(params.simulation.erosion_volume_ratio));
      const double dt2ms = params.simulation.mass_scaling_time_step;
      if (dt2ms > 0)
        state_.elements.rate2.assign(state_.elements.n, 0.);
      const ElementResult r = integrator->element_pass(0);
      check_element_result(r);
      time_step.dt_critical = r.dt_min;
      time_step.dt_element  = r.dt_element;
      if (dt2ms > 0)
        apply_mass_scaling(dt2ms);
      if (params.simulation.erosion_time_step_ratio > 0)
        {
          const double dt_erode =
            params.simulation.erosion_time_step_ratio * time_step.dt_critical;
          state_.elements.erosion_rate2 = 1 / (dt_erode * dt_erode);
          log("active: erosion by time step: elements whose stable step "
              "falls below " +
              number(dt_erode) + " s fail");
        }
      {
        // Erosion of crushed cracked material by its time step.
        double ratio = 0;
        for (const auto &b : setup_.bodies)
          {
            const auto &m = params.scene.materials[b.material];
            if (m.cracking())
              ratio =
                std::max(ratio, m.brittle_parameters.erosion_time_step_ratio);
          }
        if (ratio > 0 &&
            time_step.dt_critical < std::numeric_limits<double>::max())
          {
            const double dt_erode               = ratio * time_step.dt_critical;
            state_.elements.crack_erosion_rate2 = 1 / (dt_erode * dt_erode);
            log(
              "active: erosion of fully cracked elements whose stable step falls below " +
              number(dt_erode) +
              " s, or whose strain reaches the 'Erosion strain'");
          }
      }
      const double dt_bound = time_step.dt_critical;
      {
        // The elements' bound (or the global estimate) begins the bounds of
        // the first step; the other components add theirs below.
        StepBounds b;
        b.dt_stable = components.elements->stable_bound(dt_bound);
        b.element   = time_step.dt_element;
        time_step.begin();
        time_step.add(b,
                      TimeStepControl::limit_elements,
                      TimeStepControl::limit_elements);
      }
      // The soft penalty's reference step: the elements' step, but never
      // longer than at the start (with no element left the elements' step
      // is unbounded, and a penalty scaled by it would vanish: debris fell
      // through the ground).
      // A scene whose bodies all start as particles has no element step:
      // then the mesh's shortest edge over the fastest wave speed.
      {
        double c_max = 0;
        for (const auto &b : setup_.bodies)
          c_max =
            std::max(c_max, params.scene.materials[b.material].p_wave_speed());
        // The element bound, also with the global step: the contact's
        // stiffness (and so its physics: a Hertz contact time) does not
        // depend on the step estimator.  A soft penalty from the global
        // step, 2-3 times longer, was up to 9 times softer: a Hertz
        // contact lasted 28 % longer.
        double reference = dt_bound;
        if (c_max > 0 && setup_.quality.min_edge > 0)
          reference = std::min(reference, setup_.quality.min_edge / c_max);
        for (auto &c : components.list)
          c->start(reference);
      }
      // Bodies that start as particles, then the other components' forces
      // and bounds at t = 0.
      if (components.elements->topology_changed(state_))
        for (auto &c : components.list)
          c->update_topology(state_, t);
      component_passes(0, 1);
      log("stable time step " + number(dt_bound) + " s limited by " +
          State::describe_element(state_, setup_, time_step.dt_element));
      const GlobalStableStep *global_step =
        components.elements->global_stable_step();
      if (global_step && global_step->n_estimates() > 0 &&
          global_step->last_estimate().ritz > 0)
        {
          const auto &g = global_step->last_estimate();
          log("active: global stable time step (Lanczos on M^-1 K every " +
              std::to_string(params.simulation.global_estimate_interval) +
              " steps): " + number(time_step.dt_critical_elements) + " s, " +
              number(time_step.dt_critical_elements / dt_bound) +
              " times the element bound (" + std::to_string(g.iterations) +
              " Lanczos steps, omega " + number(std::sqrt(g.omega2())) +
              " 1/s, residual " + number(g.residual / g.ritz, 2) +
              " of omega^2)");
        }
    }

    void
    Simulator::warn_run_length()
    {
      // Issue 19 item 5: an end time that would take more than a day,
      // at a speed above any measured (doc/benchmarks.md: at most about
      // 1.6e7 element-cycles/s per thread), is a warning with the figures.
      const double fastest = 5e7 * MultithreadInfo::n_threads();
      const double dt =
        time_step.dt_critical * params.simulation.time_step_factor;
      const double steps   = dt > 0 ? (params.simulation.end_time - t) / dt : 0;
      const double seconds = steps * state_.elements.n / fastest;
      const bool   capped  = params.simulation.maximum_steps > 0 &&
                          params.simulation.maximum_steps < steps;
      if (seconds > 86400)
        {
          setup_.warnings.push_back(
            params.file_name + ": 'Simulation/End time' = " +
            number(params.simulation.end_time) + " s needs about " +
            number(steps, 3) + " steps of " + number(dt, 3) + " s for " +
            std::to_string(state_.elements.n) + " elements: at least " +
            number(seconds / 86400, 3) + " days even at " + number(fastest, 2) +
            " element-cycles/s (faster than any measured); check the end time, the "
            "element sizes and 'Simulation/Time step safety factor'" +
            (capped ? " ('Simulation/Maximum number of steps' = " +
                        std::to_string(params.simulation.maximum_steps) +
                        " ends it earlier)" :
                      std::string()));
          log("warning: " + setup_.warnings.back());
        }
    }

    void
    Simulator::apply_mass_scaling(const double target)
    {
      const State::MassScaling ms =
        State::scale_masses(params.scene,
                            setup_,
                            target,
                            params.simulation.time_step_factor,
                            state_);
      if (ms.rate2_max > 0)
        {
          time_step.dt_critical = 1 / std::sqrt(ms.rate2_max);
          time_step.dt_element  = ms.rate2_element;
        }
      added_mass_fraction = ms.added_fraction();
      log("active: mass scaling to a step of " + number(target) + " s: " +
          std::to_string(ms.scaled) + " element(s) scaled, added mass " +
          number(100 * added_mass_fraction) + " % of " +
          number(ms.initial_mass) + " kg");
      // More than 1 % changes the physics, not only the slivers: say so
      // (tests/core/mass_scaling_warning).
      if (added_mass_fraction > 0.01)
        {
          setup_.warnings.push_back(
            params.file_name + ": 'Simulation/Mass scaling time step' = " +
            number(target) + " s adds " + number(100 * added_mass_fraction) +
            " % to the mass (" + std::to_string(ms.scaled) +
            " elements scaled): inertia, wave speeds and impact energies are off by "
            "about that much. Accepted without warning: a step that adds at most 1 % "
            "(the slivers only), or 0 (no mass scaling).");
          log("warning: " + setup_.warnings.back());
        }
    }

    void
    Simulator::check_element_result(const ElementResult &r)
    {
      const bool nan_work = !std::isfinite(r.internal_work);
      if (r.bad_element == numbers::invalid_unsigned_int && !nan_work &&
          std::isfinite(r.dt_min))
        return;
      std::ostringstream m;
      m << "the solution blew up at t = " << t << " s (step " << n_step
        << "): ";
      if (r.bad_element != numbers::invalid_unsigned_int)
        m << State::describe_element(state_, setup_, r.bad_element)
          << (std::isfinite(r.bad_jacobian) ?
                " inverted (volume ratio J = " + number(r.bad_jacobian) + ")" :
                " has a non-finite volume ratio (NaN/Inf)");
      else
        m << "non-finite internal energy or time step (NaN/Inf)";
      m << ". The last good frame is " << writer_->n_frames() - 1
        << " (t = " << writer_->last_frame_time() << " s) in "
        << writer_->directory()
        << ". Look at 'Simulation/Time step safety factor' (now "
        << params.simulation.time_step_factor
        << (params.simulation.time_step_factor > 1 ? ", above 1: unstable" : "")
        << ") and at the mesh quality.";
      writer_->log("error: " + m.str());
      Output::write_atomically(writer_->directory() + "/diagnostic.txt",
                               m.str() + "\n");
      throw ExcBlowUp(m.str());
    }

    void
    Simulator::record_energy(const NodeResult &n, const bool final_half_kick)
    {
      EnergySources src;
      src.time = t;
      src.step = n_step;
      for (const auto &c : components.list)
        c->add_energy(src);
      src.n_planes = params.scene.rigid_planes.size();
      src.n_bodies = setup_.bodies.size();
      const EnergyBalance &energy =
        energy_account.book(n, final_half_kick, src, state_.nodes.mass);
      const double err = energy.error();
      if (!std::isfinite(err) || !std::isfinite(n.kinetic))
        check_element_result(ElementResult{0, 0, std::nan(""), 0, 0});
      if (components.elements && !final_half_kick)
        {
          const std::string fired = components.elements->guard(
            t, n_step, err, params.simulation.global_step_guard);
          if (!fired.empty() && running && usable_snapshot() != nullptr)
            {
              // Go back at the end of this step (Simulator::roll_back).
              rollback_pending = true;
              guard_message    = fired;
            }
          else if (!fired.empty())
            {
              setup_.warnings.push_back(fired);
              log("warning: " + fired);
            }
        }
      if (std::abs(err) > params.simulation.maximum_energy_error)
        {
          std::ostringstream m;
          m << "the relative energy error " << err << " at t = " << t
            << " s (step " << n_step << ") exceeds 'Simulation/Maximum energy "
            << "error' = " << params.simulation.maximum_energy_error
            << "; the run is unstable or badly resolved. The last good frame "
            << "is " << writer_->n_frames() - 1
            << " (t = " << writer_->last_frame_time()
            << " s). Look at 'Simulation/Time "
            << "step safety factor' (now " << params.simulation.time_step_factor
            << (params.simulation.time_step_factor > 1 ? ", above 1: unstable" :
                                                         "")
            << "); the time step was limited by "
            << State::describe_element(state_, setup_, time_step.dt_element)
            << ".";
          // Where it happened: the fastest node and the element of the
          // largest internal energy density.
          m << State::hot_spots(state_,
                                setup_,
                                particles() ? &particles()->is_particle() :
                                              nullptr);
          writer_->log("error: " + m.str());
          Output::write_atomically(writer_->directory() + "/diagnostic.txt",
                                   m.str() + "\n");
          throw ExcBlowUp(m.str());
        }
    }

    void
    Simulator::step()
    {
      const double dt_new = time_step.next(params.simulation, t);
      energy_account.set_dt(dt_new);

      wall_output += run_schedule(Output::Phase::before_step);
      NodeResult n;
      energy_account.remember_initial_velocities(state_.nodes.v);
      {
        const double start = now();
        n                  = integrator->node_pass(time_step.dt_old,
                                  dt_new,
                                  t + 0.5 * dt_new,
                                  particles());
        wall_nodes += now() - start;
      }
      record_energy(n, false);
      wall_output += run_schedule(Output::Phase::after_kick);

      t += dt_new;
      ++n_step;
      time_step.accept(dt_new);

      component_passes(dt_new, 0);
    }

    const Simulator::Snapshot *
    Simulator::usable_snapshot() const
    {
      // A copy at least a guard window before this step: the growth the
      // guard saw began after it.
      const unsigned int window_start = n_step > 100 ? n_step - 100 : 0;
      for (const auto &s : snapshots)
        if (!s.bytes.empty() && s.step <= window_start)
          return &s;
      return nullptr;
    }

    void
    Simulator::take_snapshot()
    {
      const auto &sim = params.simulation;
      if (!sim.global_step_guard_rollback ||
          !components.elements->guard_armed(sim.global_step_guard))
        {
          // Not needed (any more): free the copies.
          for (auto &s : snapshots)
            std::string().swap(s.bytes);
          return;
        }
      if (n_step < next_snapshot)
        return;
      const double         start = now();
      Checkpoint::OArchive ar;
      serialize(ar);
      snapshots[1]       = std::move(snapshots[0]);
      snapshots[0].bytes = ar.bytes();
      snapshots[0].step  = n_step;
      snapshots[0].time  = t;
      // At most 0.5 % of the run's time: the interval grows with the copy's
      // cost against a step's (at least 500 steps).
      const double       copy  = now() - start;
      const unsigned int since = n_step - last_snapshot_step;
      unsigned int       every = 500;
      if (since > 0)
        {
          const double step = (start - last_snapshot_wall) / since;
          if (step > 0)
            every = std::max(every,
                             static_cast<unsigned int>(
                               std::min(1e9, std::ceil(200 * copy / step))));
        }
      next_snapshot      = n_step + every;
      last_snapshot_step = n_step;
      last_snapshot_wall = now();
    }

    void
    Simulator::roll_back()
    {
      const Snapshot *s = usable_snapshot();
      Assert(s != nullptr, ExcInternalError());
      const auto record = components.elements->guard_record();
      {
        const std::string    bytes = s->bytes;
        Checkpoint::IArchive ar(bytes, "the guard's copy of the state");
        serialize(ar);
      }
      components.elements->restore_guard(record);
      // The copy's bounds for the next step hold the global step: the
      // element bound from this step on.
      time_step.cap(components.elements->element_bound());
      rollback_pending = false;
      rolled_back      = true;
      rolled_back_to   = n_step;
      for (auto &c : snapshots)
        std::string().swap(c.bytes);
      const std::string m =
        guard_message + "; rolled back to step " + std::to_string(n_step) +
        " (t = " + number(t) +
        " s), a copy of the state from before the growth, and continued "
        "from there";
      setup_.warnings.push_back(m);
      log("warning: " + m);
    }

    void
    Simulator::component_passes(const double dt, const unsigned int first)
    {
      if (first == 0)
        time_step.begin();
      for (unsigned int k = first; k < components.list.size(); ++k)
        {
          auto            &c = *components.list[k];
          const StepBounds b = c.compute(state_, dt, time_step.dt_critical);
          time_step.add(b, c.stiffness_limit(), c.motion_limit());
          // Nodes whose elements have all failed become particles; newly
          // exposed faces become master segments, and the new particles
          // slaves (eroding contact).
          if (c.topology_changed(state_))
            for (auto &other : components.list)
              other->update_topology(state_, t);
        }
    }

    void
    Simulator::write_history()
    {
      writer_->write_history(energy_account.balance());
      // bodies.csv: the velocities are leapfrog's v_{n+1/2} (at the end of
      // a run the synchronous v_n), the energies those of history.csv's row.
      writer_->write_bodies(
        t,
        n_step,
        Output::Writer::body_sums(state_,
                                  setup_,
                                  particles() ? &particles()->is_particle() :
                                                nullptr,
                                  components.elements->body_internal(),
                                  components.elements->body_eroded()));
      if (!contact_interfaces.empty())
        {
          std::vector<double> f(3 * contact_interfaces.size(), 0.);
          if (components.contact)
            {
              const auto &last = components.contact->result();
              for (std::size_t k = 0;
                   k < f.size() && k < last.interface_force.size();
                   ++k)
                f[k] += last.interface_force[k];
            }
          const auto &wall = energy_account.wall_force();
          for (std::size_t k = 0; k < f.size() && k < wall.size(); ++k)
            f[k] += wall[k];
          writer_->write_contact_forces(t, n_step, contact_interfaces, f);
        }
    }

    void
    Simulator::write_frame(const bool last)
    {
      const bool new_frame = writer_->last_frame_time() < t;
      if (writer_->write_frame(state_, t, n_step, last) && particles())
        writer_->write_particles(state_,
                                 particles()->nodes(),
                                 particles()->radii(),
                                 particles()->specific_energies(),
                                 particles()->temperatures());
      if (!new_frame)
        return;
      if (params.output.write_render_states)
        {
          const std::vector<unsigned int>  none;
          const std::vector<double>        no_radii;
          const Particles::ParticleSystem *ps = particles();
          writer_->write_render_state(state_,
                                      t,
                                      n_step,
                                      ps ? ps->nodes() : none,
                                      ps ? ps->radii() : no_radii);
        }
      if (fragments)
        {
          last_fragments =
            fragments->compute(state_, particles()->is_particle());
          writer_->write_fragments(t, n_step, last_fragments);
        }
      if (cloud)
        {
          const std::vector<unsigned int> none;
          const std::vector<double>       no_temperatures;
          const auto                     *ps = particles();
          cloud->series.push_back(
            cloud->measure(state_,
                           t,
                           ps ? ps->nodes() : none,
                           ps ? ps->temperatures() : no_temperatures));
          writer_->write_cloud(n_step, cloud->series.back());
        }
    }

    namespace
    {
      volatile std::sig_atomic_t interrupt_signal = 0;

      extern "C" void
      on_interrupt(int signal)
      {
        interrupt_signal = signal;
      }

    } // namespace

    template <class Archive>
    void
    Simulator::serialize(Archive &ar)
    {
      ar &time_step &added_mass_fraction &t &n_step &energy_account &schedule
        &wall_nodes &last_fragments &state_;
      for (auto &c : components.list)
        if constexpr (Archive::loading)
          c->load(ar);
        else
          c->save(ar);
      if (cloud)
        ar &*cloud;
      ar &*writer_;
    }

    void
    Simulator::write_checkpoint()
    {
      Checkpoint::OArchive ar;
      serialize(ar);
      Checkpointer(params, writer_->directory())
        .write(ar.bytes(), {t, n_step}, state_);
      if (auto *c = schedule.find("checkpoint"))
        c->ran_at(now());
    }

    void
    Simulator::read_checkpoint()
    {
      // Every check against this scene comes before the payload is read:
      // reading it cuts the run's csv files back to the checkpoint.
      const Checkpointer   checkpoint(params, writer_->directory());
      const std::string    payload = checkpoint.read(state_, setup_.warnings);
      Checkpoint::IArchive ar(payload, checkpoint.file());
      serialize(ar);
      AssertThrow(ar.remaining() == 0,
                  ExcInput("--restart: '" + checkpoint.file() +
                           "' does not match this scene"));
      log("restart: from the checkpoint at step " + std::to_string(n_step) +
          ", t = " + number(t) + " s");
      for (const auto &w : setup_.warnings)
        if (w.rfind("--restart", 0) == 0)
          log("warning: " + w);
    }

    void
    Simulator::run()
    {
      const auto  &sim        = params.simulation;
      const double wall_start = now();
      // The throughput is that of this run's loop (after a restart too).
      wall_output        = 0;
      steps_at_run_start = n_step;
      wall_run_start     = wall_start;
      schedule.start(wall_start);
      // SIGINT and SIGTERM end the run after the current step, with a
      // checkpoint (the handler only sets a flag).
      interrupt_signal = 0;
      auto old_int     = std::signal(SIGINT, on_interrupt);
      auto old_term    = std::signal(SIGTERM, on_interrupt);
      struct RestoreSignals
      {
        void (*i)(int), (*t)(int);
        ~RestoreSignals()
        {
          std::signal(SIGINT, i);
          std::signal(SIGTERM, t);
        }
      } restore{old_int, old_term};
      {
        // The timer's sections do not overlap: "time steps" is left while
        // frames and checkpoints are written (only then, not every step).
        struct Section
        {
          TimerOutput &timer;
          bool         active = true;
          Section(TimerOutput &timer)
            : timer(timer)
          {
            timer.enter_subsection("time steps");
          }
          ~Section()
          {
            if (active)
              timer.leave_subsection("time steps");
          }
        } physics(timer);
        // The schedule's outputs with a section of their own (frames,
        // checkpoints) pause the step's.
        timing = [&](const std::string           &name,
                     const std::function<void()> &work) {
          timer.leave_subsection("time steps");
          physics.active = false;
          {
            TimerOutput::Scope out(timer, name);
            work();
          }
          timer.enter_subsection("time steps");
          physics.active = true;
        };
        struct PlainTiming
        {
          Output::Schedule::Timing &timing;
          ~PlainTiming()
          {
            timing = plain_timing;
          }
        } restore_timing{timing};
        // The global step guard's copies of the state (take_snapshot) and
        // its rollback belong to the run's loop: a caller stepping by
        // itself sees time move forward only.
        struct Running
        {
          bool &flag;
          ~Running()
          {
            flag = false;
          }
        } running_now{running};
        running            = true;
        next_snapshot      = n_step;
        last_snapshot_step = n_step;
        last_snapshot_wall = now();
        take_snapshot();
        while (t < sim.end_time * (1 - 1e-12) &&
               (sim.maximum_steps == 0 || n_step < sim.maximum_steps))
          {
            step();
            if (rollback_pending)
              roll_back();
            else
              take_snapshot();
            wall_output += run_schedule(Output::Phase::after_step);
            if (interrupt_signal != 0)
              {
                const int signal = interrupt_signal;
                write_checkpoint();
                writer_->write_history(energy_account.balance());
                write_summary(run_figures(now() - wall_start));
                throw ExcInterrupted(
                  std::string(signal == SIGINT ? "SIGINT" : "SIGTERM") +
                  ": stopped after step " + std::to_string(n_step) +
                  " at t = " + number(t) +
                  " s with a checkpoint; continue with\n  shatter " +
                  params.file_name + " --restart " + writer_->directory() +
                  " (with the same --set options and --threads " +
                  std::to_string(MultithreadInfo::n_threads()) +
                  " for a bitwise identical result)");
              }
          }
      }
      const double wall_loop = now() - wall_start;

      // Synchronous velocities and the final energies at t_end.
      const NodeResult n = integrator->node_pass(time_step.dt_old, 0, t);
      energy_account.set_dt(0);
      record_energy(n, true);
      write_history();
      writer_->write_probes(state_, t, n_step);
      write_frame(true);
      writer_->flush();

      const RunFigures run = run_figures(wall_loop);
      log_table1(run);
      if (fragments)
        writer_->write_fragment_masses(last_fragments);
      write_summary(run);
      if (options.verbose)
        timer.print_summary();
    }

    void
    Simulator::print_progress(const Output::Moment &m)
    {
      const double       rate = t / (m.wall - wall_run_start);
      std::ostringstream s;
      s << "step " << n_step << "  t = " << std::setprecision(4) << t
        << " s  dt = " << energy_account.balance().dt << " s ("
        << TimeStepControl::limit_names[time_step.current_limit]
        << ")  energy error " << std::setprecision(2)
        << energy_account.balance().error() << "  ETA " << std::setprecision(3)
        << (params.simulation.end_time - t) / rate << " s";
      log(s.str());
    }

    RunFigures
    Simulator::run_figures(const double wall_loop) const
    {
      RunFigures r;
      r.scene             = params.file_name;
      r.resolution        = params.scene.resolution;
      r.threads           = MultithreadInfo::n_threads();
      r.steps             = n_step;
      r.steps_this_run    = n_step - steps_at_run_start;
      r.end_time          = t;
      r.wall_seconds      = wall_loop;
      r.output_seconds    = wall_output;
      r.node_pass_seconds = wall_nodes;
      r.cpu_seconds       = process_cpu_seconds();
      r.cells             = state_.elements.n;
      r.vertices          = state_.nodes.n;
      r.particles         = particles() ? particles()->n_particles() : 0;
      r.frames            = writer_->n_frames();
      r.frame_interval    = params.output.frame_interval;
      return r;
    }

    void
    Simulator::log_table1(const RunFigures &run)
    {
      log("done: " + std::to_string(run.steps) + " steps to t = " +
          number(run.end_time) + " s in " + number(run.wall_seconds) +
          " s wall (output " + number(run.output_seconds) + " s), " +
          number(run.element_cycles_per_second()) +
          " element-cycles/s without output, energy error " +
          number(energy_account.balance().error(), 3) + " (max " +
          number(energy_account.max_relative_error(), 3) + ")");
      log(run.table1_line());
    }

    void
    Simulator::write_summary(const RunFigures &run)
    {
      Summary summary(run);
      for (const auto &c : components.list)
        c->write_summary(summary.root(), state_);
      if (fragments)
        summary.add_fragments(last_fragments);
      if (cloud && !cloud->series.empty())
        summary.add_debris_cloud(*cloud, params.output.cloud_bumper);
      if (rolled_back)
        summary.root()["global_time_step"]["guard_rolled_back_to_step"] =
          rolled_back_to;
      summary.add_setup(setup_);
      summary.add_probes(writer_->probes());
      summary.add_time_steps(time_step, added_mass_fraction);
      summary.add_energy(energy_account, state_.nodes.mass);
      summary.add_peak_memory();
      summary.add_bodies(state_, setup_);
      summary.add_timers(timer);
      summary.write(writer_->directory());
    }
  } // namespace Time
} // namespace shatter
