// Two identical elastic bars colliding head-on (validation case 1): bar A
// at 1 m/s hits bar B at rest.  With nu = 0 the bars are exactly
// one-dimensional (c = sqrt(E/rho)); they exchange velocities and stay in
// contact for 2L/c.  Checks: contact duration within 3 %, final velocities
// of the centres of mass within 3 % of (0, v), total momentum conserved to
// 1e-10 relative (penalty scale 1 as in the Hertz test; the contact lasts
// while the force exceeds a tenth of the plateau rho c v A; forces go to the
// slave and, with the shape functions, to the segment's nodes).
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const double        E = 200e9, rho = 7850, L = 0.1, v = 1;
  const double        c      = std::sqrt(E / rho);
  const AllParameters params = test_scene("contact_bars.prm");
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  const auto &nodes    = sim.state().nodes;
  auto        momentum = [&](const int body, double &m) {
    double p = 0;
    m        = 0;
    for (unsigned int i = 0; i < nodes.n; ++i)
      if (body < 0 || int(nodes.body[i]) == body)
        {
          m += nodes.mass[i];
          p += nodes.mass[i] * nodes.v[3 * i + 2];
        }
    return p;
  };
  double       m;
  const double p0      = momentum(-1, m);
  double       t_first = -1, t_last = -1, max_dp = 0;
  while (sim.time() < params.simulation.end_time * (1 - 1e-12))
    {
      sim.step();
      // Contact while the force on B exceeds a tenth of the elastic
      // plateau rho c v A (not counting grazing touches after release).
      if (sim.contact_result().body_force[1][2] > 0.1 * rho * c * v * 1e-4)
        {
          if (t_first < 0)
            t_first = sim.time();
          t_last = sim.time();
        }
      max_dp = std::max(max_dp, std::abs(sim.energy().momentum[2] - p0) / p0);
    }
  double       mA, mB;
  const double vA = momentum(0, mA) / mA, vB = momentum(1, mB) / mB;
  check_relative("contact duration [s]", t_last - t_first, 2 * L / c, 0.03);
  check_below("final velocity of bar A / v", vA / v, 0.03);
  check_relative("final velocity of bar B [m/s]", vB, v, 0.03);
  check_below("max relative change of the total momentum", max_dp, 1e-10);
  check_below("relative energy error", sim.energy().error(), 0.01);
  deallog << "OK" << std::endl;
}
