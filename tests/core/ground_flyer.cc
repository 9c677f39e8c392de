// A flyer onto a ground material (issue 33, item 2): a granite column 20 mm
// long (rollers on its sides: uniaxial strain; the library granite without
// damage) lands flat at 20 m/s on a rigid plane that carries a ground
// material, the surface of an elastic ground (Rigid plane/Ground material,
// doc/theory.md section 8).  Reference: the 1D interface stress of two
// half-spaces of impedances Z1 = rho c_p of the granite (its longitudinal
// modulus rho_0 c_0^2 + 4G/3 with the Mie-Gruneisen EOS) and Z2 of the
// ground, sigma = v Z1 Z2 / (Z1 + Z2), which the compressive wave carries
// up the column: the mean sigma_zz of the elements at mid-height while the
// wave is there (before its reflection from the top returns), within 3 %,
// on concrete and on structural steel.  The balance closes (the radiated
// energy is the plane's work) within 1 %.

#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;

namespace
{
  constexpr double rho = 2640, E = 50e9, nu = 0.25, c0 = 3680, v0 = 20, L = 0.02, w = 0.01,
                   h = 0.00125;

  /** Mean sigma_zz at mid-height over the wave's plateau, and the energy error. */
  std::pair<double, double>
  flyer(const std::string &ground, double &z_ground)
  {
    const std::string prm = granite_column(w,
                                           h,
                                           1.25e-5,
                                           "0, 0, -20",
                                           "granite, ground",
                                           "floor",
                                           "subsection Material ground\n  set Library = " + ground +
                                             "\nend\nsubsection Rigid plane floor\n  set Ground "
                                             "material = ground\nend\n");
    const AllParameters params = parameters(prm);
    const auto &        g      = params.scene.materials[1];
    z_ground                   = g.density * std::sqrt(g.youngs_modulus * (1 - g.poissons_ratio) /
                                     (g.density * (1 + g.poissons_ratio) *
                                      (1 - 2 * g.poissons_ratio)));
    Time::Simulator sim(params, quiet_run());
    sim.setup();
    const auto &el = sim.state().elements;
    const auto &x0 = sim.state().nodes.x0;
    // The elements whose centroid is within one element of mid-height.
    std::vector<unsigned int> mid;
    for (unsigned int e = 0; e < el.n; ++e)
      {
        double z = 0;
        for (const unsigned int n : el.nodes[e])
          z += 0.25 * x0[3 * n + 2];
        if (std::abs(z - 1e-4 - 0.5 * L) < 0.5 * h)
          mid.push_back(e);
      }
    AssertThrow(!mid.empty(), ExcMessage("no element at mid-height"));
    // Contact at 5 us (0.1 mm at 20 m/s); the wave reaches mid-height at
    // 7.1 us and its release from the top returns at 11.2 us, its front
    // (spread over a few elements) from 10.3 us on: the plateau 7.5-10 us.
    double       sum = 0;
    unsigned int n   = 0;
    while (sim.time() < params.simulation.end_time * (1 - 1e-12))
      {
        sim.step();
        if (sim.time() > 7.5e-6 && sim.time() < 10e-6)
          {
            for (const unsigned int e : mid)
              sum -= el.stress[6 * e + 2];
            n += mid.size();
          }
      }
    return {sum / n, sim.max_relative_energy_error()};
  }
} // namespace

int
main()
{
  initlog();
  const double G  = E / (2 * (1 + nu));
  const double Z1 = rho * std::sqrt((rho * c0 * c0 + 4 * G / 3) / rho);
  for (const std::string ground : {"concrete", "structural_steel"})
    {
      double     Z2 = 0;
      const auto r  = flyer(ground, Z2);
      check_relative(ground + ": interface stress v Z1 Z2 / (Z1 + Z2) [Pa]",
                     r.first,
                     v0 * Z1 * Z2 / (Z1 + Z2),
                     0.03);
      check_below(ground + ": max |energy error|", r.second, 0.01);
    }
}
