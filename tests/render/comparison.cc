// The paper's Fig. 8 as one command (Render/Comparison = true): the
// fractured box of render/contact_sheet (five states, particles flying off)
// rendered at 96 x 54 three times -- with Comparison, with Shapes = mesh
// (particles as spheres), and with the reconstructed shapes alone.  Every
// frame of the comparison, read back with VTK's PNG reader, is 96 x 108;
// its top half is the Shapes = mesh frame and its bottom half the
// reconstructed one (every pixel within 1 level: the renderer is
// deterministic); the two halves differ (spheres against shards).

#include <cstdio>
#include <filesystem>

#include "../tests.h"

#include "fractured_box.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;


int
main()
{
  initlog();
  namespace fs       = std::filesystem;
  const fs::path run = "run";
  const auto     box = fractured_box(run);
  // Five frames 0.5 ms apart, the particles flying further each time.
  for (unsigned int f = 0; f < 5; ++f)
    {
      auto xf = box.x0;
      for (std::size_t k = 0; k < xf.size(); ++k)
        xf[k] += f / 4. * (box.x[k] - box.x0[k]);
      char name[32];
      std::snprintf(name, sizeof(name), "state_%04u.bin", f);
      write_state(box, xf, 5e-4 * f, (run / "render" / name).string());
    }
  // The other two runs read the same render states.
  for (const std::string other : {"run_mesh", "run_shapes"})
    {
      fs::remove_all(other);
      fs::create_directories(fs::path(other));
      fs::copy(run / "render",
               fs::path(other) / "render",
               fs::copy_options::recursive);
    }
  Render::RenderParameters params;
  params.width         = 96;
  params.height        = 54;
  params.supersampling = 1;
  Render::render_run("run_shapes", params);
  params.shapes = "mesh";
  Render::render_run("run_mesh", params);
  params.shapes     = "reconstructed";
  params.comparison = true;
  Render::render_run(run.string(), params);

  bool sizes = true, halves_differ = true;
  int  worst = 0;
  for (unsigned int f = 0; f < 5; ++f)
    {
      char name[32];
      std::snprintf(name, sizeof(name), "images/frame_%04u.png", f);
      const auto both   = read_png((run / name).string());
      const auto mesh   = read_png((fs::path("run_mesh") / name).string());
      const auto shapes = read_png((fs::path("run_shapes") / name).string());
      sizes             = sizes && both.width == 96 && both.height == 108;
      if (!sizes)
        break;
      const std::size_t half = 3 * std::size_t(96) * 54;
      // Rows bottom-up: the bottom half first.
      for (std::size_t k = 0; k < half; ++k)
        {
          worst =
            std::max(worst, std::abs(int(both.rgb[k]) - int(shapes.rgb[k])));
          worst =
            std::max(worst,
                     std::abs(int(both.rgb[half + k]) - int(mesh.rgb[k])));
        }
      halves_differ = halves_differ && mesh.rgb != shapes.rgb;
    }
  deallog << "comparison frames 96 x 108: " << (sizes ? "yes" : "NO")
          << std::endl;
  AssertThrow(sizes, ExcMessage("wrong frame size"));
  deallog
    << "top half = Shapes = mesh frame, bottom half = reconstructed frame, max level "
       "difference "
    << worst << " <= 1: " << (worst <= 1 ? "yes" : "NO") << std::endl;
  AssertThrow(worst <= 1, ExcMessage("the halves are not the two renders"));
  deallog << "spheres and shards differ: " << (halves_differ ? "yes" : "NO")
          << std::endl;
  AssertThrow(halves_differ, ExcMessage("identical halves"));
  deallog << "OK" << std::endl;
}
