#include <shatter/base/wall_clock.h>
#include <shatter/time/step_components.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

using namespace dealii;

namespace shatter
{
  namespace Time
  {
    namespace
    {
      using WallClock::now;
    } // namespace

    ElementStep::ElementStep(Integrator                       &integrator,
                             std::unique_ptr<GlobalStableStep> global,
                             const unsigned int                n_bodies,
                             std::function<void(const ElementResult &)> check)
      : SerializedStepComponent<ElementStep>("element pass")
      , integrator(integrator)
      , global(std::move(global))
      , check(std::move(check))
      , body_internal_(n_bodies, 0.)
      , body_eroded_(n_bodies, 0.)
    {}

    StepBounds
    ElementStep::compute(State::State &, const double dt, const double)
    {
      const double        start = now();
      const ElementResult r     = integrator.element_pass(dt);
      wall_seconds += now() - start;
      check(r);
      internal += r.internal_work;
      eroded += r.eroded_internal;
      const auto &ranges = integrator.element_ranges();
      const auto &rr     = integrator.range_results();
      for (unsigned int k = 0; k < rr.size(); ++k)
        {
          body_internal_[ranges[k].body] += rr[k].internal_work;
          body_eroded_[ranges[k].body] += rr[k].eroded_internal;
        }
      eroded_by_time_step += r.eroded_by_time_step;
      element_bound_ = r.dt_min;
      StepBounds b;
      b.dt_stable = stable_bound(r.dt_min);
      b.element   = r.dt_element;
      return b;
    }

    double
    ElementStep::stable_bound(const double dt_bound)
    {
      if (!global)
        return dt_bound;
      const double start = now();
      const double dt    = global->stable_step(dt_bound);
      wall_seconds += now() - start;
      return dt;
    }

    std::string
    ElementStep::guard(const double       time,
                       const unsigned int step,
                       const double       error,
                       const double       threshold)
    {
      if (!global || global->has_fallen_back() || !(threshold > 0) ||
          !std::isfinite(error))
        return "";
      // The least error of the last guard_window steps (a ring): an
      // instability grows from it.
      double least = std::abs(error);
      for (const double e : recent_errors)
        least = std::min(least, e);
      if (recent_errors.size() < guard_window)
        recent_errors.push_back(std::abs(error));
      else
        recent_errors[step % guard_window] = std::abs(error);
      if (std::abs(error) - least <= threshold)
        return "";
      global->fall_back();
      guard_time = time;
      guard_step = step;
      guard_from = least;
      guard_to   = std::abs(error);
      std::ostringstream m;
      m << "global step guard: the energy error grew from " << least << " to "
        << std::abs(error) << " over the last " << guard_window
        << " steps (t = " << time << " s, step " << step
        << ", more than 'Simulation/Global step guard' = " << threshold
        << "): the element bound from now on";
      return m.str();
    }

    bool
    ElementStep::topology_changed(const State::State &state)
    {
      const auto &failed = state.elements.failed;
      if (failed.empty())
        return false;
      const std::size_t n = std::count(failed.begin(), failed.end(), 1);
      if (n == n_failed)
        return false;
      n_failed = n;
      return true;
    }

    void
    ElementStep::write_summary(Json::Value        &root,
                               const State::State &state) const
    {
      root["element_pass_seconds"] = wall_seconds;
      root["eroded_by_time_step"]  = Json::UInt64(eroded_by_time_step);
      if (global)
        {
          Json::Value &g          = root["global_time_step"];
          g["estimates"]          = global->n_estimates();
          g["products"]           = global->n_products();
          g["last_step"]          = global->last_global_step();
          g["last_element_bound"] = global->last_element_step();
          g["guard_fired"]        = global->has_fallen_back();
          if (guard_time >= 0)
            {
              g["guard_time"]       = guard_time;
              g["guard_step"]       = guard_step;
              g["guard_error_from"] = guard_from;
              g["guard_error_to"]   = guard_to;
            }
        }
      const auto &el = state.elements;
      if (!el.crack_energy.empty())
        {
          double       energy  = 0;
          unsigned int cracked = 0, started = 0;
          for (unsigned int e = 0; e < el.n; ++e)
            {
              energy += el.crack_energy[e];
              cracked += el.cracked[e];
              started += el.crack_strain[e] > 0;
            }
          Json::Value &c         = root["cracks"];
          c["started"]           = started;
          c["fully_cracked"]     = cracked;
          c["dissipated_energy"] = energy;
        }
    }

    ContactStep::ContactStep(std::unique_ptr<Contact::ContactSolver> solver)
      : SerializedStepComponent<ContactStep>(
          "contact",
          TimeStepControl::limit_contact_stiffness,
          TimeStepControl::limit_contact_motion)
      , solver_(std::move(solver))
    {}

    void
    ContactStep::update_topology(const State::State &state, const double)
    {
      const double start = now();
      solver_->update_surfaces(state);
      wall_seconds += now() - start;
    }

    StepBounds
    ContactStep::compute(State::State &state,
                         const double  dt,
                         const double  dt_critical)
    {
      const double start = now();
      last               = solver_->compute(state, dt, dt_critical);
      energy -= last.work;
      // The kinematic contact's dissipation, now heat in the elements.
      if (last.heat != 0 && heat_sink)
        {
          energy -= last.heat;
          for (unsigned int b = 0; b < last.body_heat.size(); ++b)
            if (last.body_heat[b] != 0)
              heat_sink(b, last.body_heat[b]);
        }
      friction += last.friction;
      max_active     = std::max(max_active, last.n_active);
      max_mesh_pairs = std::max(max_mesh_pairs, last.n_mesh_pairs);
      plane_force.resize(3 * last.plane_force.size());
      for (unsigned int p = 0; p < last.plane_force.size(); ++p)
        for (unsigned int d = 0; d < 3; ++d)
          plane_force[3 * p + d] = last.plane_force[p][d];
      StepBounds b;
      // Weyl: omega^2 of elements and contact add up (TimeStepControl).
      b.omega2    = last.omega2;
      b.dt_motion = last.dt_motion;
      wall_seconds += now() - start;
      return b;
    }

    void
    ContactStep::write_summary(Json::Value &root, const State::State &) const
    {
      root["contact_seconds"]   = wall_seconds;
      Json::Value &c            = root["contact"];
      c["segments"]             = solver_->n_segments();
      c["slaves"]               = solver_->n_slaves();
      c["searches"]             = solver_->n_searches();
      c["incremental_updates"]  = solver_->n_incremental_updates();
      c["search_seconds"]       = solver_->search_seconds();
      c["max_active"]           = max_active;
      c["max_mesh_pairs"]       = max_mesh_pairs;
      c["energy"]               = energy;
      c["friction_dissipation"] = friction;
    }

    ParticleStep::ParticleStep(
      std::unique_ptr<Particles::ParticleSystem> system)
      : SerializedStepComponent<ParticleStep>(
          "particles",
          TimeStepControl::limit_particle_stiffness,
          TimeStepControl::limit_particle_motion)
      , system_(std::move(system))
    {}

    void
    ParticleStep::update_topology(const State::State &state, const double t)
    {
      const double start = now();
      // Particles at t = 0 are bodies that start as particles: they keep
      // their radii.
      system_->update(state, t > 0);
      wall_seconds += now() - start;
    }

    StepBounds
    ParticleStep::compute(State::State &state, const double dt, const double)
    {
      StepBounds b;
      if (system_->n_particles() == 0)
        return b;
      const double start = now();
      const auto   r     = system_->compute(state, dt);
      potential          = r.potential;
      dissipation += r.dissipation;
      creation += r.created;
      // Weyl, as the contact's: the pairs' omega^2 adds to the others'.
      b.omega2    = r.omega2;
      b.dt_motion = r.dt_motion;
      wall_seconds += now() - start;
      return b;
    }

    void
    ParticleStep::write_summary(Json::Value        &root,
                                const State::State &state) const
    {
      root["particle_seconds"]     = wall_seconds;
      Json::Value &p               = root["particles"];
      p["count"]                   = system_->n_particles();
      p["neighbour_builds"]        = system_->n_neighbour_builds();
      p["neighbour_build_seconds"] = system_->neighbour_build_seconds();
      p["mean_neighbours"]         = system_->mean_neighbours();
      p["potential"]               = potential;
      p["damping_dissipation"]     = dissipation;
      p["creation_energy"]         = creation;
      // What the particles carry from their failed elements: internal
      // energy, temperature, the molten mass (temperature at or above the
      // body's melting temperature).
      const auto         &nodes = system_->nodes();
      const auto         &u     = system_->specific_energies();
      const auto         &T     = system_->temperatures();
      double              m_all = 0, U = 0, mT = 0, m_molten = 0;
      std::vector<double> body_mass(melting.size(), 0.),
        body_molten(melting.size(), 0.);
      for (unsigned int k = 0; k < nodes.size(); ++k)
        {
          const double       m = state.nodes.mass[nodes[k]];
          const unsigned int b = state.nodes.body[nodes[k]];
          m_all += m;
          U += m * u[k];
          mT += m * T[k];
          const bool molten =
            b < melting.size() && melting[b] > 0 && T[k] >= melting[b];
          if (molten)
            m_molten += m;
          if (b < melting.size())
            {
              body_mass[b] += m;
              body_molten[b] += molten ? m : 0.;
            }
        }
      p["internal_energy"]      = U;
      p["mean_temperature"]     = m_all > 0 ? mT / m_all : 0.;
      p["molten_mass_fraction"] = m_all > 0 ? m_molten / m_all : 0.;
      Json::Value molten(Json::objectValue);
      for (unsigned int b = 0; b < melting.size(); ++b)
        if (melting[b] > 0 && b < body_names.size())
          molten[body_names[b]] =
            body_mass[b] > 0 ? body_molten[b] / body_mass[b] : 0.;
      p["molten_mass_fraction_by_body"] = molten;
    }

    namespace
    {
      /**
       * The kinematic walls of the node pass from the scene's rigid planes
       * (with their wave release and ground materials), given to
       * @p integrator; @p penalty_planes tells whether a plane is left for
       * the contact solver.  Returns the number of kinematic walls.
       */
      unsigned int
      configure_kinematic_walls(const AllParameters             &params,
                                State::State                    &state,
                                const State::Setup              &setup,
                                Integrator                      &integrator,
                                const std::vector<std::uint8_t> *particle,
                                bool                            &penalty_planes)
      {
        // Kinematic walls act in the node pass; the contact solver has the
        // penalty planes and the meshes (and is not made without them).
        KinematicWalls walls;
        walls.n_planes    = params.scene.rigid_planes.size();
        walls.n_bodies    = setup.bodies.size();
        walls.particle    = particle;
        bool wave_release = false, half_space = false;
        penalty_planes = false;
        for (unsigned int p = 0; p < params.scene.rigid_planes.size(); ++p)
          {
            const auto &pl = params.scene.rigid_planes[p];
            if (pl.enforcement !=
                Contact::RigidPlaneParameters::Enforcement::kinematic)
              {
                penalty_planes = true;
                continue;
              }
            KinematicWall w;
            w.plane        = p;
            w.friction     = pl.friction;
            w.wave_release = pl.wave_release && pl.ground_material.empty();
            wave_release   = wave_release || w.wave_release;
            if (!pl.ground_material.empty())
              {
                const auto &g =
                  params.scene
                    .materials[params.scene.material_index(pl.ground_material)];
                const double c    = g.p_wave_speed();
                w.impedance       = g.density * c;
                w.layer_stiffness = g.density * c * c / pl.ground_thickness;
                half_space        = true;
              }
            for (unsigned int d = 0; d < 3; ++d)
              {
                w.point[d]    = pl.point[d];
                w.normal[d]   = pl.normal[d];
                w.velocity[d] = pl.velocity[d];
              }
            walls.walls.push_back(w);
          }
        if (!walls.walls.empty())
          {
            // The walls' memory of the impacts (doc/theory.md section 8, wave
            // release): kept by a restart, whose state arrives after this
            // set-up.
            if (wave_release)
              {
                std::vector<double> c_p;
                for (const auto &b : setup.bodies)
                  c_p.push_back(
                    params.scene.materials[b.material].p_wave_speed());
                walls.wave_time = kinematic_wave_times(state, c_p);
                auto &nodes     = state.nodes;
                if (nodes.wall_contact.size() != nodes.n)
                  {
                    nodes.wall_contact.assign(nodes.n, 0);
                    nodes.wall_impulse.assign(nodes.n, 0.);
                    nodes.wall_energy.assign(nodes.n, 0.);
                    nodes.wall_force_peak.assign(nodes.n, 0.);
                    nodes.wall_force_envelope.assign(nodes.n, 0.);
                  }
              }
            if (half_space)
              walls.ground_triangles = kinematic_boundary_triangles(state);
            integrator.set_kinematic_walls(walls);
          }

        return walls.walls.size();
      }
    } // namespace

    StepComponents
    make_step_components(const AllParameters                       &params,
                         State::State                              &state,
                         const State::Setup                        &setup,
                         Integrator                                &integrator,
                         std::function<void(const ElementResult &)> check)
    {
      StepComponents c;
      {
        std::unique_ptr<GlobalStableStep> global;
        if (params.simulation.global_stable_step && state.elements.n > 0)
          {
            // The elements' own mass rho_0 V_0 (the mass scaling's addition
            // is in the nodes' lumped mass).
            std::vector<double> m(state.elements.n);
            for (unsigned int e = 0; e < state.elements.n; ++e)
              m[e] = params.scene
                       .materials[setup.bodies[state.elements.body[e]].material]
                       .density *
                     state.elements.volume0[e];
            global = std::make_unique<GlobalStableStep>(
              state,
              integrator.element_ranges(),
              std::move(m),
              params.simulation.global_estimate_interval);
          }
        auto e     = std::make_unique<ElementStep>(integrator,
                                               std::move(global),
                                               setup.bodies.size(),
                                               std::move(check));
        c.elements = e.get();
        c.list.push_back(std::move(e));
      }

      std::vector<double> bulk;
      for (const auto &b : setup.bodies)
        bulk.push_back(params.scene.materials[b.material].bulk_modulus());
      std::unique_ptr<ParticleStep> particles;
      if (!state.elements.failed.empty())
        particles = std::make_unique<ParticleStep>(
          std::make_unique<Particles::ParticleSystem>(params.particles,
                                                      state,
                                                      bulk));
      if (particles)
        {
          std::vector<std::string> names;
          std::vector<double>      melting;
          for (const auto &b : setup.bodies)
            {
              const auto &m = params.scene.materials[b.material];
              names.push_back(b.name);
              melting.push_back(m.hydrodynamic() && m.thermal ?
                                  m.thermal_parameters.melting_temperature :
                                  0.);
            }
          particles->set_bodies(std::move(names), std::move(melting));
        }

      bool penalty_planes = false;
      c.n_kinematic_walls =
        configure_kinematic_walls(params,
                                  state,
                                  setup,
                                  integrator,
                                  particles ?
                                    &particles->system().is_particle() :
                                    nullptr,
                                  penalty_planes);

      // Penalty contact before the particles: the order in which their
      // forces add up and their bounds combine.  The kinematic contact
      // after them: its impulses close the gaps the other forces leave.
      const bool kinematic_contact =
        params.contact.mesh_contact &&
        params.contact.enforcement ==
          Contact::ContactParameters::Enforcement::kinematic;
      if (particles && kinematic_contact)
        {
          c.particles = particles.get();
          c.list.push_back(std::move(particles));
        }
      if (params.contact.mesh_contact || penalty_planes)
        {
          auto solver = std::make_unique<Contact::ContactSolver>(
            params.contact, params.scene.rigid_planes, state, bulk);
          if (kinematic_contact)
            {
              std::vector<double> density, specific_heat;
              for (const auto &b : setup.bodies)
                {
                  const auto &m = params.scene.materials[b.material];
                  density.push_back(m.hydrodynamic() ? m.density : 0.);
                  specific_heat.push_back(m.hydrodynamic() && m.thermal ?
                                            m.thermal_parameters.specific_heat :
                                            0.);
                }
              solver->set_heat_capacity(std::move(density),
                                        std::move(specific_heat));
            }
          auto contact = std::make_unique<ContactStep>(std::move(solver));
          if (kinematic_contact)
            {
              ElementStep *elements = c.elements;
              contact->set_heat_sink(
                [elements](const unsigned int b, const double H) {
                  elements->add_heat(b, H);
                });
            }
          c.contact = contact.get();
          c.list.push_back(std::move(contact));
        }
      if (particles)
        {
          c.particles = particles.get();
          c.list.push_back(std::move(particles));
        }
      return c;
    }
  } // namespace Time
} // namespace shatter
