// Reconstruction on a small fractured mesh (a 4 x 4 x 4 box of 320
// tetrahedra with a failed slab and scattered failed elements; nodes whose
// elements have all failed are particles, the paper's rule): every
// fragment's and particle's surface is closed and consistently oriented,
// and the enclosed volumes add up to the mesh volume -- in the reference
// configuration and after the particles have flown off (each piece moves
// with its particle).  Tolerance 1e-10 (the issue asks 1 %).
//
// The same as CGAL Surface_mesh objects (render/cleanup.h), with split
// points placed from a nodal damage field and the frames' history, the
// fragments turned and the particles flown off: CGAL finds every surface
// closed, valid and free of non-manifold vertices, and PMP::volume adds up
// to the mesh volume (1e-10); after the clean-up (edge-collapse
// simplification to half the edges, then tangential or shape smoothing)
// still closed and manifold, volume within 1 %.  The particle surfaces
// taken from the cache in a later frame (with more elements failed) are
// those built afresh, to 1e-12, and all surfaces closed and manifold.
// Fragment surfaces turned and moved rigidly come from the cache, equal to
// those built afresh to 1e-12 m; stretched by 1 % they are built again.

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <shatter/output/state_file.h>

#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>

#include <set>

#include "../tests.h"

#include "cleanup.h"
#include "reconstruction.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  Triangulation<3> tria;
  GridGenerator::subdivided_hyper_rectangle_with_simplices(tria,
                                                           {4, 4, 4},
                                                           Point<3>(),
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
      const auto e1 = cell->vertex(1) - cell->vertex(0),
                 e2 = cell->vertex(2) - cell->vertex(0),
                 e3 = cell->vertex(3) - cell->vertex(0);
      if (e1 * cross_product_3d(e2, e3) < 0)
        std::swap(t[2], t[3]);
      tets.insert(tets.end(), t.begin(), t.end());
      seed           = seed * 1103515245u + 12345u;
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
        closed       = closed && c;
      }
    deallog << what << ": " << r.n_fragments << " fragments, "
            << owners.size() - r.n_fragments
            << " particle pieces, all closed: " << (closed ? "yes" : "NO")
            << std::endl;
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

  // CGAL surface meshes.  Nodal damage: 1 on particles, scattered in
  // [0, 0.8] elsewhere; threshold 0.5.
  std::vector<double> damage(n_nodes);
  for (unsigned int v = 0; v < n_nodes; ++v)
    {
      seed      = seed * 1103515245u + 12345u;
      damage[v] = particle[v] ? 1. : 0.8 * ((seed >> 16) % 1000) / 1000.;
    }
  Render::ReconstructionOptions ro;
  ro.damage_threshold = 0.5;
  // Frame 2: the whole mesh turned by 0.7 rad about z and the particles
  // flown off (as above).
  auto x2 = x;
  for (unsigned int v = 0; v < n_nodes; ++v)
    {
      const double c = std::cos(0.7), s = std::sin(0.7);
      const double px = x[3 * v], py = x[3 * v + 1];
      x2[3 * v]     = c * px - s * py;
      x2[3 * v + 1] = s * px + c * py;
    }
  auto cgal_check = [&](const std::vector<Render::OwnerSurface> &meshes,
                        const std::string                       &what,
                        const double                             tolerance) {
    namespace PMP = CGAL::Polygon_mesh_processing;
    bool   closed = true, valid = true, manifold = true;
    double volume = 0;
    for (const auto &m : meshes)
      {
        closed = closed && CGAL::is_closed(*m.mesh);
        valid  = valid && m.mesh->is_valid(false);
        for (const auto v : m.mesh->vertices())
          manifold = manifold && !PMP::is_non_manifold_vertex(v, *m.mesh);
        volume += PMP::volume(*m.mesh);
      }
    deallog << what << ": " << meshes.size()
            << " surface meshes, CGAL: closed: " << (closed ? "yes" : "NO")
            << ", valid: " << (valid ? "yes" : "NO")
            << ", no non-manifold vertex: " << (manifold ? "yes" : "NO")
            << std::endl;
    AssertThrow(closed && valid && manifold,
                ExcMessage(what + ": CGAL check failed"));
    if (tolerance > 0)
      check_relative(what + ": PMP::volume sum [m^3]", volume, 1., tolerance);
  };
  Render::ReconstructionHistory history;
  const auto                    r1 =
    Render::reconstruct(mesh, x0, failed, particle, &history, &damage, ro);
  cgal_check(Render::surface_meshes(r1),
             "frame 1, damage-placed points",
             1e-10);
  Render::CleanupCache cache;
  Render::surface_meshes(r1, Render::CleanupOptions(), &cache, &x0);
  const auto r2 =
    Render::reconstruct(mesh, x2, failed, particle, &history, &damage, ro);
  cgal_check(Render::surface_meshes(r2),
             "frame 2, turned and flown off",
             1e-10);
  for (const std::string smoothing : {"tangential", "shape"})
    {
      Render::CleanupOptions co;
      co.simplification       = "edge-collapse";
      co.simplification_ratio = 0.5;
      co.smoothing            = smoothing;
      const auto  cleaned     = Render::surface_meshes(r2, co);
      std::size_t before = 0, after = 0;
      for (const auto &m : cleaned)
        {
          before += m.n_triangles_reconstructed;
          after += m.mesh->number_of_faces();
        }
      deallog << "clean-up (edge-collapse 0.5, " << smoothing
              << " smoothing): triangles reduced to less than 60 %: "
              << (after < 0.6 * before ? "yes" : "NO") << std::endl;
      AssertThrow(after < 0.6 * before,
                  ExcMessage("the simplification did not simplify"));
      cgal_check(cleaned, "frame 2 cleaned up (" + smoothing + ")", 0.01);
    }

  // Frame 3: more elements fail (new particles); the old particles'
  // surfaces come from the cache.
  auto failed3 = failed;
  for (auto &f : failed3)
    {
      seed = seed * 1103515245u + 12345u;
      f    = f || (seed >> 16) % 4 == 0;
    }
  std::vector<std::uint8_t> particle3(n_nodes, 1);
  for (unsigned int e = 0; e < n_el; ++e)
    if (!failed3[e])
      for (const auto v : mesh.tets[e])
        particle3[v] = 0;
  for (unsigned int v = 0; v < n_nodes; ++v)
    if (particle3[v])
      damage[v] = 1;
  std::vector<std::uint8_t> skip(n_nodes, 0);
  unsigned int              n_new = 0, n_skipped = 0;
  for (unsigned int v = 0; v < n_nodes; ++v)
    {
      skip[v] = particle3[v] && cache.particle.count(v) > 0;
      n_skipped += skip[v];
      n_new += particle3[v] && !skip[v];
    }
  auto x3 = x2;
  for (unsigned int v = 0; v < n_nodes; ++v)
    if (particle3[v])
      x3[3 * v + 2] -= 0.5;
  Render::ReconstructionHistory history_copy = history;
  const auto                    r3           = Render::reconstruct(
    mesh, x3, failed3, particle3, &history, &damage, ro, &skip);
  const auto cached =
    Render::surface_meshes(r3, Render::CleanupOptions(), &cache, &x3, &skip);
  const auto r3_full = Render::reconstruct(
    mesh, x3, failed3, particle3, &history_copy, &damage, ro);
  const auto fresh = Render::surface_meshes(r3_full);
  deallog << "frame 3: " << n_new << " new particles, " << n_skipped
          << " from the cache; same owners: "
          << (cached.size() == fresh.size() ? "yes" : "NO") << std::endl;
  AssertThrow(n_new > 0 && n_skipped > 0 && cached.size() == fresh.size(),
              ExcMessage("frame 3 does not test the cache"));
  double worst = 0;
  for (std::size_t i = 0; i < cached.size(); ++i)
    {
      AssertThrow(cached[i].owner == fresh[i].owner &&
                    cached[i].mesh->number_of_vertices() ==
                      fresh[i].mesh->number_of_vertices(),
                  ExcMessage("a cached surface differs in its vertices"));
      std::vector<std::array<double, 3>> a, b;
      for (const auto v : cached[i].mesh->vertices())
        {
          const auto &p = cached[i].mesh->point(v);
          a.push_back({{p.x() + cached[i].translation[0],
                        p.y() + cached[i].translation[1],
                        p.z() + cached[i].translation[2]}});
        }
      for (const auto v : fresh[i].mesh->vertices())
        {
          const auto &p = fresh[i].mesh->point(v);
          b.push_back({{p.x() + fresh[i].translation[0],
                        p.y() + fresh[i].translation[1],
                        p.z() + fresh[i].translation[2]}});
        }
      // Match every cached vertex to its nearest fresh one.
      for (const auto &p : a)
        {
          double best = 1e300;
          for (const auto &q : b)
            best =
              std::min(best, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
          worst = std::max(worst, best);
        }
    }
  check_below("frame 3: cached surfaces from the fresh ones [m]", worst, 1e-12);
  // (New pieces start from the current shape, which the older pieces
  // of the fragments no longer fit exactly: no volume invariant here.)
  cgal_check(cached, "frame 3 with the cache", -1);

  // Fragments moved rigidly come from the cache (CleanupCache::fragment):
  // the whole box turned by 40 degrees about (1, 2, 3) and moved; every
  // fragment's surface is the cached one turned and moved, the same as
  // built afresh (no simplification, so that both are exact) to 1e-12 m;
  // then stretched by 1 % along x: every fragment is built again.
  {
    Render::CleanupOptions none;
    none.simplification = "none";
    Render::CleanupCache          fc;
    Render::ReconstructionHistory h;
    const auto                    ra =
      Render::reconstruct(mesh, x0, failed, particle, &h, &damage, ro);
    Render::surface_meshes(ra, none, &fc, &x0);
    const double angle = 40 * M_PI / 180, n = std::sqrt(14.);
    const double u[3] = {1 / n, 2 / n, 3 / n}, c = std::cos(angle),
                 si = std::sin(angle);
    auto xb         = x0;
    for (unsigned int v = 0; v < n_nodes; ++v)
      {
        const double *p     = &x0[3 * v];
        const double  up    = u[0] * p[0] + u[1] * p[1] + u[2] * p[2];
        const double  cr[3] = {u[1] * p[2] - u[2] * p[1],
                               u[2] * p[0] - u[0] * p[2],
                               u[0] * p[1] - u[1] * p[0]};
        for (unsigned int d = 0; d < 3; ++d)
          xb[3 * v + d] =
            c * p[d] + si * cr[d] + (1 - c) * up * u[d] + 0.3 * (d + 1);
      }
    const auto rb =
      Render::reconstruct(mesh, xb, failed, particle, &h, &damage, ro);
    const auto moved = Render::surface_meshes(rb, none, &fc, &xb);
    deallog << "turned and moved: " << fc.n_fragments_reused << " of "
            << rb.n_fragments << " fragment surfaces from the cache"
            << std::endl;
    AssertThrow(rb.n_fragments > 0 && fc.n_fragments_reused == rb.n_fragments,
                ExcMessage("rigidly moved fragments were built again"));
    const auto fresh_b = Render::surface_meshes(rb, none);
    double     worst_b = 0;
    for (std::size_t i = 0; i < moved.size(); ++i)
      if (moved[i].owner < rb.n_fragments)
        for (const auto v : moved[i].mesh->vertices())
          {
            const auto &p    = moved[i].mesh->point(v);
            double      best = 1e300;
            for (const auto w : fresh_b[i].mesh->vertices())
              {
                const auto &q = fresh_b[i].mesh->point(w);
                best = std::min(best, std::sqrt(CGAL::squared_distance(p, q)));
              }
            worst_b = std::max(worst_b, best);
          }
    check_below("fragments from the cache against built afresh [m]",
                worst_b,
                1e-12);
    auto xc = xb;
    for (unsigned int v = 0; v < n_nodes; ++v)
      xc[3 * v] *= 1.01;
    const auto rc =
      Render::reconstruct(mesh, xc, failed, particle, &h, &damage, ro);
    Render::surface_meshes(rc, none, &fc, &xc);
    deallog << "stretched by 1 %: fragment surfaces from the cache: "
            << fc.n_fragments_reused << std::endl;
    AssertThrow(fc.n_fragments_reused == 0,
                ExcMessage("a fragment stretched by 1 % came from the cache"));
  }
  deallog << "OK" << std::endl;
}
