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
// The same column onto a deformable ground: a concrete tile body 30 mm
// thick (rollers on its sides too) resting on a kinematic wall, reached
// through the mesh contact with its default enforcement: the same
// interface stress within 3 % (the tile's wave returns from its base after
// 15 us, past the plateau), and the balance within 1 %.

#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  constexpr double rho = 2640, E = 50e9, nu = 0.25, c0 = 3680, v0 = 20,
                   L = 0.02, w = 0.01, h = 0.00125;

  /** Mean sigma_zz at mid-height over the wave's plateau, and the energy error.
   */
  std::pair<double, double>
  flyer_on(const std::string &prm, double &z_ground)
  {
    const AllParameters params = parameters(prm);
    const auto         &g      = params.scene.materials[1];
    z_ground = g.density * std::sqrt(g.youngs_modulus * (1 - g.poissons_ratio) /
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

  std::pair<double, double>
  flyer(const std::string &ground, double &z_ground)
  {
    return flyer_on(
      granite_column(w,
                     h,
                     1.25e-5,
                     "0, 0, -20",
                     "granite, ground",
                     "floor",
                     "subsection Material ground\n  set Library = " + ground +
                       "\nend\nsubsection Rigid plane floor\n  set Ground "
                       "material = ground\nend\n"),
      z_ground);
  }

  /** The scene of the column over a concrete tile body (mesh contact). */
  std::string
  tile_scene()
  {
    std::string text = granite_column(
      w,
      h,
      1.25e-5,
      "0, 0, -20",
      "granite, concrete",
      "floor",
      "subsection Material concrete\n  set Library = concrete\nend\n"
      "subsection Rigid plane floor\n  set Point = 0, 0, -0.03\n"
      "  set Enforcement = kinematic\nend\n"
      "subsection Body tile\n  set Material = concrete\n"
      "  subsection Mesh\n    set Shape = box\n"
      "    set Lower corner = 0, 0, -0.03\n    set Upper corner = " +
        fmt(w, 17) + ", " + fmt(w, 17) +
        ", 0\n    set Element size = " + fmt(h, 17) +
        "\n  end\nend\n"
        "subsection Contact\n  set Mesh contact = true\nend\n");
    const std::string a = fmt(w, 17);
    text += roller_condition("txlo", "tile", "0, 0, 0", "1, 0, 0") +
            roller_condition("txhi", "tile", a + ", 0, 0", "1, 0, 0") +
            roller_condition("tylo", "tile", "0, 0, 0", "0, 1, 0") +
            roller_condition("tyhi", "tile", "0, " + a + ", 0", "0, 1, 0");
    // The column's scene lists one body and its four rollers: add the tile's.
    const auto replace = [&text](const std::string &from,
                                 const std::string &to) {
      const auto at = text.find(from);
      AssertThrow(at != std::string::npos,
                  ExcMessage("granite_column changed: " + from));
      text.replace(at, from.size(), to);
    };
    replace("set Bodies = slab", "set Bodies = slab, tile");
    replace(
      "set Boundary conditions = xlo, xhi, ylo, yhi",
      "set Boundary conditions = xlo, xhi, ylo, yhi, txlo, txhi, tylo, tyhi");
    return text;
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
  {
    double     Z2 = 0;
    const auto r  = flyer_on(tile_scene(), Z2);
    check_relative(
      "concrete tile body (mesh contact): interface stress v Z1 Z2 / (Z1 + Z2) [Pa]",
      r.first,
      v0 * Z1 * Z2 / (Z1 + Z2),
      0.03);
    check_below("concrete tile body: max |energy error|", r.second, 0.01);
  }
}
