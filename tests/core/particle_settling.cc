// 1000 debris particles (a 10 x 10 x 10 lattice of nodes of a body that
// starts as particles) dropped at 1 m/s into a rigid box of five planes
// settle: at the end no particle is below the floor or outside the walls
// by more than 10 % of its radius, the kinetic energy has decayed (below
// 1e-3 of its initial value, and below its value at half time), and the
// energy balance with contact and pair damping closes within 2 %.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  std::string planes;
  const char *names[5] = {"floor", "x0", "x1", "y0", "y1"};
  const char *point[5] = {
    "0, 0, 0", "-0.001, 0, 0", "0.051, 0, 0", "0, -0.001, 0", "0, 0.051, 0"};
  const char *normal[5] = {
    "0, 0, 1", "1, 0, 0", "-1, 0, 0", "0, 1, 0", "0, -1, 0"};
  for (unsigned int k = 0; k < 5; ++k)
    planes += std::string("subsection Rigid plane ") + names[k] +
              "\n  set Point = " + point[k] + "\n  set Normal = " + normal[k] +
              "\n  set Friction coefficient = 0.5\nend\n";
  const std::string   prm    = R"(
subsection Simulation
  set End time = 0.2
  set Output directory = out
end
subsection Output
  set Write frames = false
  set History interval = 100
end
subsection Scene
  set Bodies = sand
  set Materials = rock
  set Rigid planes = floor, x0, x1, y0, y1
  set Gravity = 0, 0, -9.81
end
subsection Contact
  set Normal damping = 0.3
end
subsection Particles
  set Pair damping = 0.3
end
subsection Material rock
  set Model = hypoelastic
  set Density = 2600
  set Young's modulus = 1e8
  set Poisson's ratio = 0.25
end
subsection Body sand
  set Material = rock
  set Start as particles = true
  set Initial velocity = 0, 0, -1
  subsection Mesh
    set Shape = box
    set Lower corner = 0, 0, 0.01
    set Upper corner = 0.05, 0.05, 0.06
    set Subdivisions = 9, 9, 9
  end
end
)" + planes;
  const AllParameters params = parameters(prm);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  const auto &nodes   = sim.state().nodes;
  auto        kinetic = [&]() {
    double k = 0;
    for (unsigned int i = 0; i < nodes.n; ++i)
      for (unsigned int d = 0; d < 3; ++d)
        k += 0.5 * nodes.mass[i] * nodes.v[3 * i + d] * nodes.v[3 * i + d];
    return k;
  };
  const double K0     = kinetic();
  double       K_half = 0;
  while (sim.time() < params.simulation.end_time * (1 - 1e-12))
    {
      sim.step();
      if (K_half == 0 && sim.time() >= 0.1)
        K_half = kinetic();
    }
  sim.run(); // the final half kick and outputs
  const auto *ps = sim.particle_system();
  AssertThrow(ps && ps->n_particles() == 1000, ExcMessage("1000 particles"));
  double worst = 0;
  for (unsigned int k = 0; k < ps->n_particles(); ++k)
    {
      const unsigned int i   = ps->nodes()[k];
      const double       r   = ps->radii()[k];
      const double      *x   = &nodes.x[3 * i];
      const double       out = std::max(
        {-x[2], -0.001 - x[0], x[0] - 0.051, -0.001 - x[1], x[1] - 0.051});
      worst = std::max(worst, out / r);
    }
  check_below("deepest particle outside the box / its radius", worst, 0.1);
  const double K1 = sim.energy().kinetic;
  check_below("final kinetic energy / initial", K1 / K0, 1e-3);
  deallog << "kinetic energy decays after half time: "
          << (K1 < K_half ? "yes" : "NO") << std::endl;
  AssertThrow(K1 < K_half, ExcMessage("kinetic energy does not decay"));
  check_below("relative energy error", sim.energy().error(), 0.02);
  deallog << "OK" << std::endl;
}
