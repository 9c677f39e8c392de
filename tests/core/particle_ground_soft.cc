// Debris on the ground with the soft penalty (LS-DYNA SOFT=1, as the vase
// scene): a body that starts as particles (no element left anywhere, so the
// elements give no time step) falls at 25 m/s onto a rigid plane.  The soft
// penalty scales with the nodal mass over the square of a reference step;
// with no element that step was unbounded and the penalty vanished (debris
// of the vase fell 0.35 m through the ground); two layers of 25 particles, 20 mm apart.
// Reference: the plane is
// impenetrable, so no particle may end deeper below it than its radius at
// any time (checked every step); momentum along the plane stays zero to
// round-off (no tangential load) and the energy balance closes within 2 %.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const std::string prm = R"(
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
end
)";
  const AllParameters params = parameters(prm);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  const auto &nodes = sim.state().nodes;
  double      worst = 0;
  while (sim.time() < params.simulation.end_time * (1 - 1e-12))
    {
      sim.step();
      const auto *ps = sim.particle_system();
      for (unsigned int k = 0; ps && k < ps->n_particles(); ++k)
        {
          const unsigned int i = ps->nodes()[k];
          worst    = std::max(worst, -nodes.x[3 * i + 2] / ps->radii()[k]);
        }
    }
  sim.run();
  const auto *ps = sim.particle_system();
  AssertThrow(ps && ps->n_particles() == 50, ExcMessage("50 particles"));
  deallog << "particles: " << ps->n_particles() << std::endl;
  check_below("deepest particle below the plane over the run / its radius", worst, 1.);
  double M = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    M += nodes.mass[i];
  const double mv =
    std::max(std::abs(sim.energy().momentum[0]), std::abs(sim.energy().momentum[1]));
  check_below("tangential momentum / (M v0)", mv / (M * 25), 1e-10);
  check_below("relative energy error", std::abs(sim.energy().error()), 0.02);
  deallog << "OK" << std::endl;
}
