// Threshold and order of brittle fracture: the small porcelain vase of
// vase_tiny (library porcelain: smeared cracks, median strength 40 MPa)
// dropped onto a rigid ground at 1, 5, 10 and 25 m/s.  References: below the
// strength nothing breaks -- at 1 m/s the impact stress rho c v = 13 MPa
// stays well below the weakest element's strength, so no crack may start;
// above it, the broken fraction must grow with the impact speed (more
// energy, higher stresses), strictly from 5 to 10 to 25 m/s; and the energy
// balance closes within 2 % in every run.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  struct Result
  {
    unsigned int started = 0, cracked = 0, n = 0;
  };

  Result
  drop(const double v)
  {
    const std::string   prm    = R"(
subsection Simulation
  set End time = 1.2e-3
  set Output directory = out
  set Mass scaling time step = 3e-7
end
subsection Output
  set Write frames = false
end
subsection Scene
  set Bodies = vase
  set Materials = porcelain
  set Rigid planes = ground
  set Gravity = 0, 0, -9.81
end
subsection Material porcelain
  set Library = porcelain
end
)" + tiny_vase_drop(v);
    const AllParameters params = parameters(prm);
    Time::Simulator     sim(params, quiet_run());
    sim.setup();
    sim.run();
    Result      r;
    const auto &el = sim.state().elements;
    r.n            = el.n;
    for (unsigned int e = 0; e < el.n; ++e)
      {
        r.started += el.crack_strain[e] > 0;
        r.cracked += el.broken(e);
      }
    deallog << "v = " << v << " m/s: cracks started in "
            << fmt(double(r.started) / r.n) << " of the elements, broken "
            << fmt(double(r.cracked) / r.n) << std::endl;
    check_below("max |energy error| at " + fmt(v) + " m/s",
                sim.max_relative_energy_error(),
                0.02);
    return r;
  }
} // namespace

int
main()
{
  initlog();
  const Result slow = drop(1);
  deallog << "no crack at 1 m/s: " << (slow.started == 0 ? "yes" : "NO")
          << std::endl;
  AssertThrow(slow.started == 0, ExcMessage("cracks at 1 m/s"));
  double last = 0;
  for (const double v : {5., 10., 25.})
    {
      const Result r        = drop(v);
      const double fraction = double(r.cracked) / r.n;
      deallog << "broken fraction grows from the slower drop: "
              << (fraction > last ? "yes" : "NO") << std::endl;
      AssertThrow(fraction > last,
                  ExcMessage("the broken fraction does not grow"));
      last = fraction;
    }
  deallog << "OK" << std::endl;
}
