// The global step's guard (issue 33, item 3): a steel sphere (CGAL mesh,
// whose global Lanczos step is 2.04 times its element bound) vibrating in
// free flight is run on the global step with 'Time step safety factor' =
// 1.01, a case built to outrun the estimate: the step is 1 % above the
// mesh's stable limit, a mode grows exponentially.  Checks: the guard
// ('Simulation/Global step guard' = 0.005) sees the energy error grow and
// fires within 100 steps; from then on the step is the element bound, the
// global step divided by the ratio the estimate reported (within 5 %); the
// same run without the guard is stopped by the energy check.  Recorded, not
// asserted: the run with the guard is stopped too a few hundred steps later,
// because leapfrog's energy hides a mode near its stability limit until its
// amplitude dwarfs the motion (doc/theory.md 5, the guard).

#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  const std::string scene = R"(
subsection Simulation
  set End time = 2e-5
  set Output directory = out
  set Time step safety factor = 1.01
end
subsection Output
  set Write frames = false
  set History interval = 1000
end
subsection Scene
  set Bodies = ball
  set Materials = steel
end
subsection Material steel
  set Model = hypoelastic
  set Density = 7850
  set Young's modulus = 200e9
  set Poisson's ratio = 0.3
end
subsection Body ball
  set Material = steel
  set Initial velocity = 0.1*sin(1000*x); 0.1*sin(1300*y); 0.1*sin(1700*z)
  subsection Mesh
    set Shape = sphere
    set Radius = 0.01
    set Element size = 0.002
  end
end
)";
} // namespace

int
main()
{
  initlog();
  {
    const AllParameters params = parameters(scene);
    Time::Simulator     sim(params, quiet_run());
    sim.setup();
    const Time::GlobalStableStep *g = sim.global_stable_step();
    AssertThrow(g != nullptr, ExcMessage("no global step"));
    const double ratio = g->last_global_step() / g->last_element_step();
    deallog << "global step / element bound at the start: " << fmt(ratio, 2)
            << std::endl;
    double       dt_before = 0, dt_after = 0;
    unsigned int fired_at = 0;
    try
      {
        while (sim.time() < params.simulation.end_time && fired_at == 0)
          {
            dt_before = sim.energy().dt;
            sim.step();
            if (g->has_fallen_back())
              fired_at = sim.n_steps();
          }
        sim.step();
        dt_after = sim.energy().dt;
      }
    catch (const ExcBlowUp &)
      {}
    deallog << "the guard fired within 100 steps: "
            << (fired_at > 0 && fired_at <= 100 ? "yes" : "NO") << std::endl;
    AssertThrow(fired_at > 0 && fired_at <= 100,
                ExcMessage("the guard did not fire in time"));
    check_relative(
      "step after / before the guard, against element bound / global step",
      dt_after / dt_before,
      1 / ratio,
      0.05);
  }
  {
    AllParameters params                = parameters(scene);
    params.simulation.global_step_guard = 0;
    Time::Simulator sim(params, quiet_run());
    sim.setup();
    bool stopped = false;
    try
      {
        sim.run();
      }
    catch (const ExcBlowUp &)
      {
        stopped = true;
      }
    deallog << "without the guard the energy check stops the run: "
            << (stopped ? "yes" : "NO") << std::endl;
    AssertThrow(stopped,
                ExcMessage("the run without the guard was not stopped"));
  }
}
