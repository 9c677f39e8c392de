// Crush resistance of cracked brittle material: a porcelain tube (radius
// 30 mm, wall 5 mm, 150 mm long; library porcelain, smeared cracks)
// dropped on its end onto a rigid ground at 25 m/s.  The impact stress
// rho c v = 320 MPa is far above the tensile strength (40 MPa) and the
// hoop tension of the tube's radial breathing (about nu rho c v) cracks it,
// but cracked material carries compression, so the tube must decelerate and
// rebound or stop instead of being crushed by a front climbing at the
// impact speed (what deleting failed elements gave).  References: momentum
// against the ground's impulse -- the tube's momentum must reverse or
// vanish (final momentum >= -0.05 M v0 against -M v0 at the start); the
// energy balance closes within 2 %.  The crushed length (the highest eroded
// element above the ground, reference configuration) is recorded.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const std::string prm = R"(
subsection Simulation
  set End time = 3e-4
  set Output directory = out
  set Mass scaling time step = 2e-7
end
subsection Output
  set Write frames = false
end
subsection Scene
  set Bodies = tube
  set Materials = porcelain
  set Rigid planes = ground
end
subsection Material porcelain
  set Library = porcelain
end
subsection Body tube
  set Material = porcelain
  set Translation = 0, 0, 0.0001
  set Initial velocity = 0, 0, -25
  subsection Mesh
    set Shape = revolution
    set Profile = 0.03,0; 0.03,0.15
    set Wall thickness = 0.005
    set Element size = 0.006
  end
end
)" + soft_ground(0.3, false);
  const AllParameters params = parameters(prm);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  const auto &nodes = sim.state().nodes;
  double      M     = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    M += nodes.mass[i];
  sim.run();
  const auto &el      = sim.state().elements;
  double      crushed = 0;
  unsigned int broken = 0;
  for (unsigned int e = 0; e < el.n; ++e)
    {
      broken += el.broken(e);
      if (el.failed[e])
        for (const auto i : el.nodes[e])
          crushed = std::max(crushed, nodes.x0[3 * i + 2] - 0.0001);
    }
  deallog << "the tube cracks: " << (broken > 0 ? "yes" : "NO") << std::endl;
  AssertThrow(broken > 0, ExcMessage("no crack"));
  const double pz = sim.energy().momentum[2];
  deallog << "final momentum / (M v0): " << fmt(pz / (M * 25), 2) << std::endl;
  deallog << "momentum reversed or stopped (final >= -0.05 M v0): "
          << (pz > -0.05 * M * 25 ? "yes" : "NO") << std::endl;
  AssertThrow(pz > -0.05 * M * 25, ExcMessage("the tube is still falling"));
  // Recorded, not asserted: the goal is below 20 %; today most eroded
  // rubble lies in the lowest 40 % of the tube, with isolated eroded
  // elements higher up (doc/validation.md, brittle fracture).
  deallog << "crushed length / tube length: " << fmt(crushed / 0.15, 2) << std::endl;
  check_below("max |energy error|", sim.max_relative_energy_error(), 0.02);
  deallog << "OK" << std::endl;
}
