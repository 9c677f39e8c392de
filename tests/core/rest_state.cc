// Bodies at rest stay at rest, and round-off is no blow-up.  A porcelain
// bar (the full visco-elasto-plastic kernel with smeared cracks: its
// volume ratios of 1 +- 1e-16 give pressures of about 1e-5 Pa) and an
// elastic steel block, with no velocity, load, gravity or contact.
// Reference: the exact solution is rest.  Checks: the run completes (the
// energy check divided energies of 1e-25 J by a scale of 1e-25 J and
// stopped it as a blow-up at step 1 before the energy error got its
// floor, time/energy.h); the largest speed stays below 1e-9 m/s, no
// element fails, and the relative energy error stays below 1e-6.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const AllParameters params = test_scene("rest_state.prm");
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  bool completed = true;
  try
    {
      sim.run();
    }
  catch (const ExcBlowUp &e)
    {
      completed = false;
      deallog << "stopped: " << message_of(e).substr(0, 60) << std::endl;
    }
  deallog << "run to its end time: " << (completed ? "yes" : "NO") << std::endl;
  AssertThrow(completed,
              ExcMessage("a scene at rest was stopped as a blow-up"));

  const auto &nodes = sim.state().nodes;
  double      v_max = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    v_max = std::max(v_max,
                     std::sqrt(nodes.v[3 * i] * nodes.v[3 * i] +
                               nodes.v[3 * i + 1] * nodes.v[3 * i + 1] +
                               nodes.v[3 * i + 2] * nodes.v[3 * i + 2]));
  check_below("largest speed at the end [m/s]", v_max, 1e-9);
  unsigned int failed = 0;
  for (unsigned int e = 0; e < sim.state().elements.n; ++e)
    failed += sim.state().elements.broken(e);
  deallog << "failed or cracked elements: " << failed << std::endl;
  AssertThrow(failed == 0, ExcMessage("an element at rest failed"));
  check_below("largest relative energy error",
              sim.max_relative_energy_error(),
              1e-6);
  return 0;
}
