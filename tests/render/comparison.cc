// The paper's Fig. 8 as one command (Render/Comparison = true): the
// fractured box of render/contact_sheet (five states, particles flying off)
// rendered at 96 x 54 three times -- with Comparison, with Shapes = mesh
// (particles as spheres), and with the reconstructed shapes alone.  Every
// frame of the comparison, read back with VTK's PNG reader, is 96 x 108;
// its top half is the Shapes = mesh frame and its bottom half the
// reconstructed one (every pixel within 1 level: the renderer is
// deterministic); the two halves differ (spheres against shards).

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <shatter/output/state_file.h>

#include "../tests.h"
#include "renderer.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cstdio>
#include <filesystem>

using namespace shatter;
using namespace shatter_tests;

namespace
{
  /** A PNG as rows bottom-up, RGB. */
  Render::Image
  read_png(const std::string &file)
  {
    vtkNew<vtkPNGReader> r;
    r->SetFileName(file.c_str());
    r->Update();
    vtkImageData *d   = r->GetOutput();
    int           dim[3];
    d->GetDimensions(dim);
    Render::Image img;
    img.width  = dim[0];
    img.height = dim[1];
    const int n_c = d->GetNumberOfScalarComponents();
    img.rgb.resize(3 * std::size_t(dim[0]) * dim[1]);
    const auto *p = static_cast<const unsigned char *>(d->GetScalarPointer());
    for (std::size_t k = 0; k < std::size_t(dim[0]) * dim[1]; ++k)
      for (unsigned int c = 0; c < 3; ++c)
        img.rgb[3 * k + c] = p[n_c * k + c];
    return img;
  }
} // namespace

int
main()
{
  initlog();
  namespace fs = std::filesystem;
  Triangulation<3> tria;
  GridGenerator::subdivided_hyper_rectangle_with_simplices(tria, {4, 4, 4}, Point<3>(),
                                                           Point<3>(1, 1, 1));
  std::vector<double>        x0(3 * tria.n_vertices());
  std::vector<std::uint32_t> tets;
  for (unsigned int v = 0; v < tria.n_vertices(); ++v)
    for (unsigned int d = 0; d < 3; ++d)
      x0[3 * v + d] = tria.get_vertices()[v][d];
  std::vector<std::uint8_t> failed;
  unsigned int              seed = 12345;
  for (const auto &cell : tria.active_cell_iterators())
    {
      std::array<unsigned int, 4> t;
      for (unsigned int a = 0; a < 4; ++a)
        t[a] = cell->vertex_index(a);
      const auto e1 = cell->vertex(1) - cell->vertex(0), e2 = cell->vertex(2) - cell->vertex(0),
                 e3 = cell->vertex(3) - cell->vertex(0);
      if (e1 * cross_product_3d(e2, e3) < 0)
        std::swap(t[2], t[3]);
      tets.insert(tets.end(), t.begin(), t.end());
      seed           = seed * 1103515245u + 12345u;
      const double c = cell->center()[0];
      failed.push_back((c > 0.4 && c < 0.6) || (seed >> 16) % 5 == 0);
    }
  const unsigned int n_el = failed.size(), n_nodes = tria.n_vertices();
  const fs::path     run = "run";
  fs::remove_all(run);
  fs::create_directories(run / "render");
  Output::StateFile m;
  m.add("x0", x0);
  m.add("tets", tets);
  m.add("element_body", std::vector<std::uint32_t>(n_el, 0));
  m.add("node_body", std::vector<std::uint32_t>(n_nodes, 0));
  m.write((run / "render" / "mesh.bin").string());
  const auto mesh = Render::RenderMesh::read((run / "render" / "mesh.bin").string());

  // The paper's rule, and the particles flown off.
  std::vector<std::uint8_t> particle(n_nodes, 1);
  for (unsigned int e = 0; e < n_el; ++e)
    if (!failed[e])
      for (const auto v : mesh.tets[e])
        particle[v] = 0;
  auto                x = x0;
  std::vector<double> radius(n_nodes, 0.), damage(n_nodes, 0.);
  for (unsigned int v = 0; v < n_nodes; ++v)
    if (particle[v])
      {
        radius[v] = damage[v] = 1;
        for (unsigned int d = 0; d < 3; ++d)
          {
            seed = seed * 1103515245u + 12345u;
            x[3 * v + d] += 0.3 * (((seed >> 16) % 1000) / 1000. - 0.5);
          }
      }
  // Five frames 0.5 ms apart, the particles flying further each time.
  for (unsigned int f = 0; f < 5; ++f)
    {
      auto xf = x0;
      for (unsigned int v = 0; v < n_nodes; ++v)
        for (unsigned int d = 0; d < 3; ++d)
          xf[3 * v + d] += f / 4. * (x[3 * v + d] - x0[3 * v + d]);
      Output::StateFile s;
      s.add("time", std::vector<double>{5e-4 * f});
      s.add("x", xf);
      s.add("failed", failed);
      s.add("particle", particle);
      s.add("radius", radius);
      s.add("damage", damage);
      char name[32];
      std::snprintf(name, sizeof(name), "state_%04u.bin", f);
      s.write((run / "render" / name).string());
    }


  // The other two runs read the same render states.
  for (const std::string other : {"run_mesh", "run_shapes"})
    {
      fs::remove_all(other);
      fs::create_directories(fs::path(other));
      fs::copy(run / "render", fs::path(other) / "render", fs::copy_options::recursive);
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
      sizes = sizes && both.width == 96 && both.height == 108;
      if (!sizes)
        break;
      const std::size_t half = 3 * std::size_t(96) * 54;
      // Rows bottom-up: the bottom half first.
      for (std::size_t k = 0; k < half; ++k)
        {
          worst = std::max(worst, std::abs(int(both.rgb[k]) - int(shapes.rgb[k])));
          worst = std::max(worst, std::abs(int(both.rgb[half + k]) - int(mesh.rgb[k])));
        }
      halves_differ = halves_differ && mesh.rgb != shapes.rgb;
    }
  deallog << "comparison frames 96 x 108: " << (sizes ? "yes" : "NO") << std::endl;
  AssertThrow(sizes, ExcMessage("wrong frame size"));
  deallog << "top half = Shapes = mesh frame, bottom half = reconstructed frame, max level "
             "difference "
          << worst << " <= 1: " << (worst <= 1 ? "yes" : "NO") << std::endl;
  AssertThrow(worst <= 1, ExcMessage("the halves are not the two renders"));
  deallog << "spheres and shards differ: " << (halves_differ ? "yes" : "NO") << std::endl;
  AssertThrow(halves_differ, ExcMessage("identical halves"));
  deallog << "OK" << std::endl;
}
