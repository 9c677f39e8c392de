// The material library (prm/materials): every file is read and checked by
// the same parser as a scene; 'Library' entries are read before the scene's
// own entries, which override them; an unknown library is an error naming
// the entry.  Each library material's elastic wave speed sqrt(E/rho) is
// checked against the value of its source (doc/materials.md), 1 %.
#include <shatter/scene/all_parameters.h>

#include "../tests.h"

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
  set Library = )" + library + "\n" + extra + R"(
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
  // name, rho [kg/m^3], E [Pa] of the sources (doc/materials.md)
  const std::vector<std::tuple<std::string, double, double>> library = {
    {"ofhc_copper", 8930, 124e9},
    {"42crmo4", 7830, 206.9e9},
    {"4340_steel", 7810, 200e9},
    {"al6061_t6", 2700, 68.9e9},
    {"al2017_t4", 2785, 72.4e9},
    {"porcelain", 2400, 70e9},
    {"granite", 2640, 50e9}};
  for (const auto &[name, rho, E] : library)
    {
      const AllParameters p = parameters(scene(name));
      const auto &        m = p.scene.materials[0];
      check_relative(name + ": bar wave speed sqrt(E/rho) [m/s]",
                     std::sqrt(m.youngs_modulus / m.density),
                     std::sqrt(E / rho),
                     0.01);
    }
  {
    const AllParameters p = parameters(scene("ofhc_copper", "  set Density = 8960"));
    const auto &        m = p.scene.materials[0];
    const bool ok = m.density == 8960 && m.johnson_cook.A == 90e6 && m.plasticity;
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
