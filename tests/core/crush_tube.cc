// Crush resistance of cracked brittle material: a porcelain tube (radius
// 30 mm, wall 5 mm, 150 mm long; smeared cracks) dropped on its end onto a
// rigid ground at 25 m/s.  The impact stress rho c v = 320 MPa is far above
// the tensile strength and the hoop tension of the tube's radial breathing
// (about nu rho c v = 55 MPa, doc/validation-brittle.md 5.3) cracks a weak
// porcelain, but cracked material carries compression, so the tube must
// decelerate and rebound or stop instead of being crushed by a front
// climbing at the impact speed (what deleting failed elements gave).
// References: momentum against the ground's impulse -- the tube's momentum
// must reverse or vanish (final momentum >= -0.05 M v0 against -M v0 at the
// start); the energy balance closes within 2 %.  The crushed length is the
// length of the tube (in slices of the element size, reference
// configuration) of which more than half the volume is eroded: below 20 %
// of the tube for the hard porcelain of prm/vase_drop.prm (issue 18's
// goal); recorded, not asserted, for the library's 40 MPa porcelain, whose
// hoop cracks are physical at this speed.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  /** Drop the tube of @p library; returns the crushed fraction of its length.
   */
  double
  drop(const std::string &library, const bool assert_goal)
  {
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
  set Library = )" + library +
                            R"(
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
    const auto         &el = sim.state().elements;
    const double        L = 0.15, h = 0.006;
    const unsigned int  n_slices = static_cast<unsigned int>(std::ceil(L / h));
    std::vector<double> volume(n_slices, 0.), eroded(n_slices, 0.);
    unsigned int        broken = 0;
    for (unsigned int e = 0; e < el.n; ++e)
      {
        broken += el.broken(e);
        // Reference centroid height and volume of the element.
        double x[4][3];
        double zc = 0;
        for (unsigned int k = 0; k < 4; ++k)
          for (unsigned int d = 0; d < 3; ++d)
            x[k][d] = nodes.x0[3 * el.nodes[e][k] + d];
        for (unsigned int k = 0; k < 4; ++k)
          zc += x[k][2] / 4;
        double a[3][3];
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int d = 0; d < 3; ++d)
            a[k][d] = x[k + 1][d] - x[0][d];
        const double V =
          std::abs(a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                   a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                   a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])) /
          6;
        const unsigned int s =
          std::min(n_slices - 1,
                   static_cast<unsigned int>(std::max(0., zc - 0.0001) / h));
        volume[s] += V;
        if (el.failed[e])
          eroded[s] += V;
      }
    unsigned int crushed_slices = 0;
    for (unsigned int s = 0; s < n_slices; ++s)
      crushed_slices += (eroded[s] > 0.5 * volume[s]);
    const double crushed = double(crushed_slices) / n_slices;
    deallog << library << ": the tube cracks: " << (broken > 0 ? "yes" : "NO")
            << std::endl;
    AssertThrow(broken > 0, ExcMessage("no crack"));
    const double pz = sim.energy().momentum[2];
    deallog << library << ": final momentum / (M v0): " << fmt(pz / (M * 25), 2)
            << std::endl;
    deallog << library
            << ": momentum reversed or stopped (final >= -0.05 M v0): "
            << (pz > -0.05 * M * 25 ? "yes" : "NO") << std::endl;
    AssertThrow(pz > -0.05 * M * 25, ExcMessage("the tube is still falling"));
    check_below(library + ": max |energy error|",
                sim.max_relative_energy_error(),
                0.02);
    deallog << library << ": crushed length / tube length: " << fmt(crushed, 2)
            << std::endl;
    if (assert_goal)
      check_below(library + ": crushed length / tube length", crushed, 0.2);
    return crushed;
  }
} // namespace

int
main()
{
  initlog();
  drop("hard_porcelain", true);
  drop("porcelain", false);
  deallog << "OK" << std::endl;
}
