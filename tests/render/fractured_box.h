/**
 * @file
 * The small fractured mesh of the render tests: a unit box of 4 x 4 x 4 x 6
 * tetrahedra with a failed slab (0.4 < x < 0.6) and scattered failed
 * elements, written as RUN/render/mesh.bin; nodes whose elements have all
 * failed are particles (the paper's rule), and @c x has them flown off by
 * up to 0.15 in each direction.  Also a PNG reader (VTK) for the image tests.
 */
#ifndef shatter_tests_render_fractured_box_h
#define shatter_tests_render_fractured_box_h

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <shatter/output/state_file.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <filesystem>

#include "renderer.h"

namespace shatter_tests
{
  struct FracturedBox
  {
    shatter::Render::RenderMesh mesh;
    unsigned int                n_nodes = 0;
    std::vector<double>         x0, x, radius, damage;
    std::vector<std::uint8_t>   failed, particle;
  };

  /** Write RUN/render/mesh.bin (RUN emptied first) and return the box;
   *  a nonzero @p scene_hash is recorded as the writing run's. */
  inline FracturedBox
  fractured_box(const std::filesystem::path &run,
                const std::uint32_t          scene_hash = 0)
  {
    using namespace dealii;
    namespace fs = std::filesystem;
    FracturedBox     b;
    Triangulation<3> tria;
    GridGenerator::subdivided_hyper_rectangle_with_simplices(tria,
                                                             {4, 4, 4},
                                                             Point<3>(),
                                                             Point<3>(1, 1, 1));
    b.n_nodes = tria.n_vertices();
    b.x0.resize(3 * b.n_nodes);
    std::vector<std::uint32_t> tets;
    for (unsigned int v = 0; v < b.n_nodes; ++v)
      for (unsigned int d = 0; d < 3; ++d)
        b.x0[3 * v + d] = tria.get_vertices()[v][d];
    unsigned int seed = 12345;
    for (const auto &cell : tria.active_cell_iterators())
      {
        std::array<unsigned int, 4> t;
        for (unsigned int a = 0; a < 4; ++a)
          t[a] = cell->vertex_index(a);
        const auto e1 = cell->vertex(1) - cell->vertex(0),
                   e2 = cell->vertex(2) - cell->vertex(0),
                   e3 = cell->vertex(3) - cell->vertex(0);
        if (e1 * cross_product_3d(e2, e3) < 0)
          std::swap(t[2], t[3]);
        tets.insert(tets.end(), t.begin(), t.end());
        seed           = seed * 1103515245u + 12345u;
        const double c = cell->center()[0];
        b.failed.push_back((c > 0.4 && c < 0.6) || (seed >> 16) % 5 == 0);
      }
    const unsigned int n_el = b.failed.size();
    fs::remove_all(run);
    fs::create_directories(run / "render");
    shatter::Output::StateFile m;
    m.add("x0", b.x0);
    m.add("tets", tets);
    m.add("element_body", std::vector<std::uint32_t>(n_el, 0));
    m.add("node_body", std::vector<std::uint32_t>(b.n_nodes, 0));
    if (scene_hash != 0)
      m.add("scene_hash", std::vector<std::uint32_t>{scene_hash});
    m.write((run / "render" / "mesh.bin").string());
    b.mesh =
      shatter::Render::RenderMesh::read((run / "render" / "mesh.bin").string());

    b.particle.assign(b.n_nodes, 1);
    for (unsigned int e = 0; e < n_el; ++e)
      if (!b.failed[e])
        for (const auto v : b.mesh.tets[e])
          b.particle[v] = 0;
    b.x = b.x0;
    b.radius.assign(b.n_nodes, 0.);
    b.damage.assign(b.n_nodes, 0.);
    for (unsigned int v = 0; v < b.n_nodes; ++v)
      if (b.particle[v])
        {
          b.radius[v] = b.damage[v] = 1;
          for (unsigned int d = 0; d < 3; ++d)
            {
              seed = seed * 1103515245u + 12345u;
              b.x[3 * v + d] += 0.3 * (((seed >> 16) % 1000) / 1000. - 0.5);
            }
        }
    return b;
  }

  /** Write a render state of @p b at time @p t with positions @p x (and
   *  the writing run's @p scene_hash if nonzero). */
  inline void
  write_state(const FracturedBox        &b,
              const std::vector<double> &x,
              const double               t,
              const std::string         &file,
              const std::uint32_t        scene_hash = 0)
  {
    shatter::Output::StateFile s;
    if (scene_hash != 0)
      s.add("scene_hash", std::vector<std::uint32_t>{scene_hash});
    s.add("time", std::vector<double>{t});
    s.add("x", x);
    s.add("failed", b.failed);
    s.add("particle", b.particle);
    s.add("radius", b.radius);
    s.add("damage", b.damage);
    s.write(file);
  }

  /** A PNG as rows bottom-up, RGB. */
  inline shatter::Render::Image
  read_png(const std::string &file)
  {
    vtkNew<vtkPNGReader> r;
    r->SetFileName(file.c_str());
    r->Update();
    vtkImageData *d = r->GetOutput();
    int           dim[3];
    d->GetDimensions(dim);
    shatter::Render::Image img;
    img.width     = dim[0];
    img.height    = dim[1];
    const int n_c = d->GetNumberOfScalarComponents();
    img.rgb.resize(3 * std::size_t(dim[0]) * dim[1]);
    const auto *p = static_cast<const unsigned char *>(d->GetScalarPointer());
    for (std::size_t k = 0; k < std::size_t(dim[0]) * dim[1]; ++k)
      for (unsigned int c = 0; c < 3; ++c)
        img.rgb[3 * k + c] = p[n_c * k + c];
    return img;
  }
} // namespace shatter_tests

#endif
