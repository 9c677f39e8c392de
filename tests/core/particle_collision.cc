// Two debris particles colliding head-on through the soft-sphere
// potential (paper eq. 9): the pair force is symmetric, so momentum is
// conserved to round-off, and the elastic collision restores the kinetic
// energy within 0.1 %.  The particles are two nodes of a body that starts
// as particles; the other nodes are moved far away.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const AllParameters params = test_scene("particle_collision.prm");
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  auto       &nodes = sim.state().nodes;
  const auto *ps    = sim.particle_system();
  AssertThrow(ps && ps->n_particles() == nodes.n,
              ExcMessage("all nodes are particles"));
  const double r = ps->radii()[0];
  // Particles 0 and 1 on the x axis, 3 radii apart, at +-100 m/s (deep
  // into the steep part of the potential); the others
  // at rest 1 m away from each other.
  for (unsigned int i = 0; i < nodes.n; ++i)
    for (unsigned int d = 0; d < 3; ++d)
      {
        nodes.x[3 * i + d] =
          (i < 2 ? 0. : 1. * i) + (d == 0 && i == 1 ? 3 * r : 0.);
        nodes.v[3 * i + d] = (d == 0 && i < 2) ? (i == 0 ? 100. : -100.) : 0.;
      }
  const double K0 = 5000 * (nodes.mass[0] + nodes.mass[1]);
  double       p0 = 100 * (nodes.mass[0] - nodes.mass[1]);
  sim.run();
  const double K1 = 0.5 * (nodes.mass[0] * nodes.v[0] * nodes.v[0] +
                           nodes.mass[1] * nodes.v[3] * nodes.v[3]);
  deallog << "particle 0 reversed: " << (nodes.v[0] < -90 ? "yes" : "NO")
          << std::endl;
  AssertThrow(nodes.v[0] < -90, ExcMessage("no collision"));
  check_relative("kinetic energy after the collision [J]", K1, K0, 1e-3);
  const double p1 = nodes.mass[0] * nodes.v[0] + nodes.mass[1] * nodes.v[3];
  check_below("momentum change / m v", (p1 - p0) / nodes.mass[0], 1e-12);
  deallog << "OK" << std::endl;
}
