// Energy balance of the explicit integrator.  (1) Free vibration of an
// elastic steel block (no supports) started with a bending velocity field
// (Verification::free_vibration, which doc/validation.md also runs at other
// resolutions): over 3 ms (about 10 000 steps) the relative energy error
// (history.csv's energy_error, doc/user-guide.md) stays below 0.1 % and
// linear momentum is conserved to round-off.  (2) A block dropped under gravity
// gains exactly the potential energy it loses (leapfrog is exact for constant
// acceleration) and stays stress-free.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  std::string
  scene(const std::string &gravity, const unsigned int steps)
  {
    return R"(
subsection Simulation
  set End time = 1
  set Maximum number of steps = )" +
           std::to_string(steps) + R"(
  set Output directory = out
end
subsection Output
  set Write frames = false
  set History interval = 100
end
subsection Scene
  set Bodies = block
  set Materials = steel
  set Gravity = )" +
           gravity + R"(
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
)";
  }
} // namespace

int
main()
{
  initlog();
  Time::RunOptions options;
  options.overwrite = true;
  options.verbose   = false;
  check(Verification::free_vibration(Verification::Settings()));
  {
    const AllParameters params = parameters(scene("0, 0, -9.81", 2000));
    Time::Simulator     sim(params, options);
    sim.setup();
    sim.run();
    const auto &e = sim.energy();
    deallog << "free fall: t = " << fmt(sim.time()) << " s" << std::endl;
    check_relative("kinetic energy gained [J]",
                   e.kinetic,
                   -e.gravitational,
                   1e-10);
    const double M = e.mass, g = 9.81, t = sim.time();
    check_relative("momentum [kg m/s]", -e.momentum[2], M * g * t, 1e-10);
    check_relative("kinetic energy against M (g t)^2 / 2 [J]",
                   e.kinetic,
                   0.5 * M * g * g * t * t,
                   1e-10);
    double smax = 0;
    for (const double s : sim.state().elements.stress)
      smax = std::max(smax, std::abs(s));
    check_below("max |stress| / (rho g L)", smax / (7850 * g * 0.06), 1e-6);
  }
  deallog << "OK" << std::endl;
}
