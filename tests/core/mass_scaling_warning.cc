// Mass scaling that changes the physics is said (issue 19): a steel box of
// equal tetrahedra with 'Mass scaling time step' at 3x its elements' stable
// step scales every element by about (3/0.9)^2 -- the added mass is far
// above 1 % of the mass (reference: the lumped masses before and after,
// summed here) and a warning names the entry and the added percentage; a
// step below the elements' own adds nothing and warns nothing.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const auto scene = [](const std::string &step) {
    return R"(
subsection Simulation
  set End time = 1e-7
  set Output directory = out
  set Mass scaling time step = )" +
           step + R"(
end
subsection Output
  set Write frames = false
end
subsection Scene
  set Bodies = box
  set Materials = steel
end
subsection Material steel
  set Model = hypoelastic
  set Density = 7850
  set Young's modulus = 210e9
  set Poisson's ratio = 0.3
end
subsection Body box
  set Material = steel
  subsection Mesh
    set Shape = box
    set Upper corner = 0.01, 0.01, 0.01
    set Element size = 0.0025
  end
end
)";
  };
  // The elements' stable step, from a run without scaling.
  double dt_e = 0, m0 = 0;
  {
    const AllParameters params = parameters(scene("0"));
    Time::Simulator     sim(params, quiet_run());
    sim.setup();
    sim.run();
    dt_e = sim.min_time_step() / 0.9;
    for (const auto m : sim.state().nodes.mass)
      m0 += m;
  }
  for (const double ratio : {0.5, 3.0})
    {
      // The simulator keeps a reference to its parameters.
      const AllParameters params = parameters(scene(fmt(ratio * dt_e, 17)));
      Time::Simulator     sim(params, quiet_run());
      sim.setup();
      double m = 0;
      for (const auto mi : sim.state().nodes.mass)
        m += mi;
      bool warned = false;
      for (const auto &w : sim.setup_data().warnings)
        warned =
          warned || (w.find("Mass scaling time step") != std::string::npos &&
                     w.find("% to the mass") != std::string::npos);
      const double added = (m - m0) / m0;
      deallog << "step " << ratio << " x the elements': added mass "
              << (added > 0.01 ? "above 1 %" : "none")
              << ", warning: " << (warned ? "yes" : "no") << std::endl;
      AssertThrow((added > 0.01) == warned,
                  ExcMessage("added mass " + std::to_string(added) +
                             " and the warning disagree"));
      AssertThrow(ratio < 1 ? added < 1e-12 : added > 1,
                  ExcMessage("unexpected added mass " + std::to_string(added)));
    }
  deallog << "OK" << std::endl;
}
