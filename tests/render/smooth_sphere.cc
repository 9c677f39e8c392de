// Smooth shading of an intact body (issue 21 item 1): a ball of radius 0.5
// meshed with 10 752 tetrahedra (deal.II's hyper_ball, refined twice, 24
// tetrahedra per hexahedron, boundary vertices on the sphere), nothing
// failed, rendered through render_run (reconstructed shapes: one fragment)
// with a matte finish, no floor and no occlusion, 320 x 240.  Inside the
// ball's disc (pixels whose 5 x 5 neighbourhood is all ball), the largest
// luminance step between neighbouring pixels is at most the bound of a
// smoothly shaded sphere, 4 x 255 / R levels (R the disc's radius in
// pixels: the diffuse term changes by at most 255 over the radius, four
// times that for the light's terms and the tone curve's slope); the
// same ball with a Feature angle of 1 degree (every facet its own normal)
// exceeds it -- the bound sees the facets.

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <cmath>
#include <filesystem>

#include "../tests.h"

#include "fractured_box.h"
#include "renderer.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  /** RUN/render/mesh.bin and one state of the intact ball. */
  void
  write_ball(const std::filesystem::path &run)
  {
    Triangulation<3> hex, tria;
    GridGenerator::hyper_ball(hex, Point<3>(), 0.5);
    hex.refine_global(2);
    Triangulation<3> flat;
    GridGenerator::flatten_triangulation(hex, flat);
    GridGenerator::convert_hypercube_to_simplex_mesh(flat, tria);
    std::vector<bool> on_boundary(tria.n_vertices(), false);
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          for (const auto v : cell->face(f)->vertex_indices())
            on_boundary[cell->face(f)->vertex_index(v)] = true;
    std::vector<double> x0(3 * tria.n_vertices());
    for (unsigned int v = 0; v < tria.n_vertices(); ++v)
      {
        Point<3> p = tria.get_vertices()[v];
        if (on_boundary[v])
          p *= 0.5 / p.norm();
        for (unsigned int d = 0; d < 3; ++d)
          x0[3 * v + d] = p[d];
      }
    std::vector<std::uint32_t> tets;
    for (const auto &cell : tria.active_cell_iterators())
      {
        std::array<unsigned int, 4> t;
        for (unsigned int a = 0; a < 4; ++a)
          t[a] = cell->vertex_index(a);
        Tensor<1, 3> e[3];
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int d = 0; d < 3; ++d)
            e[k][d] = x0[3 * t[k + 1] + d] - x0[3 * t[0] + d];
        if (e[0] * cross_product_3d(e[1], e[2]) < 0)
          std::swap(t[2], t[3]);
        tets.insert(tets.end(), t.begin(), t.end());
      }
    const unsigned int n = tets.size() / 4, nv = tria.n_vertices();
    std::filesystem::remove_all(run);
    std::filesystem::create_directories(run / "render");
    Output::StateFile m;
    m.add("x0", x0);
    m.add("tets", tets);
    m.add("element_body", std::vector<std::uint32_t>(n, 0));
    m.add("node_body", std::vector<std::uint32_t>(nv, 0));
    m.write((run / "render" / "mesh.bin").string());
    Output::StateFile s;
    s.add("time", std::vector<double>{0.});
    s.add("x", x0);
    s.add("failed", std::vector<std::uint8_t>(n, 0));
    s.add("particle", std::vector<std::uint8_t>(nv, 0));
    s.add("radius", std::vector<double>(nv, 0.));
    s.add("damage", std::vector<double>(nv, 0.));
    s.write((run / "render" / "state_0000.bin").string());
    deallog << "ball: " << n << " tetrahedra, " << nv << " vertices"
            << std::endl;
  }

  /** Largest luminance step inside the disc, and the disc's radius [px]. */
  std::pair<double, double>
  largest_step(const Render::Image         &img,
               const std::array<double, 3> &background)
  {
    const unsigned int w = img.width, h = img.height;
    auto               L = [&](const unsigned int i, const unsigned int j) {
      const std::size_t p = 3 * (std::size_t(j) * w + i);
      return 0.2126 * img.rgb[p] + 0.7152 * img.rgb[p + 1] +
             0.0722 * img.rgb[p + 2];
    };
    std::vector<bool> ball(std::size_t(w) * h);
    unsigned int      area = 0;
    for (unsigned int j = 0; j < h; ++j)
      for (unsigned int i = 0; i < w; ++i)
        {
          const std::size_t p  = 3 * (std::size_t(j) * w + i);
          bool              bg = true;
          for (unsigned int c = 0; c < 3; ++c)
            bg = bg && img.rgb[p + c] == std::lround(255 * background[c]);
          ball[std::size_t(j) * w + i] = !bg;
          area += !bg;
        }
    double step = 0;
    for (unsigned int j = 2; j + 3 < h; ++j)
      for (unsigned int i = 2; i + 3 < w; ++i)
        {
          bool inside = true;
          for (int b = -2; b <= 2 && inside; ++b)
            for (int a = -2; a <= 2 && inside; ++a)
              inside = ball[std::size_t(j + b) * w + i + a];
          if (inside)
            step = std::max({step,
                             std::abs(L(i + 1, j) - L(i, j)),
                             std::abs(L(i, j + 1) - L(i, j))});
        }
    return {step, std::sqrt(area / M_PI)};
  }
} // namespace

int
main()
{
  initlog();
  const std::filesystem::path run = "ball";
  write_ball(run);
  Render::RenderParameters p;
  p.width             = 320;
  p.height            = 240;
  p.supersampling     = 2;
  p.camera            = "fixed";
  p.auto_camera       = false;
  p.camera_position   = {{1.6, -2.2, 1.2}};
  p.camera_target     = {{0, 0, 0}};
  p.field_of_view     = 35;
  p.ground            = false;
  p.shadows           = false;
  p.ambient_occlusion = false;
  p.finish            = {"matte"};
  p.simplification    = "none";
  double smooth = 0, radius = 0;
  for (const double angle : {40., 1.})
    {
      p.feature_angle = angle;
      Render::render_run(run.string(), p);
      const auto img = read_png((run / "images" / "frame_0000.png").string());
      const auto [s, r]  = largest_step(img, p.background);
      const double bound = 4 * 255 / r;
      deallog << "Feature angle " << angle << ": disc radius " << fmt(r, 2)
              << " px, largest step " << fmt(s, 1)
              << " levels, smooth-shading bound " << fmt(bound, 2) << std::endl;
      if (angle > 10)
        {
          smooth = s;
          radius = r;
          AssertThrow(r > 40, ExcMessage("the ball is not in view"));
          AssertThrow(s <= bound, ExcMessage("notches on a smooth body"));
        }
      else
        {
          AssertThrow(s > 4 * 255 / radius && s > smooth,
                      ExcMessage("the bound does not see flat facets"));
        }
    }
  deallog << "OK" << std::endl;
}
