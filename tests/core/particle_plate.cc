// No tunnelling: a cluster of 8 debris particles (a 1 mm cube of nodes of a
// body that starts as particles) at 1 km/s hits a 2 mm steel plate of
// tetrahedra (two layers) with node-to-surface contact on.  The contact's
// motion limit keeps each step's relative motion below 0.3 of the thinnest
// surface element, so no particle may end up behind the plate's back face:
// checked every step.  Momentum of the whole system is conserved to 1e-10.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const AllParameters params = test_scene("particle_plate.prm");
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  const auto &nodes = sim.state().nodes;
  const auto *ps    = sim.particle_system();
  AssertThrow(ps && ps->n_particles() == 8, ExcMessage("8 particles"));
  double p0 = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    p0 += nodes.mass[i] * nodes.v[3 * i + 2];
  double lowest = 1, max_dp = 0;
  while (sim.time() < params.simulation.end_time * (1 - 1e-12))
    {
      sim.step();
      for (const auto i : ps->nodes())
        lowest = std::min(lowest, nodes.x[3 * i + 2]);
      max_dp = std::max(max_dp,
                        std::abs(sim.energy().momentum[2] - p0) / std::abs(p0));
    }
  double v_shot = 0, m_shot = 0;
  for (const auto i : ps->nodes())
    {
      v_shot += nodes.mass[i] * nodes.v[3 * i + 2];
      m_shot += nodes.mass[i];
    }
  deallog << "the shot was stopped or reflected: "
          << (v_shot / m_shot > -500 ? "yes" : "NO") << std::endl;
  AssertThrow(v_shot / m_shot > -500, ExcMessage("the shot went on"));
  deallog << "lowest particle above the back face z = -2 mm: "
          << (lowest > -0.002 ? "yes" : "NO") << std::endl;
  AssertThrow(lowest > -0.002,
              ExcMessage("a particle tunnelled through the plate"));
  check_below("max relative change of the total momentum", max_dp, 1e-10);
  deallog << "OK" << std::endl;
}
