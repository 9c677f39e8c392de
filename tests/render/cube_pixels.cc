// The renderer draws what the camera sees: a unit cube seen face-on by a
// fixed perspective camera covers the fraction of the pixels that the
// projection of its front face gives, within 2 %; a blank (background
// only) image would cover none, and a white one all.  Also: a state file
// written and read back is the same, and a truncated, foreign or corrupt
// (one byte flipped: its CRC-32) file is rejected with its name.

#include <shatter/output/state_file.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "../tests.h"

#include "cube_soup.h"
#include "renderer.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  // A unit cube [-0.5, 0.5]^3 as an outward-oriented triangle soup.
  const Render::TriangleSoup cube = cube_soup();
  Render::RenderParameters   p;
  p.width           = 320;
  p.height          = 240;
  p.supersampling   = 1;
  p.auto_camera     = false;
  const double D    = 3;
  p.camera_position = {{0, -D, 0}};
  p.camera_target   = {{0, 0, 0}};
  p.field_of_view   = 40;
  p.ground          = false;
  p.shadows         = false;
  p.background      = {{0, 0, 0}};
  Render::Renderer renderer(p);
  renderer.frame_camera(
    std::vector<double>(cube.position.begin(), cube.position.end()));
  const auto img = renderer.render(cube, {}, {}, {});

  unsigned int covered = 0;
  for (std::size_t i = 0; i < img.rgb.size(); i += 3)
    covered += img.rgb[i] + img.rgb[i + 1] + img.rgb[i + 2] > 0;
  const double fraction = double(covered) / (p.width * p.height);
  // The front face y = -0.5 at distance D - 0.5 spans +-a of the vertical
  // and +-a H/W of the horizontal normalised device coordinates.
  const double t        = std::tan(0.5 * p.field_of_view * M_PI / 180);
  const double a        = 0.5 / ((D - 0.5) * t);
  const double expected = a * a * p.height / p.width;
  check_relative("covered fraction of the pixels", fraction, expected, 0.02);
  AssertThrow(covered > 0 && covered < p.width * p.height,
              ExcMessage("a blank or full image"));

  // State files: round trip, truncation, foreign files.
  Output::StateFile s;
  s.add("x", std::vector<double>{1.5, -2, 3e-9});
  s.add("failed", std::vector<std::uint8_t>{0, 1});
  s.write("state.bin");
  const auto r = Output::StateFile::read("state.bin");
  deallog << "round trip equal: "
          << (r.f64("x") == std::vector<double>{1.5, -2, 3e-9} &&
                  r.u8("failed") == std::vector<std::uint8_t>{0, 1} ?
                "yes" :
                "NO")
          << std::endl;
  AssertThrow(r.f64("x")[2] == 3e-9, ExcMessage("round trip"));
  {
    std::ifstream in("state.bin", std::ios::binary);
    std::string   data((std::istreambuf_iterator<char>(in)),
                     std::istreambuf_iterator<char>());
    std::ofstream("truncated.bin", std::ios::binary)
      .write(data.data(), data.size() - 5);
    std::ofstream("foreign.bin") << "solid cube\nendsolid\n"
                                 << std::string(40, ' ');
    // One byte flipped in the middle of the data (rendered spikes before
    // the CRC-32).
    std::string corrupt = data;
    corrupt[corrupt.size() / 2] ^= 0x10;
    std::ofstream("corrupt.bin", std::ios::binary)
      .write(corrupt.data(), corrupt.size());
  }
  for (const std::string f : {"truncated.bin", "foreign.bin", "corrupt.bin"})
    {
      bool rejected = false;
      try
        {
          Output::StateFile::read(f);
        }
      catch (const std::exception &e)
        {
          rejected = std::string(e.what()).find(f) != std::string::npos &&
                     (f != "corrupt.bin" || std::string(e.what()).find(
                                              "CRC-32") != std::string::npos);
        }
      deallog << f << " rejected with its name: " << (rejected ? "yes" : "NO")
              << std::endl;
      AssertThrow(rejected, ExcMessage(f + " accepted"));
    }
  deallog << "OK" << std::endl;
}
