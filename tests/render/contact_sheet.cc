// The contact sheet (Render/Contact sheet times): five render states
// 0.5 ms apart of a small fractured mesh (the box of render/mesh_export,
// its particles flying off), rendered at 128 x 72 with Contact sheet times
// = 0.0004, 0.0011, 0.002 and 2 columns.  images/contact_sheet.png, read
// back with VTK's PNG reader, is 2 x 64 wide and 2 x 36 high (two rows of
// tiles of half a frame, the last tile white); its tiles, row by row from
// the top, are the written frames nearest the times -- frame_0001.png
// (0.5 ms), frame_0002.png (1 ms), frame_0004.png (2 ms) -- each read back
// and reduced 2 x 2 by a box filter here: every pixel within 1 of a level;
// and they differ from each other (the particles move).  A folder whose
// render states were written by two runs (their scene hashes differ) is
// refused with the foreign state's name.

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
  Render::RenderParameters params;
  params.width                 = 128;
  params.height                = 72;
  params.supersampling         = 1;
  params.contact_sheet_times   = {0.0004, 0.0011, 0.002};
  params.contact_sheet_columns = 2;
  Render::render_run(run.string(), params);

  const auto sheet = read_png((run / "images" / "contact_sheet.png").string());
  deallog << "contact sheet " << sheet.width << " x " << sheet.height
          << " (expected 128 x 72)" << std::endl;
  AssertThrow(sheet.width == 128 && sheet.height == 72,
              ExcMessage("wrong size"));
  const unsigned int                      expected[3] = {1, 2, 4};
  std::vector<std::vector<unsigned char>> tiles;
  for (unsigned int k = 0; k < 3; ++k)
    {
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%04u.png", expected[k]);
      const auto tile =
        Render::downscale(read_png((run / "images" / name).string()), 2);
      // Tile k: column k % 2, row k / 2 from the top (rows are bottom-up).
      const unsigned int         c = k % 2, r = 1 - k / 2;
      int                        worst = 0;
      std::vector<unsigned char> cut;
      for (unsigned int j = 0; j < 36; ++j)
        for (unsigned int i = 0; i < 64 * 3; ++i)
          {
            const int a = sheet.rgb[3 * ((r * 36 + j) * 128 + c * 64) + i];
            const int b = tile.rgb[3 * j * 64 + i];
            worst       = std::max(worst, std::abs(a - b));
            cut.push_back(a);
          }
      tiles.push_back(cut);
      deallog << "tile " << k << " is " << name
              << " reduced 2 x 2, max level difference " << worst
              << " <= 1: " << (worst <= 1 ? "yes" : "NO") << std::endl;
      AssertThrow(worst <= 1,
                  ExcMessage("tile " + std::to_string(k) + " differs"));
    }
  const bool distinct = tiles[0] != tiles[1] && tiles[1] != tiles[2];
  deallog << "the tiles differ from each other: " << (distinct ? "yes" : "NO")
          << std::endl;
  AssertThrow(distinct, ExcMessage("identical tiles"));
  int blank = 255;
  for (unsigned int j = 0; j < 36; ++j)
    for (unsigned int i = 0; i < 64 * 3; ++i)
      blank = std::min<int>(blank, sheet.rgb[3 * (j * 128 + 64) + i]);
  deallog << "the fourth tile is white: " << (blank == 255 ? "yes" : "NO")
          << std::endl;
  AssertThrow(blank == 255, ExcMessage("the empty tile is not white"));

  // A folder whose states come from two runs (a state of another scene
  // copied in) is refused, naming the foreign state.
  {
    const fs::path mixed = "mixed";
    const auto     b     = fractured_box(mixed, 0x1234u);
    write_state(
      b, b.x0, 0., (mixed / "render" / "state_0000.bin").string(), 0x1234u);
    write_state(
      b, b.x, 5e-4, (mixed / "render" / "state_0001.bin").string(), 0x5678u);
    std::string message;
    try
      {
        Render::render_run(mixed.string(), params);
      }
    catch (const std::exception &e)
      {
        message = e.what();
      }
    const bool refused = message.find("state_0001.bin") != std::string::npos &&
                         message.find("another run") != std::string::npos;
    deallog
      << "states of two runs in one folder refused, naming the foreign one: "
      << (refused ? "yes" : "NO") << std::endl;
    AssertThrow(refused,
                ExcMessage("mixed states accepted: '" + message + "'"));
  }
  deallog << "OK" << std::endl;
}
