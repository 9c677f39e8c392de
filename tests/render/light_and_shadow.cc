// Light, shadow and ambient occlusion of shatter-render (issue 21 item 3;
// doc/render.md, "Light and material"), on a smooth white (1, 1, 1) unit
// sphere of radius 0.5 resting on the ground z = 0, glazed, 320 x 180,
// fixed camera:
// - without the ground: no pixel of the sphere is clipped to 255 in all
//   channels (the tone curve never reaches white), the brightest is a
//   bright highlight (luminance >= 220) and the darkest is below 45 % of
//   it (the light shows the shape);
// - shadows, against the same frame without them: the ground pixels the
//   shadow darkens by more than 5 % include a penumbra (darkened by less
//   than 80 % of the full shadow's darkening) of at least 40 % of them with
//   Shadow softness = 0.1, and with hard shadows (softness 0) of at most
//   20 % (the anti-aliased edge of a small shadow) and a third of the soft
//   one's pixels;
// - ambient occlusion, against the same frame without it: it never
//   brightens a pixel (by more than 1 level of rounding), darkens the
//   ground round the sphere's foot by more than 8 % somewhere, and leaves
//   the open ground in the image's corners and the sphere's top unchanged
//   within 2 levels.

#include <cmath>

#include "../tests.h"

#include "renderer.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  /** A UV sphere of radius 0.5 at (0, 0, 0.5), smooth normals, white. */
  Render::TriangleSoup
  sphere_soup()
  {
    Render::TriangleSoup s;
    const unsigned int   nu = 96, nv = 48;
    auto point = [&](const unsigned int i, const unsigned int j) {
      const double u = 2 * M_PI * i / nu, v = M_PI * j / nv;
      return std::array<double, 3>{
        {std::sin(v) * std::cos(u), std::sin(v) * std::sin(u), std::cos(v)}};
    };
    auto put = [&](const std::array<double, 3> &n) {
      for (unsigned int d = 0; d < 3; ++d)
        {
          s.position.push_back(
            static_cast<float>(0.5 * n[d] + (d == 2 ? 0.5 : 0)));
          s.normal.push_back(static_cast<float>(n[d]));
          s.colour.push_back(1.f);
        }
    };
    for (unsigned int i = 0; i < nu; ++i)
      for (unsigned int j = 0; j < nv; ++j)
        {
          const auto a = point(i, j), b = point(i + 1, j),
                     c = point(i + 1, j + 1), d = point(i, j + 1);
          put(a), put(d), put(c);
          put(a), put(c), put(b);
          s.body.push_back(0);
          s.body.push_back(0);
        }
    return s;
  }

  double
  luminance(const Render::Image &img, const std::size_t p)
  {
    return 0.2126 * img.rgb[3 * p] + 0.7152 * img.rgb[3 * p + 1] +
           0.0722 * img.rgb[3 * p + 2];
  }

  Render::Image
  draw(Render::RenderParameters p, const Render::TriangleSoup &s)
  {
    Render::Renderer r(p);
    r.frame_camera(std::vector<double>(s.position.begin(), s.position.end()));
    return r.render(s, {}, {}, {});
  }
} // namespace

int
main()
{
  initlog();
  const auto               sphere = sphere_soup();
  Render::RenderParameters p;
  p.width           = 320;
  p.height          = 180;
  p.supersampling   = 2;
  p.camera          = "fixed";
  p.auto_camera     = false;
  p.camera_position = {{-2.4, -2.8, 1.5}};
  p.camera_target   = {{0.3, 0.2, 0.3}};
  p.field_of_view   = 35;
  p.ground_height   = 0;
  p.background      = {{0.16, 0.18, 0.22}};
  p.finish          = {"glazed"};
  // Occlusion within a tenth of the sphere's size of the framed radius.
  p.ambient_occlusion_radius = 0.25;
  const std::size_t n        = std::size_t(p.width) * p.height;

  // 1. No clipping; the highlight is bright; the light shows shape.
  {
    auto q               = p;
    q.ground             = false;
    q.ambient_occlusion  = false;
    const auto   img     = draw(q, sphere);
    unsigned int clipped = 0, covered = 0;
    double       brightest = 0, darkest = 255;
    for (std::size_t k = 0; k < n; ++k)
      {
        const bool bg = img.rgb[3 * k] == 41 && img.rgb[3 * k + 1] == 46 &&
                        img.rgb[3 * k + 2] == 56;
        if (bg)
          continue;
        ++covered;
        clipped += img.rgb[3 * k] == 255 && img.rgb[3 * k + 1] == 255 &&
                   img.rgb[3 * k + 2] == 255;
        brightest = std::max(brightest, luminance(img, k));
        darkest   = std::min(darkest, luminance(img, k));
      }
    deallog << "sphere pixels " << fmt(covered, 2) << ", clipped to white "
            << clipped << ", brightest luminance " << fmt(brightest, 2)
            << ", darkest / brightest " << fmt(darkest / brightest, 1)
            << std::endl;
    AssertThrow(covered > n / 20, ExcMessage("the sphere is not in view"));
    AssertThrow(clipped == 0, ExcMessage("lit pixels clipped to white"));
    AssertThrow(brightest >= 220, ExcMessage("no bright highlight"));
    AssertThrow(darkest < 0.45 * brightest,
                ExcMessage("flat shading: the light shows no shape"));
  }

  // 2. Shadows: a penumbra with soft shadows, almost none with hard ones.
  unsigned int soft_penumbra = 0;
  for (const double softness : {0.1, 0.})
    {
      auto q              = p;
      q.ambient_occlusion = false;
      q.shadow_softness   = softness;
      const auto lit      = [&] {
        auto r    = q;
        r.shadows = false;
        return draw(r, sphere);
      }();
      const auto          shaded = draw(q, sphere);
      double              full   = 0;
      std::vector<double> darkening(n, 0);
      for (std::size_t k = 0; k < n; ++k)
        {
          const double a = luminance(lit, k), b = luminance(shaded, k);
          darkening[k] = a > 0 ? 1 - b / a : 0;
          full         = std::max(full, darkening[k]);
        }
      unsigned int in_shadow = 0, penumbra = 0;
      for (std::size_t k = 0; k < n; ++k)
        if (darkening[k] > 0.05)
          {
            ++in_shadow;
            penumbra += darkening[k] < 0.8 * full;
          }
      const double fraction = double(penumbra) / std::max(1u, in_shadow);
      deallog << "Shadow softness " << softness << ": full shadow darkens by "
              << fmt(full, 1) << ", shadowed pixels " << fmt(in_shadow, 1)
              << ", penumbra fraction " << fmt(fraction, 1) << std::endl;
      AssertThrow(in_shadow > n / 100 && full > 0.3, ExcMessage("no shadow"));
      if (softness > 0)
        {
          soft_penumbra = penumbra;
          AssertThrow(fraction >= 0.4,
                      ExcMessage("hard shadow edge with Shadow softness > 0"));
        }
      else
        {
          AssertThrow(fraction <= 0.2 && soft_penumbra >= 3 * penumbra,
                      ExcMessage("soft edge with Shadow softness = 0"));
        }
    }

  // 3. Ambient occlusion: darkens the foot, never brightens, leaves open
  //    surfaces alone.
  {
    auto q          = p;
    q.shadows       = false;
    const auto with = draw(q, sphere);
    Render::Renderer::write_png(draw(p, sphere), "sphere.png");
    q.ambient_occlusion   = false;
    const auto without    = draw(q, sphere);
    int        brightened = 0;
    double     most       = 0;
    for (std::size_t k = 0; k < 3 * n; ++k)
      brightened = std::max(brightened, int(with.rgb[k]) - int(without.rgb[k]));
    for (std::size_t k = 0; k < n; ++k)
      if (luminance(without, k) > 0)
        most = std::max(most, 1 - luminance(with, k) / luminance(without, k));
    int corners = 0;
    for (const std::size_t k :
         {std::size_t(0), std::size_t(p.width - 1), n - p.width, n - 1})
      for (unsigned int c = 0; c < 3; ++c)
        corners = std::max(corners,
                           std::abs(int(with.rgb[3 * k + c]) -
                                    int(without.rgb[3 * k + c])));
    // The sphere's top: the brightest pixel of the frame without occlusion
    // in the upper half of the image.
    std::size_t top = 0;
    for (std::size_t k = n / 2; k < n; ++k)
      if (luminance(without, k) > luminance(without, top))
        top = k;
    int top_change = 0;
    for (unsigned int c = 0; c < 3; ++c)
      top_change = std::max(top_change,
                            std::abs(int(with.rgb[3 * top + c]) -
                                     int(without.rgb[3 * top + c])));
    deallog << "ambient occlusion: largest darkening " << fmt(most, 1)
            << ", largest brightening <= 1 level: "
            << (brightened <= 1 ? "yes" : "NO")
            << ", corners and the sphere's top within 2 levels: "
            << (corners <= 2 && top_change <= 2 ? "yes" : "NO") << std::endl;
    AssertThrow(brightened <= 1, ExcMessage("ambient occlusion brightens"));
    AssertThrow(most > 0.08, ExcMessage("no occlusion at the sphere's foot"));
    AssertThrow(corners <= 2 && top_change <= 2,
                ExcMessage("open surfaces occluded"));
  }
  deallog << "OK" << std::endl;
}
