// The contact sheet (Render/Contact sheet times): five render states
// 0.5 ms apart of a small fractured mesh (the box of render/mesh_export,
// its particles flying off), rendered at 128 x 72 with Contact sheet times
// = 0.0004, 0.0011, 0.002 and 2 columns.  images/contact_sheet.png, read
// back with VTK's PNG reader, is 2 x 64 wide and 2 x 36 high (two rows of
// tiles of half a frame, the last tile white); its tiles, row by row from
// the top, are the written frames nearest the times -- frame_0001.png
// (0.5 ms), frame_0002.png (1 ms), frame_0004.png (2 ms) -- each read back
// and reduced 2 x 2 by a box filter here: every pixel within 1 of a level;
// and they differ from each other (the particles move).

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


  Render::RenderParameters params;
  params.width                 = 128;
  params.height                = 72;
  params.supersampling         = 1;
  params.contact_sheet_times   = {0.0004, 0.0011, 0.002};
  params.contact_sheet_columns = 2;
  Render::render_run(run.string(), params);

  const auto sheet = read_png((run / "images" / "contact_sheet.png").string());
  deallog << "contact sheet " << sheet.width << " x " << sheet.height << " (expected 128 x 72)"
          << std::endl;
  AssertThrow(sheet.width == 128 && sheet.height == 72, ExcMessage("wrong size"));
  const unsigned int expected[3] = {1, 2, 4};
  std::vector<std::vector<unsigned char>> tiles;
  for (unsigned int k = 0; k < 3; ++k)
    {
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%04u.png", expected[k]);
      const auto tile = Render::downscale(read_png((run / "images" / name).string()), 2);
      // Tile k: column k % 2, row k / 2 from the top (rows are bottom-up).
      const unsigned int c = k % 2, r = 1 - k / 2;
      int                worst = 0;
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
      deallog << "tile " << k << " is " << name << " reduced 2 x 2, max level difference "
              << worst << " <= 1: " << (worst <= 1 ? "yes" : "NO") << std::endl;
      AssertThrow(worst <= 1, ExcMessage("tile " + std::to_string(k) + " differs"));
    }
  const bool distinct = tiles[0] != tiles[1] && tiles[1] != tiles[2];
  deallog << "the tiles differ from each other: " << (distinct ? "yes" : "NO") << std::endl;
  AssertThrow(distinct, ExcMessage("identical tiles"));
  int blank = 255;
  for (unsigned int j = 0; j < 36; ++j)
    for (unsigned int i = 0; i < 64 * 3; ++i)
      blank = std::min<int>(blank, sheet.rgb[3 * (j * 128 + 64) + i]);
  deallog << "the fourth tile is white: " << (blank == 255 ? "yes" : "NO") << std::endl;
  AssertThrow(blank == 255, ExcMessage("the empty tile is not white"));
  deallog << "OK" << std::endl;
}
