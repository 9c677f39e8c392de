// Coulomb friction against a rigid plane: a steel block on a plane
// inclined at 30 degrees (gravity tilted instead of the plane).
//  mu = 0.3: it slides with a = g (sin 30 - mu cos 30), within 2 %
//            (from the centre-of-mass velocity between 0.02 s and 0.1 s);
//  mu = 0.7 > tan 30: it sticks, drift of the centre of mass < 1e-6 m over
//            0.1 s.
// The block is purely elastic and gravity comes on suddenly, so it rings
// for ever with an amplitude of its self-weight deflection,
// rho g h^2 / E ~ 1 nm.  A penalty stiffness whose static penetration is
// below that (the default gives 0.4 nm) lets the ringing open the contact
// at the uphill edge, and the block creeps down by micro-slip (5e-5 m in
// 0.1 s); the test therefore uses a soft penalty (scale 0.005: 35 nm).
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  const double g = 9.81, theta = M_PI / 6;

  /** Centre-of-mass position and velocity along the slope. */
  void
  centre(const State::Nodes &nodes, double &x, double &v)
  {
    double m = 0;
    x = v = 0;
    for (unsigned int i = 0; i < nodes.n; ++i)
      {
        m += nodes.mass[i];
        x += nodes.mass[i] * nodes.x[3 * i];
        v += nodes.mass[i] * nodes.v[3 * i];
      }
    x /= m;
    v /= m;
  }

  void
  run(const double mu, double &x_drift, double &acceleration)
  {
    const std::string prm = R"(
subsection Simulation
  set End time = 0.1
  set Output directory = out
end
subsection Output
  set Write frames = false
  set History interval = 1000
end
subsection Scene
  set Bodies = block
  set Materials = steel
  set Rigid planes = slope
  set Gravity = )" + std::to_string(g * std::sin(theta)) +
                            ", 0, " + std::to_string(-g * std::cos(theta)) + R"(
end
subsection Rigid plane slope
  set Point = 0, 0, 0
  set Normal = 0, 0, 1
  set Enforcement = penalty
  set Friction coefficient = )" +
                            std::to_string(mu) + R"(
end
subsection Contact
  set Normal damping = 0.2
  set Penalty scale  = 0.005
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
    set Lower corner = 0, 0, 0
    set Upper corner = 0.1, 0.1, 0.05
    set Element size = 0.025
  end
end
)";
    const AllParameters params = parameters(prm);
    Time::Simulator     sim(params, quiet_run());
    sim.setup();
    double x0, v, x1, v1 = 0, t1 = 0;
    centre(sim.state().nodes, x0, v);
    while (sim.time() < 0.1 * (1 - 1e-12))
      {
        sim.step();
        if (t1 == 0 && sim.time() >= 0.02)
          {
            centre(sim.state().nodes, x1, v1);
            t1 = sim.time();
          }
      }
    double x2, v2;
    centre(sim.state().nodes, x2, v2);
    x_drift      = x2 - x0;
    acceleration = (v2 - v1) / (sim.time() - t1);
  }
} // namespace

int
main()
{
  initlog();
  double drift, a;
  run(0.3, drift, a);
  check_relative("mu = 0.3: acceleration along the slope [m/s^2]",
                 a,
                 g * (std::sin(theta) - 0.3 * std::cos(theta)),
                 0.02);
  run(0.7, drift, a);
  check_below("mu = 0.7: drift of the centre of mass over 0.1 s [m]",
              drift,
              1e-6);
  deallog << "OK" << std::endl;
}
