#include <shatter/base/exceptions.h>
#include <shatter/base/parameters.h>
#include <shatter/base/wall_clock.h>
#include <shatter/scene/all_parameters.h>
#include <shatter/time/simulator.h>
#include <shatter/verification/cases.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

using namespace dealii;

namespace shatter
{
  namespace Verification
  {
    namespace
    {
      std::string
      str(const double x, const int digits = 3)
      {
        std::ostringstream s;
        s.precision(digits);
        s << x;
        return s.str();
      }

      /**
       * The entries every case appends to its scene: the resolution (a
       * factor on every element size, as Scene/Resolutions), the safety
       * factor, the output directory, no frames.
       */
      std::string
      common_entries(const Settings &settings, const std::string &directory)
      {
        std::ostringstream s;
        s.precision(17);
        s << "subsection Scene\n  set Resolutions = study: "
          << settings.size_factor << "\n  set Resolution = study\nend\n"
          << "subsection Simulation\n  set Output directory = " << directory
          << "\n";
        if (settings.time_step_factor > 0)
          s << "  set Time step safety factor = " << settings.time_step_factor
            << "\n";
        if (!settings.stable_time_step.empty())
          s << "  set Stable time step = " << settings.stable_time_step << "\n";
        s << "end\nsubsection Output\n  set Write frames = false\nend\n";
        return s.str();
      }

      /**
       * The boundary conditions of a box-shaped bar in uniaxial strain on
       * a wall: fixed at z = 0 (boundary id 4), rollers on the four sides.
       */
      std::string
      confined_bar_on_wall(const std::string &body)
      {
        return "subsection Boundary condition wall\n  set Body = " + body +
               "\n  set Type = fixed\n  set Boundary ids = 4\nend\n"
               "subsection Boundary condition sides_x\n  set Body = " +
               body +
               "\n  set Type = roller\n  set Boundary ids = 0, 1\n  set Normal = 1, 0, 0\nend\n"
               "subsection Boundary condition sides_y\n  set Body = " +
               body +
               "\n  set Type = roller\n  set Boundary ids = 2, 3\n  set Normal = 0, 1, 0\nend\n";
      }

      /**
       * The bar of cases 1 and 3: a box of cross-section 1 x 1 mm and
       * length @p length [m] of @p material, meshed at @p h [m], moving at
       * @p velocity [m/s] along -z onto a fixed wall in uniaxial strain.
       */
      std::string
      confined_bar(const std::string &material,
                   const double       length,
                   const double       h,
                   const double       velocity)
      {
        std::ostringstream s;
        s.precision(17);
        s << "subsection Scene\n  set Bodies = bar\n  set Materials = "
          << material
          << "\n  set Boundary conditions = wall, sides_x, sides_y\nend\n"
          << "subsection Body bar\n  set Material = " << material
          << "\n  set Initial velocity = 0, 0, " << -velocity
          << "\n  subsection Mesh\n    set Shape = box\n"
          << "    set Upper corner = 0.001, 0.001, " << length
          << "\n    set Element size = " << h << "\n  end\nend\n"
          << confined_bar_on_wall("bar");
        return s.str();
      }

      using WallClock::now;

      /**
       * Set up and step the scene @p text to its end time, calling
       * @p observe after every step; fills the cost figures of @p r.
       */
      void
      run_scene(const std::string                            &text,
                const std::string                            &name,
                const Settings                               &settings,
                Result                                       &r,
                const std::function<void(Time::Simulator &)> &before,
                const std::function<void(Time::Simulator &)> &observe,
                const std::function<void(Time::Simulator &)> &after = nullptr)
      {
        const double                start = now();
        const Parameters::InputFile input =
          Parameters::InputFile::from_string(text, name);
        const AllParameters params = AllParameters::read(input);
        Time::RunOptions    options;
        options.overwrite = true;
        options.verbose   = settings.verbose;
        Time::Simulator sim(params, options);
        sim.setup();
        if (before)
          before(sim);
        if (observe)
          while (sim.time() < params.simulation.end_time * (1 - 1e-12) &&
                 (params.simulation.maximum_steps == 0 ||
                  sim.n_steps() < params.simulation.maximum_steps))
            {
              sim.step();
              observe(sim);
            }
        // The whole run, or (after the steps above) its end: the final
        // energies with the synchronous velocities, history and summary.
        sim.run();
        r.max_energy_error = sim.max_relative_energy_error();
        if (after)
          after(sim);
        r.wall_seconds = now() - start;
        // The resolution of the mesh as it came out (CGAL and the refined
        // cylinder do not follow the size factor exactly): the edge of a
        // cube of six mean elements, (6 V / N)^(1/3).
        {
          double volume = 0;
          for (const double v : sim.state().elements.volume0)
            volume += v;
          r.element_size = std::cbrt(6 * volume / sim.state().elements.n);
        }
        r.elements         = sim.state().elements.n;
        r.nodes            = sim.state().nodes.n;
        r.steps            = sim.n_steps();
        r.min_time_step    = sim.min_time_step();
        r.time_step_factor = params.simulation.time_step_factor;
      }

      Quantity
      relative(const std::string &name,
               const double       value,
               const double       reference,
               const double       tolerance)
      {
        Quantity q;
        q.name      = name;
        q.value     = value;
        q.reference = reference;
        q.tolerance = tolerance;
        return q;
      }

      Quantity
      bound(const std::string &name, const double value, const double tolerance)
      {
        Quantity q;
        q.name      = name;
        q.value     = value;
        q.tolerance = tolerance;
        q.relative  = false;
        return q;
      }
    } // namespace

    double
    Quantity::error() const
    {
      return relative ? std::abs(value - reference) / std::abs(reference) :
                        std::abs(value);
    }

    Result
    elastic_wave(const Settings &settings)
    {
      // A steel bar of length L moving at v0 onto a fixed end carries the
      // stress rho c_p v0 behind a front running at c_p = sqrt((lambda +
      // 2G)/rho); the front stops the material at z at t = z/c_p and
      // reaches the free end at L/c_p, where the end velocity reverses.
      const double E = 210e9, nu = 0.3, rho = 7850, v0 = 10, L = 0.1;
      const double lambda     = E * nu / ((1 + nu) * (1 - 2 * nu)),
                   G          = E / (2 * (1 + nu));
      const double      c     = std::sqrt((lambda + 2 * G) / rho);
      const double      sigma = rho * c * v0;
      const std::string text  = R"(
subsection Simulation
  set End time = )" + str(1.4 * L / c, 17) +
                               R"(
end
subsection Output
  set Probe points = 0.0005, 0.0005, 0.05
end
subsection Material steel
  set Model = hypoelastic
  set Density = 7850
  set Young's modulus = 210e9
  set Poisson's ratio = 0.3
end
)" + confined_bar("steel", L, 0.0005, v0) +
                               common_entries(settings, settings.directory);
      Result r;
      r.case_name = "elastic_wave";

      std::vector<unsigned int> free_end, mid;
      unsigned int              probe = 0;
      double plateau = 0, plateau_time = 0, t_old = 0, t_mid = -1, t_end = -1;
      double v_mid_old = -v0, v_end_old = -v0;
      auto   mean_vz = [](const State::State              &state,
                        const std::vector<unsigned int> &set) {
        double v = 0;
        for (const auto i : set)
          v += state.nodes.v[3 * i + 2] / set.size();
        return v;
      };
      run_scene(
        text,
        "elastic_wave.prm",
        settings,
        r,
        [&](Time::Simulator &sim) {
          const auto &state = sim.state();
          probe             = sim.writer().probes()[0].element;
          for (unsigned int i = 0; i < state.nodes.n; ++i)
            {
              if (std::abs(state.nodes.x0[3 * i + 2] - L) < 1e-9)
                free_end.push_back(i);
              if (std::abs(state.nodes.x0[3 * i + 2] - L / 2) < 1e-9)
                mid.push_back(i);
            }
          AssertThrow(!free_end.empty() && !mid.empty(),
                      ExcMessage(
                        "elastic_wave: no nodes at mid-length or at "
                        "the free end (element size must divide 5 cm)"));
        },
        [&](Time::Simulator &sim) {
          // v is v_{n+1/2}: crossings are interpolated at half steps.
          const auto  &state = sim.state();
          const double t     = sim.time();
          const double dt    = t - t_old;
          const double th    = t_old + dt / 2;
          const double v_mid = mean_vz(state, mid),
                       v_end = mean_vz(state, free_end);
          if (t_mid < 0 && v_mid >= -v0 / 2)
            t_mid = th - dt + dt * (-v0 / 2 - v_mid_old) / (v_mid - v_mid_old);
          if (t_end < 0 && v_end >= 0)
            t_end = th - dt + dt * (0 - v_end_old) / (v_end - v_end_old);
          if (t > 0.7 * L / c && t < 1.3 * L / c)
            {
              plateau += -state.elements.stress[6 * probe + 2] * dt;
              plateau_time += dt;
            }
          v_mid_old = v_mid;
          v_end_old = v_end;
          t_old     = t;
        });
      r.notes.push_back("c_p = " + str(c, 5) +
                        " m/s, rho c_p v0 = " + str(sigma) + " Pa");
      r.quantities.push_back(
        relative("mean stress at mid-length over 0.7..1.3 L/c [Pa]",
                 plateau / plateau_time,
                 sigma,
                 0.02));
      r.quantities.push_back(relative(
        "mid-length plane at half velocity [s]", t_mid, L / (2 * c), 0.02));
      r.quantities.push_back(
        relative("free-end velocity reversal [s]", t_end, L / c, 0.02));
      return r;
    }

    namespace
    {
      /** The ball of the Hertz cases (Chung & Ooi 2011): R = 10 mm,
       *  E = 48 GPa, nu = 0.2, rho = 2800, 10 m/s along -z; elements
       *  graded towards the contact point. */
      const std::string hertz_ball = R"(
subsection Material glass
  set Model = hypoelastic
  set Density = 2800
  set Young's modulus = 48e9
  set Poisson's ratio = 0.2
end
subsection Body ball
  set Material = glass
  set Initial velocity = 0, 0, -10
  subsection Mesh
    set Shape = implicit
    set Function expression = sqrt(x^2 + y^2 + (z - 0.010001)^2) - 0.01
    set Size function = min(0.0002 + 0.2 * sqrt(x^2 + y^2 + z^2), 0.003)
    set Interior point = 0, 0, 0.01
    set Bounding radius = 0.0105
    set Element size = 0.003
  end
end
)";

      /** Two equal balls head-on at -+10 m/s, each graded towards the
       *  contact point, with a fine boundary (Facet distance ratio 0.025:
       *  the balls 1 % light instead of 4 %). */
      std::string
      two_spheres_scene()
      {
        std::string upper = hertz_ball, lower = hertz_ball;
        const auto  put =
          [](std::string &t, const std::string &a, const std::string &b) {
            const auto at = t.find(a);
            t.replace(at, a.size(), b);
          };
        put(upper, "Body ball", "Body upper");
        put(lower, "Body ball", "Body lower");
        put(lower,
            "Initial velocity = 0, 0, -10",
            "Initial velocity = 0, 0, 10");
        put(lower, "(z - 0.010001)", "(z + 0.010001)");
        put(lower,
            "Interior point = 0, 0, 0.01",
            "Interior point = 0, 0, -0.01");
        for (std::string *t : {&upper, &lower})
          put(
            *t,
            "    set Element size = 0.003\n",
            "    set Element size = 0.003\n    set Facet distance ratio = 0.025\n");
        // Both material blocks are the same: keep one.
        lower = lower.substr(lower.find("subsection Body"));
        return R"(
subsection Simulation
  set End time = 7e-5
end
subsection Scene
  set Bodies = upper, lower
  set Materials = glass
end
subsection Contact
  set Mesh contact = true
end
)" + upper + lower;
      }

      /** The ball on a rigid plane: penalty (stiff or @p soft), or a
       *  kinematic @p wall. */
      std::string
      plane_scene(const bool wall, const bool soft)
      {
        return R"(
subsection Simulation
  set End time = 6e-5
end
subsection Scene
  set Bodies = ball
  set Materials = glass
  set Rigid planes = ground
end
subsection Rigid plane ground
  set Point = 0, 0, 0
  set Normal = 0, 0, 1
)" +
               std::string(wall ? "  set Enforcement = kinematic\n" :
                                  "  set Enforcement = penalty\n") +
               "end\n" + hertz_ball +
               (soft ?
                  "\nsubsection Contact\n  set Penalty stiffness = soft\nend\n" :
                  "");
      }

      /** The ball on a deformable block of the same glass (mesh contact). */
      std::string
      block_scene()
      {
        return R"(
subsection Simulation
  set End time = 7e-5
end
subsection Scene
  set Bodies = ball, block
  set Materials = glass
end
subsection Contact
  set Mesh contact = true
end
subsection Body block
  set Material = glass
  subsection Mesh
    set Shape = implicit
    set Function expression = max(max(abs(x) - 0.02, abs(y) - 0.02), max(-z - 0.02, z))
    set Size function = min(0.0002 + 0.2 * sqrt(x^2 + y^2 + z^2), 0.004)
    set Interior point = 0, 0, -0.01
    set Bounding radius = 0.035
    set Element size = 0.004
  end
end
)" + hertz_ball;
      }

      /** What a Hertz run measures, step by step. */
      struct HertzObservation
      {
        bool   wall = false, block = false, spheres = false;
        double v0        = 10;
        double masses[2] = {0, 0};
        double t_first = -1, t_last = -1, peak_force = 0, max_force_sum = 0;
        // Two spheres: the smallest energy stored in the contact
        // (negative: the contact has done net work on the bodies) and
        // their final velocities.
        double min_stored = 0, kinetic0 = 0, v_final[2] = {0, 0};
        // Kinematic wall: the impulse of its reported force over the kicks
        // (each over the mean of the steps around it), the momentum at the
        // end.
        double impulse = 0, dt_previous = 0, momentum_end = 0, mass_total = 0;

        void
        start(Time::Simulator &sim)
        {
          const auto &nodes = sim.state().nodes;
          for (unsigned int i = 0; i < nodes.n; ++i)
            {
              masses[nodes.body[i]] += nodes.mass[i];
              kinetic0 += 0.5 * nodes.mass[i] * v0 * v0;
            }
        }

        void
        observe(Time::Simulator &sim)
        {
          const auto  &c     = sim.contact_result();
          const double f     = wall ? (sim.energy().plane_force.size() >= 3 ?
                                         sim.energy().plane_force[2] :
                                         0.) :
                               block || spheres ? c.body_force[0][2] :
                                                  c.plane_force[0][2];
          const auto  &nodes = sim.state().nodes;
          if (wall)
            {
              const double dt = sim.energy().dt;
              impulse += f * 0.5 * (dt_previous + dt);
              dt_previous  = dt;
              momentum_end = mass_total = 0;
              for (unsigned int i = 0; i < nodes.n; ++i)
                {
                  momentum_end += nodes.mass[i] * nodes.v[3 * i + 2];
                  mass_total += nodes.mass[i];
                }
            }
          if (f > 0)
            {
              if (t_first < 0)
                t_first = sim.time();
              t_last = sim.time();
            }
          peak_force = std::max(peak_force, f);
          if (spheres)
            {
              min_stored =
                std::min(min_stored,
                         sim.energy().contact - sim.energy().friction);
              double p[2] = {0, 0};
              for (unsigned int i = 0; i < nodes.n; ++i)
                p[nodes.body[i]] += nodes.mass[i] * nodes.v[3 * i + 2];
              for (unsigned int b = 0; b < 2; ++b)
                v_final[b] = p[b] / masses[b];
            }
          if (block)
            max_force_sum =
              std::max(max_force_sum,
                       (c.body_force[0] + c.body_force[1]).norm() /
                         std::max(std::abs(f), 1.));
        }
      };
    } // namespace

    Result
    hertz(const Settings &settings, const std::string &variant)
    {
      const double R = 0.01, E = 48e9, nu = 0.2, rho = 2800, v0 = 10;
      AssertThrow(variant == "plane" || variant == "soft" ||
                    variant == "block" || variant == "spheres" ||
                    variant == "wall",
                  ExcMessage(
                    "hertz: unknown variant '" + variant +
                    "' (accepted: plane, soft, block, spheres, wall)"));
      HertzObservation o;
      o.wall           = variant == "wall";
      o.block          = variant == "block";
      o.spheres        = variant == "spheres";
      o.v0             = v0;
      const bool  wall = o.wall, block = o.block, spheres = o.spheres;
      std::string text = spheres ? two_spheres_scene() :
                         block   ? block_scene() :
                                   plane_scene(wall, variant == "soft");
      text += common_entries(settings, settings.directory + "_" + variant);

      Result r;
      r.case_name = "hertz_" + variant;
      run_scene(
        text,
        "hertz_" + variant + ".prm",
        settings,
        r,
        [&](Time::Simulator &sim) { o.start(sim); },
        [&](Time::Simulator &sim) { o.observe(sim); });
      // Hertz: E* = E/(1 - nu^2) on the rigid plane, E/(2(1 - nu^2)) for
      // two equal bodies, with the reduced mass of the two.
      // Two spheres: the relative speed 2 v0, the effective radius R/2.
      const double Estar =
        block || spheres ? E / (2 * (1 - nu * nu)) : E / (1 - nu * nu);
      const double m  = block || spheres ? o.masses[0] * o.masses[1] /
                                            (o.masses[0] + o.masses[1]) :
                                           rho * 4. / 3 * M_PI * R * R * R;
      const double Rs = spheres ? R / 2 : R;
      const double vr = spheres ? 2 * v0 : v0;
      const double delta =
        std::pow(15 * m * vr * vr / (16 * Estar * std::sqrt(Rs)), 0.4);
      const double F  = 4. / 3 * Estar * std::sqrt(Rs) * std::pow(delta, 1.5);
      const double tc = 2.9433 * delta / vr;
      const std::string what = spheres           ? "two spheres" :
                               block             ? "deformable block" :
                               variant == "soft" ? "rigid plane, soft penalty" :
                               wall              ? "kinematic rigid wall" :
                                                   "rigid plane";
      r.notes.push_back(what + ": Hertz delta_max = " + str(delta) + " m");
      r.quantities.push_back(
        relative(what + ": contact time [s]", o.t_last - o.t_first, tc, 0.05));
      // Two faceted curved surfaces on linear tetrahedra: the peak force is
      // the more mesh-sensitive figure there (+5.7 % at this mesh).
      r.quantities.push_back(relative(
        what + ": peak force [N]", o.peak_force, F, spheres ? 0.10 : 0.05));
      r.quantities.push_back(
        bound(what + ": max relative energy error", r.max_energy_error, 0.01));
      if (spheres)
        {
          // Restitution (v_upper - v_lower after / (2 v0) before) at most 1,
          // and the contact never gives back more than it was given.
          const double e = (o.v_final[0] - o.v_final[1]) / (2 * v0);
          r.notes.push_back(
            what + ": restitution " + str(e, 4) +
            ", the least energy stored in the contact / impact energy " +
            str(o.min_stored / o.kinetic0, 2));
          r.quantities.push_back(
            bound(what + ": restitution above 1", std::max(e - 1, 0.), 1e-4));
          r.quantities.push_back(
            bound(what + ": energy the contact created / impact energy",
                  std::max(-o.min_stored, 0.) / o.kinetic0,
                  1e-3));
        }
      if (wall)
        {
          // Momentum: the internal forces cancel, so the wall's impulse is
          // the change of the ball's momentum (from -m v0).
          const double dp = o.momentum_end + o.mass_total * v0;
          r.notes.push_back(what + ": rebound speed / impact speed " +
                            str(o.momentum_end / (o.mass_total * v0), 3));
          r.quantities.push_back(
            relative(what + ": impulse of the reported force / momentum change",
                     o.impulse,
                     dp,
                     1e-9));
        }
      if (block)
        r.quantities.push_back(
          bound("block: |sum of the contact forces on the bodies| / force",
                o.max_force_sum,
                1e-10));
      return r;
    }

    Result
    flyer_plate(const Settings &settings)
    {
      // By symmetry, a strength-free copper bar in uniaxial strain moving at
      // v/2 = 500 m/s onto a fixed wall: u_p = 500 m/s, U_s = c0 + s u_p
      // (in the reference coordinate), P = rho0 U_s u_p.
      const double      rho0 = 8930, c0 = 3940, s = 1.489, up = 500;
      const double      Us = c0 + s * up, P = rho0 * Us * up;
      const std::string text = R"(
subsection Simulation
  set End time = 3.2e-6
end
subsection Output
  set Probe points = 0.0005, 0.0005, 0.005; 0.0005, 0.0005, 0.012
end
subsection Material copper
  set Model = visco-elasto-plastic
  set Density = 8930
  set Strength = none          # hydrodynamic: the pressure of the EOS alone
  set Equation of state = mie-gruneisen
  set Artificial viscosity = true
  subsection Mie-Gruneisen
    set Bulk sound speed = 3940
    set Hugoniot slope = 1.489
    set Gruneisen parameter = 2.02
  end
end
)" + confined_bar("copper", 0.02, 0.00025, up) +
                               common_entries(settings, settings.directory);
      Result r;
      r.case_name = "flyer_plate";
      double Z[2] = {0, 0}, t_arrival[2] = {-1, -1}, p_old[2] = {0, 0},
             t_old          = 0;
      unsigned int probe[2] = {0, 0};
      double       plateau = 0, plateau_time = 0;
      run_scene(
        text,
        "flyer_plate.prm",
        settings,
        r,
        [&](Time::Simulator &sim) {
          const auto &state  = sim.state();
          const auto &probes = sim.writer().probes();
          for (unsigned int k = 0; k < 2; ++k)
            {
              probe[k] = probes[k].element;
              for (const auto n : state.elements.nodes[probe[k]])
                Z[k] += 0.25 * state.nodes.x0[3 * n + 2];
            }
        },
        [&](Time::Simulator &sim) {
          const double t = sim.time();
          for (unsigned int k = 0; k < 2; ++k)
            {
              const double p = sim.state().elements.pressure[probe[k]];
              if (t_arrival[k] < 0 && p >= 0.5 * P)
                t_arrival[k] =
                  t_old + (t - t_old) * (0.5 * P - p_old[k]) / (p - p_old[k]);
              p_old[k] = p;
            }
          // Behind the shock at the first station, before any release.
          if (t_arrival[0] > 0 && t > t_arrival[0] + 0.4e-6)
            {
              plateau += p_old[0] * (t - t_old);
              plateau_time += t - t_old;
            }
          t_old = t;
        });
      AssertThrow(t_arrival[0] > 0 && t_arrival[1] > 0,
                  ExcMessage("flyer_plate: no shock arrival at the stations"));
      r.notes.push_back("Hugoniot: U_s = " + str(Us, 5) +
                        " m/s, P = " + str(P, 4) + " Pa");
      r.quantities.push_back(relative("plateau pressure behind the shock [Pa]",
                                      plateau / plateau_time,
                                      P,
                                      0.02));
      r.quantities.push_back(
        relative("shock speed between the stations [m/s]",
                 (Z[1] - Z[0]) / (t_arrival[1] - t_arrival[0]),
                 Us,
                 0.02));
      r.quantities.push_back(
        bound("relative energy error", r.max_energy_error, 0.01));
      return r;
    }

    Result
    taylor_bar(const Settings &settings)
    {
      const std::string file = SHATTER_PRM_DIR "/examples/taylor_bar.prm";
      std::ifstream     in(file);
      AssertThrow(in, ExcMessage("taylor_bar: cannot read " + file));
      std::ostringstream text;
      text << in.rdbuf();
      // The test suite's mesh: about 10 000 tetrahedra.
      const double h = 0.0012;
      text << "subsection Body bar\n  subsection Mesh\n    set Element size = "
           << h << "\n  end\nend\n"
           << common_entries(settings, settings.directory);
      Result r;
      r.case_name   = "taylor_bar";
      double length = 0, radius = 0, eps = 0, T = 0, final_error = 0;
      run_scene(text.str(),
                "taylor_bar.prm",
                settings,
                r,
                nullptr,
                nullptr,
                [&](Time::Simulator &sim) {
                  const auto &nodes = sim.state().nodes;
                  const auto &el    = sim.state().elements;
                  for (unsigned int i = 0; i < nodes.n; ++i)
                    {
                      length = std::max(length, nodes.x[3 * i + 2]);
                      if (nodes.x0[3 * i + 2] < 1e-9)
                        radius = std::max(radius,
                                          std::hypot(nodes.x[3 * i],
                                                     nodes.x[3 * i + 1]));
                    }
                  for (unsigned int e = 0; e < el.n; ++e)
                    {
                      eps = std::max(eps, el.plastic_strain[e]);
                      T   = std::max(T, el.temperature[e]);
                    }
                  final_error = sim.energy().error();
                });
      r.notes.push_back("elements: " + std::to_string(r.elements));
      // References: DynELA / Abaqus 3D (validation-cases.md, case 4).
      r.quantities.push_back(relative(
        "final length [m]", length, 0.5 * (26.52e-3 + 26.55e-3), 0.015));
      r.quantities.push_back(relative("impact-face diameter [m]",
                                      2 * radius,
                                      0.5 * (11.18e-3 + 11.22e-3),
                                      0.03));
      r.quantities.push_back(
        relative("maximum plastic strain", eps, 1.84, 0.10));
      r.quantities.push_back(
        relative("maximum temperature rise [K]", T - 293.15, 597 - 20, 0.05));
      r.quantities.push_back(bound("relative energy error", final_error, 0.01));
      return r;
    }

    Result
    free_vibration(const Settings &settings)
    {
      // An unsupported steel block 20 x 20 x 60 mm started with the bending
      // velocity field v_x = v0 sin(pi z / L), v0 = 1 m/s, for 3 ms (about
      // 10 000 steps at the default resolution): no energy enters or leaves,
      // so the relative energy error measures the integrator alone
      // (leapfrog: O(dt^2)); linear momentum is conserved to round-off.
      const double      L    = 0.06;
      const std::string text = R"(
subsection Simulation
  set End time = 3e-3
end
subsection Output
  set History interval = 100
end
subsection Scene
  set Bodies = block
  set Materials = steel
end
subsection Material steel
  set Model = hypoelastic
  set Density = 7850
  set Young's modulus = 210e9
  set Poisson's ratio = 0.3
end
subsection Body block
  set Material = steel
  subsection Mesh
    set Shape = box
    set Upper corner = 0.02, 0.02, 0.06
    set Element size = 0.005
  end
end
)" + common_entries(settings, settings.directory);
      Result            r;
      r.case_name = "free_vibration";
      double p0 = 0, max_dp = 0;
      bool   strained = false;
      run_scene(
        text,
        "free_vibration.prm",
        settings,
        r,
        [&](Time::Simulator &sim) {
          auto &nodes = sim.state().nodes;
          for (unsigned int i = 0; i < nodes.n; ++i)
            nodes.v[3 * i] = std::sin(M_PI * nodes.x0[3 * i + 2] / L);
        },
        [&](Time::Simulator &sim) {
          const auto &e = sim.energy();
          if (sim.n_steps() == 1)
            p0 = e.momentum[0];
          max_dp   = std::max(max_dp, std::abs(e.momentum[0] - p0));
          strained = strained || e.internal > 0.01 * e.kinetic;
        });
      r.notes.push_back("free vibration: " + std::to_string(r.elements) +
                        " elements, internal energy reached " +
                        (strained ? "yes" : "no"));
      r.quantities.push_back(bound("max relative energy error over the run",
                                   r.max_energy_error,
                                   1e-3));
      r.quantities.push_back(
        bound("max relative change of momentum", max_dp / std::abs(p0), 1e-12));
      return r;
    }

    std::vector<std::string>
    case_names()
    {
      return {"elastic_wave",
              "hertz_plane",
              "hertz_soft",
              "hertz_block",
              "hertz_spheres",
              "hertz_wall",
              "flyer_plate",
              "taylor_bar",
              "free_vibration"};
    }

    Result
    run_case(const std::string &name, const Settings &settings)
    {
      if (name == "elastic_wave")
        return elastic_wave(settings);
      if (name == "hertz_plane")
        return hertz(settings, "plane");
      if (name == "hertz_soft")
        return hertz(settings, "soft");
      if (name == "hertz_block")
        return hertz(settings, "block");
      if (name == "hertz_spheres")
        return hertz(settings, "spheres");
      if (name == "hertz_wall")
        return hertz(settings, "wall");
      if (name == "flyer_plate")
        return flyer_plate(settings);
      if (name == "taylor_bar")
        return taylor_bar(settings);
      if (name == "free_vibration")
        return free_vibration(settings);
      std::string accepted;
      for (const auto &n : case_names())
        accepted += (accepted.empty() ? "" : ", ") + n;
      AssertThrow(false,
                  ExcMessage("unknown verification case '" + name +
                             "' (accepted: " + accepted + ")"));
      return Result();
    }
  } // namespace Verification
} // namespace shatter
