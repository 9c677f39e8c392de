// POV-Ray scenes (Render/Write POV-Ray): the scene file of a unit cube
// right of the view axis, ray-traced by POV-Ray, shows the cube where the
// camera's projection puts it -- the covered fraction of the pixels within
// 2 % of the area of the projected corners' convex hull, its centre on the
// right (a left-handed camera would mirror it) -- and the same pixels as
// the OpenGL image of the same scene (intersection over union above 0.95).

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "../tests.h"

#include "cube_soup.h"
#include "renderer.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  /** Pixels brighter than the (black) background. */
  std::vector<std::uint8_t>
  coverage(const unsigned char *rgb,
           const unsigned int   n,
           const unsigned int   stride)
  {
    std::vector<std::uint8_t> c(n);
    for (unsigned int i = 0; i < n; ++i)
      c[i] = rgb[stride * i] + rgb[stride * i + 1] + rgb[stride * i + 2] > 30;
    return c;
  }

  double
  hull_area(std::vector<std::array<double, 2>> p)
  {
    std::sort(p.begin(), p.end());
    std::vector<std::array<double, 2>> h;
    auto cross = [](const auto &o, const auto &a, const auto &b) {
      return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    for (int pass = 0; pass < 2; ++pass)
      {
        const std::size_t base = h.size();
        for (const auto &q : p)
          {
            while (h.size() >= base + 2 &&
                   cross(h[h.size() - 2], h.back(), q) <= 0)
              h.pop_back();
            h.push_back(q);
          }
        h.pop_back();
        std::reverse(p.begin(), p.end());
      }
    double a = 0;
    for (std::size_t i = 0; i < h.size(); ++i)
      {
        const auto &u = h[i], &v = h[(i + 1) % h.size()];
        a += u[0] * v[1] - u[1] * v[0];
      }
    return 0.5 * std::abs(a);
  }
} // namespace

int
main()
{
  initlog();
  // A unit cube centred at (0.6, 0, 0.1).
  const double               c[3] = {0.6, 0, 0.1};
  const Render::TriangleSoup cube = cube_soup(c[0], c[1], c[2]);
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
  renderer.write_povray(cube, {}, {}, {}, "cube.pov");

  // Ray-traced by POV-Ray (no display, no anti-aliasing).
  const std::string cmd =
    "povray +W320 +H240 -A -D +FN +Ocube.png -GA +Icube.pov > povray.log 2>&1";
  const int rc = std::system(cmd.c_str());
  deallog << "povray ran: " << (rc == 0 ? "yes" : "NO") << std::endl;
  AssertThrow(rc == 0,
              ExcMessage("povray failed or is not installed (see povray.log)"));
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName("cube.png");
  reader->Update();
  vtkImageData *image = reader->GetOutput();
  int           dims[3];
  image->GetDimensions(dims);
  AssertThrow(dims[0] == 320 && dims[1] == 240,
              ExcMessage("povray image of the wrong size"));
  const unsigned int n_comp = image->GetNumberOfScalarComponents();
  // VTK's rows run bottom-up, as OpenGL's.
  const auto pov =
    coverage(static_cast<unsigned char *>(image->GetScalarPointer()),
             320 * 240,
             n_comp);
  const auto gl_image = renderer.render(cube, {}, {}, {});
  const auto gl       = coverage(gl_image.rgb.data(), 320 * 240, 3);

  // The projection: corners in normalised device coordinates.
  const double t      = std::tan(0.5 * p.field_of_view * M_PI / 180);
  const double aspect = double(p.width) / p.height;
  std::vector<std::array<double, 2>> corners;
  for (int i = 0; i < 8; ++i)
    {
      const double x     = c[0] + ((i & 1) ? 0.5 : -0.5),
                   y     = c[1] + ((i & 2) ? 0.5 : -0.5),
                   z     = c[2] + ((i & 4) ? 0.5 : -0.5);
      const double depth = y + D;
      corners.push_back({{x / (depth * t * aspect), z / (depth * t)}});
    }
  const double expected = hull_area(corners) / 4;
  for (const auto &[name, img] : {std::make_pair(std::string("POV-Ray"), &pov),
                                  std::make_pair(std::string("OpenGL"), &gl)})
    {
      double covered = 0, cx = 0;
      for (unsigned int i = 0; i < img->size(); ++i)
        if ((*img)[i])
          {
            covered += 1;
            cx += i % 320;
          }
      check_relative(name + ": covered fraction of the pixels",
                     covered / (320 * 240),
                     expected,
                     0.02);
      cx /= std::max(1., covered);
      deallog << name << ": the cube is right of the centre: "
              << (cx > 160 ? "yes" : "NO") << std::endl;
      AssertThrow(cx > 160, ExcMessage(name + ": the image is mirrored"));
    }
  double both = 0, either = 0;
  for (unsigned int i = 0; i < pov.size(); ++i)
    {
      both += pov[i] && gl[i];
      either += pov[i] || gl[i];
    }
  check_below("1 - intersection over union of the POV-Ray and OpenGL pixels",
              1 - both / either,
              0.05);
  deallog << "OK" << std::endl;
}
