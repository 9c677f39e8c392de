// Element failure: a porcelain bar (smeared cracks, Weibull strengths)
// stretched by an initial velocity field v_z = v0 (2 z / L - 1) fractures
// where its strength is lowest; fully cracked elements are fragment
// boundaries, eroded ones leave the continuum while their mass stays on the
// nodes.  Checks: elements break and the bar separates into more than one
// fragment; total mass is unchanged to round-off;
// linear momentum (zero at start) stays zero to 1e-12 of M v0; the energy
// balance including the eroded internal energy holds within 1 %.

#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const AllParameters params = test_scene("element_failure.prm");
  Time::RunOptions    options;
  options.overwrite = true;
  options.verbose   = false;
  Time::Simulator sim(params, options);
  sim.setup();
  auto        &nodes = sim.state().nodes;
  const double v0    = 20;
  double       M = 0, P0 = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    {
      nodes.v[3 * i + 2] = v0 * (2 * nodes.x0[3 * i + 2] / 0.04 - 1);
      M += nodes.mass[i];
      P0 += nodes.mass[i] * nodes.v[3 * i + 2];
    }
  sim.run();
  unsigned int failed = 0;
  for (unsigned int e = 0; e < sim.state().elements.n; ++e)
    failed += sim.state().elements.broken(e);
  double M_end = 0;
  for (const double m : nodes.mass)
    M_end += m;
  const auto &e = sim.energy();
  deallog << "broken elements: " << (failed > 10 ? "more than 10" : "few")
          << std::endl;
  AssertThrow(failed > 10, ExcMessage("the bar did not fracture"));
  const auto &f = sim.fragment_statistics();
  deallog << "the bar separates: " << (f.n_mesh_fragments > 1 ? "yes" : "NO")
          << std::endl;
  AssertThrow(f.n_mesh_fragments > 1, ExcMessage("the bar did not separate"));
  check_relative("total mass [kg]", M_end, M, 1e-14);
  check_below("|momentum - momentum_0| / (M v0)",
              std::sqrt(e.momentum[0] * e.momentum[0] +
                        e.momentum[1] * e.momentum[1] +
                        (e.momentum[2] - P0) * (e.momentum[2] - P0)) /
                (M * v0),
              1e-12);
  deallog << "eroded internal energy recorded: "
          << (e.eroded > 0 ? "yes" : "no") << std::endl;
  check_below("relative energy error with erosion", e.error(), 0.01);
  deallog << "OK" << std::endl;
}
