// Taylor bar impact (validation case 4, ../shared/reference/validation-cases.md):
// 42CrMo4 steel, length 32.4 mm, radius 3.2 mm, 287 m/s onto a frictionless
// rigid wall (a roller condition on the impact face), 80 us, Johnson-Cook
// plasticity with adiabatic heating (Taylor-Quinney 0.9), averaged nodal
// pressure tetrahedra.  References (DynELA / Abaqus, 3D): final length
// 26.52 / 26.55 mm, impact-face diameter 11.18 / 11.22 mm, maximum plastic
// strain 1.84, maximum temperature 597 C.  Tolerances (the issue's): length
// 1.5 %, diameter 3 %, plastic strain 10 %; temperature rise 5 %.  A coarse
// mesh (about 10 000 tetrahedra) keeps the test short; doc/validation.md
// has the mesh study.
#include <shatter/time/simulator.h>

#include <fstream>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  std::ifstream      in(SOURCE_DIR "/../../prm/examples/taylor_bar.prm");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string prm = text.str() + R"(
subsection Simulation
  set Output directory = out
end
subsection Output
  set Write frames = false
end
subsection Body bar
  subsection Mesh
    set Element size = 0.0012
  end
end
)";
  const AllParameters params = parameters(prm, "taylor_bar.prm");
  Time::RunOptions    options;
  options.overwrite = true;
  options.verbose   = false;
  Time::Simulator sim(params, options);
  sim.setup();
  sim.run();

  const auto &nodes = sim.state().nodes;
  const auto &el    = sim.state().elements;
  double      length = 0, radius = 0, eps = 0, T = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    {
      length = std::max(length, nodes.x[3 * i + 2]);
      if (nodes.x0[3 * i + 2] < 1e-9)
        radius = std::max(radius, std::hypot(nodes.x[3 * i], nodes.x[3 * i + 1]));
    }
  for (unsigned int e = 0; e < el.n; ++e)
    {
      eps = std::max(eps, el.plastic_strain[e]);
      T   = std::max(T, el.temperature[e]);
    }
  deallog << "elements: " << el.n << std::endl;
  check_relative("final length [m]", length, 0.5 * (26.52e-3 + 26.55e-3), 0.015);
  check_relative("impact-face diameter [m]", 2 * radius, 0.5 * (11.18e-3 + 11.22e-3), 0.03);
  check_relative("maximum plastic strain", eps, 1.84, 0.10);
  check_relative("maximum temperature rise [K]", T - 293.15, 597 - 20, 0.05);
  check_below("relative energy error", sim.energy().error(), 0.01);
  deallog << "OK" << std::endl;
}
