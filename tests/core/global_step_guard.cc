// The global step's guard (issue 33, item 3): a steel sphere (CGAL mesh,
// whose global Lanczos step is 2.04 times its element bound) vibrating in
// free flight is run on the global step with 'Time step safety factor' =
// 1.01, a case built to outrun the estimate: the step is 1 % above the
// mesh's stable limit, a mode grows exponentially.  Checks: the guard
// ('Simulation/Global step guard' = 0.005) sees the energy error grow and
// fires within 100 steps; from then on the step is the element bound, the
// global step divided by the ratio the estimate reported (within 5 %); the
// same run without the guard is stopped by the energy check.  Without the
// rollback ('Global step guard rollback = false') the run with the guard
// is stopped too a few hundred steps later, because leapfrog's energy hides
// a mode near its stability limit until its amplitude dwarfs the motion
// (doc/theory.md 5, the guard).  With the rollback (the default) the run
// goes back to its copy of the state from before the growth (here the
// start), runs to its end on the element bound, and its largest energy
// error is within 2x of the same scene run on the element bound from the
// start (issue 33: never a blow-up the element bound would not have had).

#include <shatter/time/simulator.h>

#include <algorithm>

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
    AllParameters params                         = parameters(scene);
    params.simulation.global_step_guard_rollback = false;
    Time::Simulator sim(params, quiet_run());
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
  // The element bound from the start: the reference error.
  double reference = 0;
  {
    AllParameters params                 = parameters(scene);
    params.simulation.global_stable_step = false;
    Time::Simulator sim(params, quiet_run());
    sim.setup();
    sim.run();
    reference = sim.max_relative_energy_error();
  }
  {
    const AllParameters params = parameters(scene);
    Time::Simulator     sim(params, quiet_run());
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
    const auto &w      = sim.setup_data().warnings;
    const bool  rolled = std::any_of(w.begin(), w.end(), [](const auto &m) {
      return m.find("rolled back to step") != std::string::npos;
    });
    deallog << "with the rollback the guard fired, the run went back and "
               "reached its end: "
            << (!stopped && rolled ? "yes" : "NO") << std::endl;
    AssertThrow(!stopped && rolled,
                ExcMessage("the run with the rollback did not recover"));
    deallog << "largest energy error with the rollback "
            << fmt(sim.max_relative_energy_error(), 2)
            << ", on the element bound " << fmt(reference, 2) << std::endl;
    check_below("largest energy error / (2 x the element bound's)",
                sim.max_relative_energy_error() / (2 * reference + 1e-12),
                1);
  }
}
