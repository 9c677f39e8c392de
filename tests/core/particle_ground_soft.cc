// Debris on the ground with the soft penalty (LS-DYNA SOFT=1, as the vase
// scene): a body that starts as particles (no element left anywhere, so the
// elements give no time step) falls at 25 m/s onto a rigid plane.  The soft
// penalty scales with the nodal mass over the square of a reference step;
// with no element that step was unbounded and the penalty vanished (debris
// of the vase fell 0.35 m through the ground); two layers of 25 particles, 20
// mm apart. Reference: the plane is impenetrable, so no particle may end deeper
// below it than its radius at any time (checked every step); momentum along the
// plane stays zero to round-off (no tangential load) and the energy balance
// closes within 2 %. The same on a kinematic rigid wall, fixed and moving up at
// 1 m/s: no particle is ever behind the wall beyond round-off (1e-9 of its
// radius), and on the moving wall their mean vertical velocity ends at least at
// the wall's (0.95 of it).
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  /**
   * Drop the particles onto the plane with @p plane_entries; returns the
   * deepest a particle got behind the plane over the run, over its radius
   * (the plane at Point + wall_speed t along z).
   */
  double
  drop(const std::string &plane_entries, const double wall_speed)
  {
    const std::string   prm    = R"(
subsection Simulation
  set End time = 0.004
  set Output directory = out
end
subsection Output
  set Write frames = false
  set History interval = 100
end
subsection Scene
  set Bodies = debris
  set Materials = porcelain
  set Rigid planes = ground
  set Gravity = 0, 0, -9.81
end
subsection Contact
  set Penalty stiffness = soft
  set Penalty scale = 0.1
end
subsection Material porcelain
  set Library = porcelain
end
subsection Body debris
  set Material = porcelain
  set Start as particles = true
  set Initial velocity = 0, 0, -25
  subsection Mesh
    set Shape = box
    set Lower corner = 0, 0, 0.002
    set Upper corner = 0.02, 0.02, 0.022
    set Subdivisions = 4, 4, 1
  end
end
subsection Rigid plane ground
  set Point = 0, 0, 0
  set Normal = 0, 0, 1
)" + plane_entries + R"(end
)";
    const AllParameters params = parameters(prm);
    Time::Simulator     sim(params, quiet_run());
    sim.setup();
    const auto &nodes = sim.state().nodes;
    double      worst = 0;
    while (sim.time() < params.simulation.end_time * (1 - 1e-12))
      {
        sim.step();
        const auto  *ps    = sim.particle_system();
        const double plane = wall_speed * sim.time();
        for (unsigned int k = 0; ps && k < ps->n_particles(); ++k)
          {
            const unsigned int i = ps->nodes()[k];
            worst =
              std::max(worst, (plane - nodes.x[3 * i + 2]) / ps->radii()[k]);
          }
      }
    sim.run();
    const auto *ps = sim.particle_system();
    AssertThrow(ps && ps->n_particles() == 50, ExcMessage("50 particles"));
    deallog << "particles: " << ps->n_particles() << std::endl;
    double M = 0;
    for (unsigned int i = 0; i < nodes.n; ++i)
      M += nodes.mass[i];
    const double mv = std::max(std::abs(sim.energy().momentum[0]),
                               std::abs(sim.energy().momentum[1]));
    check_below("tangential momentum / (M v0)", mv / (M * 25), 1e-10);
    check_below("relative energy error", std::abs(sim.energy().error()), 0.02);
    if (wall_speed > 0)
      {
        // After the impact nothing moves down through the rising wall: the
        // mean vertical velocity is at least the wall's (the particles
        // bounce off each other, so it is more; gravity takes 0.04 m/s).
        const double vz = sim.energy().momentum[2] / M;
        deallog
          << "moving wall: mean vertical velocity at the end at least 0.95 of the "
             "wall's: "
          << (vz >= 0.95 * wall_speed ? "yes" : "NO") << std::endl;
        AssertThrow(vz >= 0.95 * wall_speed,
                    ExcMessage("mean vertical velocity " + std::to_string(vz) +
                               " m/s below the wall's " +
                               std::to_string(wall_speed)));
      }
    return worst;
  }
} // namespace

int
main()
{
  initlog();
  check_below(
    "soft penalty: deepest particle below the plane over the run / its radius",
    drop("  set Enforcement = penalty\n", 0),
    1.);
  // Kinematic walls (issue 23): a particle is never behind the wall, fixed
  // or moving (up at 1 m/s), beyond round-off.
  check_below("kinematic wall: deepest particle behind it / its radius",
              drop("  set Enforcement = kinematic\n", 0),
              1e-9);
  check_below("moving kinematic wall: deepest particle behind it / its radius",
              drop("  set Enforcement = kinematic\n  set Velocity = 0, 0, 1\n",
                   1),
              1e-9);
  deallog << "OK" << std::endl;
}
