// shatter-render OUTPUT_DIR [render.prm]: PNG frames (and an MP4 with
// ffmpeg) of a run from its render state files, without a display.
#include <deal.II/base/parameter_handler.h>

#include <shatter/base/exceptions.h>
#include <shatter/base/parameters.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "renderer.h"

using namespace dealii;

int
main(int argc, char **argv)
{
  using namespace shatter::Render;
  if (argc < 2 || std::string(argv[1]) == "--help")
    {
      std::cout
        << "usage: shatter-render OUTPUT_DIR [render.prm]\n"
           "Renders OUTPUT_DIR/render/state_*.bin (written with 'set Write render\n"
           "states = true' in subsection Output) into OUTPUT_DIR/images/frame_NNNN.png,\n"
           "OUTPUT_DIR/render/surface_NNNN.vtp (Write surfaces), OUTPUT_DIR/meshes/\n"
           "frame_NNNN.ply or .obj (Mesh export), OUTPUT_DIR/images/contact_sheet.png\n"
           "(Contact sheet times), OUTPUT_DIR/pov/\n"
           "frame_NNNN.pov (POV-Ray interval) and OUTPUT_DIR/movie.mp4 (with ffmpeg).\n"
           "Settings: subsection Render of render.prm, or of OUTPUT_DIR/render/render.prm.\n";
      return argc < 2 ? 2 : 0;
    }
  try
    {
      dealii::ParameterHandler prm;
      RenderParameters::declare_parameters(prm);
      std::string file =
        argc > 2 ? argv[2] : std::string(argv[1]) + "/render/render.prm";
      if (std::filesystem::exists(file))
        {
          parse_render_file(file, prm);
        }
      else if (argc > 2)
        throw std::runtime_error("cannot open '" + file + "'");
      RenderParameters params;
      params.parse_parameters(prm);
      render_run(argv[1], params);
    }
  catch (const std::exception &e)
    {
      std::cerr << "shatter-render: " << shatter::message_of(e) << std::endl;
      return 1;
    }
  return 0;
}
