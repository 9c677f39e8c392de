// The mesher reports the meshed volume against the body's (issue 20):
//  - a CGAL-meshed implicit sphere (R = 10 mm, the Hertz ball's mesh
//    settings without grading, h = 3 mm): the body's volume the mesher
//    samples from the function against 4/3 pi R^3 (within 0.3 % and three
//    of its standard errors), the meshed volume below it, the deficit
//    above 1 % reported as a warning that names 'Facet distance ratio';
//    with that ratio lowered as the warning suggests (0.1 -> 0.025) the
//    deficit shrinks (reference: the same analytic volume);
//  - a solid of revolution (a tube of radius R = 30 mm, wall t = 5 mm,
//    length L = 60 mm: the points within t/2 of the profile, so the ends
//    are half-round): sampled against 2 pi R (t L + pi t^2 / 4) (Pappus),
//    within 0.3 %;
//  - a box: exact, and no warning.
#include <shatter/state/setup.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  std::string
  scene(const std::string &facet_ratio)
  {
    return R"(
subsection Simulation
  set End time = 1
end
subsection Scene
  set Bodies = ball, tube, box
  set Materials = glass
end
subsection Material glass
  set Model = hypoelastic
  set Density = 2800
  set Young's modulus = 48e9
  set Poisson's ratio = 0.2
end
subsection Body ball
  set Material = glass
  subsection Mesh
    set Shape = implicit
    set Function expression = sqrt(x^2 + y^2 + z^2) - 0.01
    set Interior point = 0, 0, 0
    set Bounding radius = 0.0105
    set Element size = 0.003
    set Facet distance ratio = )" +
           facet_ratio + R"(
  end
end
subsection Body tube
  set Material = glass
  subsection Mesh
    set Shape = revolution
    set Profile = 0.03,0; 0.03,0.06
    set Wall thickness = 0.005
    set Element size = 0.004
  end
end
subsection Body box
  set Material = glass
  subsection Mesh
    set Shape = box
    set Upper corner = 0.01, 0.02, 0.03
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
  const double R = 0.01, V_ball = 4. / 3 * M_PI * R * R * R;
  const double Rt = 0.03, t = 0.005, L = 0.06;
  const double V_tube = 2 * M_PI * Rt * (t * L + M_PI * t * t / 4);
  double       deficit[2];
  for (unsigned int run = 0; run < 2; ++run)
    {
      const std::string ratio = run == 0 ? "0.1" : "0.025";
      State::State      state;
      State::Setup      setup;
      State::build(parameters(scene(ratio)).scene, "test.prm", state, setup);
      const auto       &ball = setup.bodies[0].volume;
      const auto       &tube = setup.bodies[1].volume;
      const auto       &box  = setup.bodies[2].volume;
      const std::string what = "Facet distance ratio " + ratio + ": ";
      check_relative(what +
                       "ball, sampled body volume against 4/3 pi R^3 [m^3]",
                     ball.exact,
                     V_ball,
                     3e-3);
      check_below(what + "ball, |sampled - analytic| / (3 standard errors)",
                  std::abs(ball.exact - V_ball) / (3 * ball.standard_error),
                  1.);
      deficit[run] = (V_ball - ball.meshed) / V_ball;
      deallog << what << "ball, meshed volume below the body's: "
              << (ball.meshed < ball.exact ? "yes" : "NO") << std::endl;
      AssertThrow(ball.meshed < ball.exact,
                  ExcMessage("the mesh is not light"));
      bool warned = false, warned_box = false;
      for (const auto &w : setup.warnings)
        {
          warned =
            warned || (w.find("Body ball/Mesh") != std::string::npos &&
                       w.find("Facet distance ratio") != std::string::npos);
          warned_box =
            warned_box || w.find("Body box/Mesh") != std::string::npos;
        }
      if (run == 0)
        {
          deallog << what << "ball deficit above 1 %: "
                  << (deficit[0] > 0.01 ? "yes" : "NO")
                  << ", warning names 'Facet distance ratio': "
                  << (warned ? "yes" : "NO") << std::endl;
          AssertThrow(deficit[0] > 0.01 && warned,
                      ExcMessage("no warning for a deficit of " +
                                 std::to_string(deficit[0])));
        }
      check_relative(what + "tube, sampled body volume against Pappus [m^3]",
                     tube.exact,
                     V_tube,
                     3e-3);
      check_relative(what + "box, exact volume [m^3]",
                     box.exact,
                     0.01 * 0.02 * 0.03,
                     1e-12);
      check_relative(what + "box, meshed volume [m^3]",
                     box.meshed,
                     box.exact,
                     1e-12);
      deallog << what
              << "no warning for the box: " << (warned_box ? "NO" : "yes")
              << std::endl;
      AssertThrow(!warned_box, ExcMessage("a warning for the box"));
    }
  deallog << "ball volume deficit: " << fmt(100 * deficit[0], 2)
          << " % at 0.1, " << fmt(100 * deficit[1], 2) << " % at 0.025"
          << std::endl;
  deallog << "ball deficit with the finer boundary below half the coarse one: "
          << (deficit[1] < 0.5 * deficit[0] ? "yes" : "NO") << std::endl;
  AssertThrow(deficit[1] < 0.5 * deficit[0],
              ExcMessage("deficits " + std::to_string(deficit[0]) + " and " +
                         std::to_string(deficit[1])));
  deallog << "OK" << std::endl;
}
