// The render settings are read as strictly as a scene (issue 38, item 3):
// an unknown entry in subsection Render of a render file is an error that
// names the file, the line and the entry (it was ignored); a whole scene
// file works as a render file (its other subsections are not the
// renderer's), its Render values are read; a fixed camera at its target is
// refused naming the entries (it rendered blank frames).
// The render.prm a run writes for shatter-render (RenderParameters::to_prm)
// holds every entry the subsection Render declares (the radiograph's were
// missing, so 'Render after run' drew no radiographs), and reading it back
// gives the same file (a fixed point), radiograph settings included.
// A state file that is a directory or a device is refused by its kind at
// once (a device such as /dev/urandom was read until memory ran out).

#include <shatter/output/state_file.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "../tests.h"

#include "renderer.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  std::string
  refusal(const std::string &text)
  {
    {
      std::ofstream out("render_settings.prm");
      out << text;
    }
    try
      {
        dealii::ParameterHandler prm;
        Render::RenderParameters::declare_parameters(prm);
        Render::parse_render_file("render_settings.prm", prm);
        Render::RenderParameters p;
        p.parse_parameters(prm);
        return "";
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
  }
} // namespace

int
main()
{
  initlog();
  const std::string typo =
    refusal("subsection Render\n  set Resolutoin = 640, 360\nend\n");
  check_below(
    "an unknown Render entry is refused with the file, line 2 and the entry (0: yes)",
    typo.find("render_settings.prm") != std::string::npos &&
        typo.find("Line <2>") != std::string::npos &&
        typo.find("Resolutoin") != std::string::npos ?
      0 :
      1,
    0.5);
  // A scene file: other subsections with entries the renderer does not know.
  {
    std::ofstream out("render_settings.prm");
    out
      << "subsection Simulation  # the scene's\n  set End time = 1\nend\n"
         "subsection Render # the renderer's\n  set Resolution = 640, 360\nend\n"
         "subsection Material steel\n  set Density = 7850\nend\n";
  }
  dealii::ParameterHandler prm;
  Render::RenderParameters::declare_parameters(prm);
  bool read = true;
  try
    {
      Render::parse_render_file("render_settings.prm", prm);
      prm.enter_subsection("Render");
      read = prm.get("Resolution") == "640, 360";
      prm.leave_subsection();
    }
  catch (const std::exception &)
    {
      read = false;
    }
  check_below(
    "a scene file: its Render values read, its own subsections left alone (0: yes)",
    read ? 0 : 1,
    0.5);
  const std::string camera = refusal("subsection Render\n  set Camera = fixed\n"
                                     "  set Camera position = 1, 2, 3\n"
                                     "  set Camera target = 1, 2, 3\nend\n");
  check_below("a camera at its target is refused naming the entries (0: yes)",
              camera.find("Camera position") != std::string::npos &&
                  camera.find("Camera target") != std::string::npos ?
                0 :
                1,
              0.5);

  // Every declared entry in to_prm, and to_prm a fixed point of reading.
  {
    dealii::ParameterHandler declared;
    Render::RenderParameters::declare_parameters(declared);
    std::ostringstream all;
    declared.print_parameters(all, dealii::ParameterHandler::PRM);
    Render::RenderParameters p;
    p.radiograph              = true;
    p.radiograph_direction    = {{1, 0, 0}};
    p.radiograph_up           = {{0, 1, 0}};
    const std::string written = p.to_prm();
    const std::regex  entry("set ([^=]*[^= ]) *=");
    unsigned int      n = 0, missing = 0;
    const std::string text = all.str();
    for (auto it = std::sregex_iterator(text.begin(), text.end(), entry);
         it != std::sregex_iterator();
         ++it, ++n)
      if (!std::regex_search(written,
                             std::regex("set " + (*it)[1].str() + " *=")))
        {
          deallog << "missing in render.prm: " << (*it)[1].str() << std::endl;
          ++missing;
        }
    deallog << "entries declared in subsection Render: " << n << std::endl;
    check_below("entries missing in the render.prm a run writes", missing, 0.5);
    {
      std::ofstream out("render_settings.prm");
      out << written;
    }
    dealii::ParameterHandler prm;
    Render::RenderParameters::declare_parameters(prm);
    Render::parse_render_file("render_settings.prm", prm);
    Render::RenderParameters back;
    back.parse_parameters(prm);
    check_below("render.prm read back and written again differs (0: no)",
                back.to_prm() == written ? 0 : 1,
                0.5);
  }
  // State files that are not files.
  {
    namespace fs = std::filesystem;
    fs::remove_all("state_dir.bin");
    fs::create_directories("state_dir.bin");
    fs::remove_all("state_dev.bin");
    fs::create_symlink("/dev/urandom", "state_dev.bin");
    for (const auto &[file, kind] :
         {std::pair<std::string, std::string>{"state_dir.bin", "a directory"},
          {"state_dev.bin", "a device"}})
      {
        std::string message;
        try
          {
            Output::StateFile::read(file);
          }
        catch (const std::exception &e)
          {
            message = e.what();
          }
        deallog << file << ": " << message << std::endl;
        check_below(file + " refused as " + kind + " (0: yes)",
                    message.find(kind) != std::string::npos ? 0 : 1,
                    0.5);
      }
  }
}
