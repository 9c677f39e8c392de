// Reconstruction on a small fractured mesh (a 4 x 4 x 4 box of 320
// tetrahedra with a failed slab and scattered failed elements; nodes whose
// elements have all failed are particles, the paper's rule): every
// fragment's and particle's surface is closed and consistently oriented,
// and the enclosed volumes add up to the mesh volume -- in the reference
// configuration and after the particles have flown off (each piece moves
// with its particle).  Tolerance 1e-10 (the issue asks 1 %).

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <shatter/output/state_file.h>

#include "../tests.h"
#include "reconstruction.h"

#include <set>

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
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
      // deal.II's numbering is positively oriented for FE_SimplexP; check.
      const auto   e1 = cell->vertex(1) - cell->vertex(0), e2 = cell->vertex(2) - cell->vertex(0),
                 e3 = cell->vertex(3) - cell->vertex(0);
      if (e1 * cross_product_3d(e2, e3) < 0)
        std::swap(t[2], t[3]);
      tets.insert(tets.end(), t.begin(), t.end());
      seed = seed * 1103515245u + 12345u;
      const double c = cell->center()[0];
      failed.push_back((c > 0.4 && c < 0.6) || (seed >> 16) % 5 == 0);
    }
  const unsigned int n_el = failed.size(), n_nodes = tria.n_vertices();
  Output::StateFile  m;
  m.add("x0", x0);
  m.add("tets", tets);
  m.add("element_body", std::vector<std::uint32_t>(n_el, 0));
  m.add("node_body", std::vector<std::uint32_t>(n_nodes, 0));
  m.write("mesh.bin");
  const auto mesh = Render::RenderMesh::read("mesh.bin");

  // The paper's conversion rule.
  std::vector<std::uint8_t> particle(n_nodes, 1);
  for (unsigned int e = 0; e < n_el; ++e)
    if (!failed[e])
      for (const auto v : mesh.tets[e])
        particle[v] = 0;
  unsigned int n_particles = 0;
  for (const auto p : particle)
    n_particles += p;

  auto check = [&](const std::vector<double> &x, const std::string &what) {
    const auto             r = Render::reconstruct(mesh, x, failed, particle);
    std::set<unsigned int> owners(r.owner.begin(), r.owner.end());
    double                 sum    = 0;
    bool                   closed = true;
    for (const auto o : owners)
      {
        sum += Render::enclosed_volume(r, o);
        const bool c = Render::is_closed(r, o);
        closed = closed && c;
      }
    deallog << what << ": " << r.n_fragments << " fragments, "
            << owners.size() - r.n_fragments << " particle pieces, all closed: "
            << (closed ? "yes" : "NO") << std::endl;
    AssertThrow(closed, ExcMessage(what + ": a surface is open"));
    check_relative(what + ": enclosed volume [m^3]", sum, 1., 1e-10);
    return r;
  };
  deallog << "particles: " << (n_particles > 0 ? "some" : "NONE") << std::endl;
  AssertThrow(n_particles > 0, ExcMessage("no particle"));
  check(x0, "reference configuration");
  auto x = x0;
  for (unsigned int v = 0; v < n_nodes; ++v)
    if (particle[v])
      for (unsigned int d = 0; d < 3; ++d)
        {
          seed = seed * 1103515245u + 12345u;
          x[3 * v + d] += 0.3 * (((seed >> 16) % 1000) / 1000. - 0.5);
        }
  check(x, "particles flown off");
  deallog << "OK" << std::endl;
}
