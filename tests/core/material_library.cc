// The material library (prm/materials): every file is read and checked by
// the same parser as a scene; 'Library' entries are read before the scene's
// own entries, which override them; an unknown library is an error naming
// the entry.  Each metal's, the glass's and the alumina's longitudinal wave
// speed from its E, nu and rho is checked against ultrasonic measurements
// (ASTM E494, Olympus/Evident, within 4-5 %), and the Mie-Grueneisen bulk
// sound speed of the materials that have one against sqrt(K/rho) of their
// elastic constants (8 %).
#include <shatter/scene/all_parameters.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  std::string
  scene(const std::string &library, const std::string &extra = "")
  {
    return R"(
subsection Simulation
  set End time = 1
end
subsection Scene
  set Bodies = b
  set Materials = m
end
subsection Material m
  set Library = )" +
           library + "\n" + extra + R"(
end
subsection Body b
  set Material = m
  subsection Mesh
    set Shape = box
  end
end
)";
  }
} // namespace

int
main()
{
  initlog();
  // The longitudinal (dilatational) wave speed of each library material,
  // c_L = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)) from its E, nu and
  // rho, against ultrasonic measurements of the same kind of material --
  // numbers the library's sources did not give it (doc/materials.md):
  // ASTM E494 tables X3.1/X3.2 (copper 4 700, aluminium 6 300, steel 5 900,
  // extruded and sintered alumina 10 200 m/s), Olympus/Evident's
  // thickness-gauge table (4340 steel 5 850 m/s), plate glass 5 710 m/s
  // (Boston Piezo-Optics).  Tolerance 4 % (alloys and grades differ by
  // that much); alumina 5 % (the library's is denser, 3 890 against 3 700
  // kg/m^3).
  const std::vector<std::tuple<std::string, double, double>> measured = {
    {"ofhc_copper", 4700, 0.04},
    {"42crmo4", 5900, 0.04},
    {"4340_steel", 5850, 0.04},
    {"al6061_t6", 6300, 0.04},
    {"al2017_t4", 6300, 0.04},
    {"glass", 5710, 0.04},
    {"alumina", 10200, 0.05}};
  for (const auto &[name, c_measured, tolerance] : measured)
    {
      const AllParameters p  = parameters(scene(name));
      const auto         &m  = p.scene.materials[0];
      const double        nu = m.poissons_ratio;
      check_relative(
        name + ": longitudinal wave speed against ultrasonic measurement [m/s]",
        std::sqrt(m.youngs_modulus * (1 - nu) /
                  ((1 + nu) * (1 - 2 * nu) * m.density)),
        c_measured,
        tolerance);
    }
  // The library's Mie-Grueneisen bulk sound speed c_0 (from shock data)
  // against sqrt(K / rho) of its elastic constants (from static or
  // ultrasonic tests): two independent sources describing one material,
  // within 8 %.
  for (const std::string name :
       {"ofhc_copper", "4340_steel", "al6061_t6", "al2017_t4", "granite"})
    {
      const AllParameters p = parameters(scene(name));
      const auto         &m = p.scene.materials[0];
      AssertThrow(m.eos, ExcMessage(name + " has no Mie-Grueneisen EOS"));
      const double K = m.youngs_modulus / (3 * (1 - 2 * m.poissons_ratio));
      check_relative(
        name + ": Mie-Grueneisen c_0 against sqrt(K / rho) of E and nu [m/s]",
        m.mie_gruneisen.c0,
        std::sqrt(K / m.density),
        0.08);
    }
  {
    const AllParameters p =
      parameters(scene("ofhc_copper", "  set Density = 8960"));
    const auto &m = p.scene.materials[0];
    const bool  ok =
      m.density == 8960 && m.johnson_cook.A == 90e6 && m.plasticity;
    deallog << "scene entries override the library, the rest is kept: "
            << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, ExcInternalError());
  }
  {
    std::string message;
    try
      {
        parameters(scene("unobtainium"));
      }
    catch (const ExcInput &e)
      {
        message = message_of(e);
      }
    const bool ok = message.find("Library") != std::string::npos &&
                    message.find("unobtainium") != std::string::npos;
    deallog << "unknown library: error names the entry and the name: "
            << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, ExcMessage(message));
  }
  deallog << "OK" << std::endl;
}
