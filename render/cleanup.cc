#include "cleanup.h"

#include <deal.II/base/parallel.h>

#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/smooth_shape.h>
#include <CGAL/Polygon_mesh_processing/tangential_relaxation.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_ratio_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

using namespace dealii;

namespace shatter
{
  namespace Render
  {
    namespace PMP = CGAL::Polygon_mesh_processing;
    namespace SMS = CGAL::Surface_mesh_simplification;

    namespace
    {
      using Tri = std::array<std::uint32_t, 3>;

      /** One owner's triangles as a soup: welded points, triangles of
       *  point indices, and the element each comes from. */
      struct Soup
      {
        std::vector<Kernel::Point_3> points;
        std::vector<Tri>             tri;
        std::vector<std::uint32_t>   tri_element;
      };

      /** Weld the corners of the triangles @p tris of @p r by their
       *  coordinates (shared split points are equal to the bit) and drop
       *  the triangles with two equal corners: they have no area, and
       *  dropping them keeps every edge's two uses. */
      Soup
      weld(const Reconstruction &r,
           const unsigned int   *tris,
           const std::size_t     n)
      {
        std::vector<std::uint32_t> corner(3 * n);
        std::iota(corner.begin(), corner.end(), 0u);
        auto xyz = [&](const std::uint32_t c) {
          return &r.position[9 * tris[c / 3] + 3 * (c % 3)];
        };
        std::sort(corner.begin(),
                  corner.end(),
                  [&](const std::uint32_t a, const std::uint32_t b) {
                    const double *p = xyz(a), *q = xyz(b);
                    return std::lexicographical_compare(p, p + 3, q, q + 3);
                  });
        Soup                       s;
        std::vector<std::uint32_t> index(3 * n);
        for (std::size_t i = 0; i < corner.size(); ++i)
          {
            const double *p = xyz(corner[i]);
            if (i == 0 || !std::equal(p, p + 3, xyz(corner[i - 1])))
              s.points.emplace_back(p[0], p[1], p[2]);
            index[corner[i]] = s.points.size() - 1;
          }
        s.tri.reserve(n);
        for (std::size_t t = 0; t < n; ++t)
          {
            const Tri f{{index[3 * t], index[3 * t + 1], index[3 * t + 2]}};
            if (f[0] != f[1] && f[1] != f[2] && f[0] != f[2])
              {
                s.tri.push_back(f);
                s.tri_element.push_back(r.element.empty() ? 0u :
                                                            r.element[tris[t]]);
              }
          }
        return s;
      }

      /** A triangle and its reverse (two pieces of one owner meeting face
       *  to face) cancel. */
      void
      cancel_reversed(Soup &s)
      {
        auto                                      &tri         = s.tri;
        auto                                      &tri_element = s.tri_element;
        std::vector<std::pair<Tri, std::uint32_t>> key(tri.size());
        for (std::uint32_t t = 0; t < tri.size(); ++t)
          {
            auto f = tri[t];
            // Rotate the smallest first; the reverse then sorts next to it.
            const auto k = std::min_element(f.begin(), f.end()) - f.begin();
            std::rotate(f.begin(), f.begin() + k, f.end());
            key[t] = {f, t};
          }
        auto canonical = [](Tri f) {
          if (f[1] > f[2])
            std::swap(f[1], f[2]);
          return f;
        };
        std::sort(key.begin(), key.end(), [&](const auto &a, const auto &b) {
          return canonical(a.first) < canonical(b.first);
        });
        std::vector<std::uint8_t> drop(tri.size(), 0);
        for (std::size_t i = 0; i + 1 < key.size();)
          {
            std::size_t j = i;
            while (j < key.size() &&
                   canonical(key[j].first) == canonical(key[i].first))
              ++j;
            // Within the group: as many of one orientation cancel as of
            // the other.
            std::vector<std::uint32_t> pos, neg;
            for (std::size_t k = i; k < j; ++k)
              (key[k].first[1] < key[k].first[2] ? pos : neg)
                .push_back(key[k].second);
            for (std::size_t k = 0; k < std::min(pos.size(), neg.size()); ++k)
              drop[pos[k]] = drop[neg[k]] = 1;
            i = j;
          }
        std::size_t w = 0;
        for (std::size_t t = 0; t < tri.size(); ++t)
          if (!drop[t])
            {
              tri_element[w] = tri_element[t];
              tri[w++]       = tri[t];
            }
        tri.resize(w);
        tri_element.resize(w);
      }

      /** Half-edge h of a soup: face h / 3, from its corner h % 3 to the
       *  next. */
      std::uint32_t
      from(const Soup &s, const std::uint32_t h)
      {
        return s.tri[h / 3][h % 3];
      }

      std::uint32_t
      to(const Soup &s, const std::uint32_t h)
      {
        return s.tri[h / 3][(h % 3 + 1) % 3];
      }

      /**
       * The opposites of the half-edges @p group of an edge where pieces
       * touch (four or more uses): the two faces one element's piece has
       * at the edge bound that piece; the rest pair with the next face
       * clockwise about the edge (the outward normal turns the face's third
       * vertex counter-clockwise, so the piece lies clockwise of it).
       */
      void
      pair_touching_edge(const Soup                 &s,
                         const std::uint32_t        *group,
                         const std::size_t           n_group,
                         std::vector<std::uint32_t> &opposite)
      {
        // Angles of the third vertices about the axis a -> b.
        const std::uint32_t ea = std::min(from(s, group[0]), to(s, group[0])),
                            eb = std::max(from(s, group[0]), to(s, group[0]));
        const auto            &pa = s.points[ea], &pb = s.points[eb];
        const Kernel::Vector_3 d = pb - pa;
        Kernel::Vector_3 u = CGAL::cross_product(d, Kernel::Vector_3(1, 0, 0));
        if (u.squared_length() < 1e-6 * d.squared_length())
          u = CGAL::cross_product(d, Kernel::Vector_3(0, 1, 0));
        const Kernel::Vector_3 w = CGAL::cross_product(d, u);
        std::vector<std::pair<double, std::uint32_t>> around;
        for (std::size_t k = 0; k < n_group; ++k)
          {
            const std::uint32_t h = group[k];
            const auto         &c = s.points[s.tri[h / 3][(h % 3 + 2) % 3]];
            const auto          r = c - pa;
            around.emplace_back(std::atan2(r * w, r * u), h);
          }
        std::sort(around.begin(), around.end());
        const std::size_t m = around.size();
        for (std::size_t k = 0; k < m; ++k)
          {
            const std::uint32_t h = around[k].second;
            if (from(s, h) != ea)
              continue;
            std::uint32_t match = ~0u, count = 0;
            for (std::size_t l = 0; l < m; ++l)
              {
                const std::uint32_t g = around[l].second;
                if (s.tri_element[g / 3] == s.tri_element[h / 3])
                  {
                    ++count;
                    if (from(s, g) == eb)
                      match = g;
                  }
              }
            if (count == 2 && match != ~0u)
              {
                opposite[h]     = match;
                opposite[match] = h;
              }
          }
        for (std::size_t k = 0; k < m; ++k)
          {
            const std::uint32_t h = around[k].second;
            if (from(s, h) != ea || opposite[h] != ~0u)
              continue;
            // a -> b: its piece is clockwise (smaller angle).
            const std::uint32_t g = around[(k + m - 1) % m].second;
            if (from(s, g) == eb && opposite[g] == ~0u)
              {
                opposite[h] = g;
                opposite[g] = h;
              }
          }
      }

      /** The opposite of every half-edge: its twin on a manifold edge, its
       *  partner bounding the same piece on an edge where pieces touch;
       *  ~0u on an open edge. */
      std::vector<std::uint32_t>
      opposite_half_edges(const Soup &s)
      {
        const std::size_t          nt = s.tri.size();
        std::vector<std::uint32_t> half(3 * nt);
        std::iota(half.begin(), half.end(), 0u);
        auto edge_key = [&](const std::uint32_t h) {
          const std::uint64_t a = from(s, h), b = to(s, h);
          return std::min(a, b) << 32 | std::max(a, b);
        };
        std::sort(half.begin(),
                  half.end(),
                  [&](const std::uint32_t a, const std::uint32_t b) {
                    return edge_key(a) < edge_key(b);
                  });
        std::vector<std::uint32_t> opposite(3 * nt, ~0u);
        for (std::size_t i = 0; i < half.size();)
          {
            std::size_t j = i;
            while (j < half.size() && edge_key(half[j]) == edge_key(half[i]))
              ++j;
            if (j - i == 2 && from(s, half[i]) == to(s, half[i + 1]))
              {
                opposite[half[i]]     = half[i + 1];
                opposite[half[i + 1]] = half[i];
              }
            else if (j - i > 2)
              pair_touching_edge(s, &half[i], j - i, opposite);
            i = j;
          }
        return opposite;
      }

      /** Every vertex once per fan of faces about it (faces joined through
       *  their opposite half-edges): a vertex where pieces touch gets a
       *  copy per piece.  Returns the vertex of every corner and fills
       *  @p vertex_points. */
      std::vector<std::uint32_t>
      split_fans(const Soup                       &s,
                 const std::vector<std::uint32_t> &opposite,
                 std::vector<Kernel::Point_3>     &vertex_points)
      {
        const std::size_t          nt = s.tri.size();
        std::vector<std::uint32_t> corner_vertex(3 * nt, ~0u);
        for (std::uint32_t c0 = 0; c0 < 3 * nt; ++c0)
          if (corner_vertex[c0] == ~0u)
            {
              const std::uint32_t v  = s.tri[c0 / 3][c0 % 3];
              const std::uint32_t id = vertex_points.size();
              vertex_points.push_back(s.points[v]);
              // Walk the fan both ways: corner c of face t is the start of
              // half-edge c and the end of half-edge prev(c).
              std::vector<std::uint32_t> stack{c0};
              corner_vertex[c0] = id;
              while (!stack.empty())
                {
                  const std::uint32_t c = stack.back();
                  stack.pop_back();
                  const std::uint32_t t = c / 3, k = c % 3;
                  const std::uint32_t out_h = c, in_h = 3 * t + (k + 2) % 3;
                  for (const std::uint32_t h : {out_h, in_h})
                    {
                      const std::uint32_t o = opposite[h];
                      if (o == ~0u)
                        continue;
                      // The corner of v in the opposite face.
                      const std::uint32_t ot = o / 3;
                      for (std::uint32_t kk = 0; kk < 3; ++kk)
                        if (s.tri[ot][kk] == v &&
                            corner_vertex[3 * ot + kk] == ~0u)
                          {
                            corner_vertex[3 * ot + kk] = id;
                            stack.push_back(3 * ot + kk);
                          }
                    }
                }
            }
        return corner_vertex;
      }

      /** A vertex where pieces of one owner touch along several edges can
       *  leave a fan that is not a disc (seen in 3 of 11 199 surfaces of
       *  the paper-resolution vase, all large fragments): CGAL's repair as
       *  a last resort, which keeps every triangle but leaves those edges
       *  open; @p open_cause says where and how many. */
      void
      repair_soup(const Soup            &s,
                  const Kernel::Point_3 &at,
                  SurfaceMesh           &mesh,
                  std::string           *open_cause)
      {
        mesh.clear();
        std::vector<Kernel::Point_3>            points = s.points;
        std::vector<std::array<std::size_t, 3>> polygons;
        for (const auto &f : s.tri)
          polygons.push_back({{f[0], f[1], f[2]}});
        PMP::orient_polygon_soup(points, polygons);
        PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
        if (open_cause != nullptr && !CGAL::is_closed(mesh))
          {
            std::size_t border = 0;
            for (const auto h : mesh.halfedges())
              border += mesh.is_border(h);
            std::ostringstream o;
            o.precision(6);
            o << "pieces of this owner touch along several edges at the vertex ("
              << at.x() << ", " << at.y() << ", " << at.z()
              << "): the faces round it are not one fan, so no closed 2-manifold "
                 "holds them all; CGAL's soup repair kept every triangle and left "
              << border << " border edges";
            *open_cause = o.str();
          }
      }

      /**
       * The triangles @p tris (indices into r's triangles) of one owner as a
       * closed 2-manifold Surface_mesh.
       */
      SurfaceMesh
      build_mesh(const Reconstruction &r,
                 const unsigned int   *tris,
                 const std::size_t     n,
                 std::string          *open_cause = nullptr)
      {
        Soup s = weld(r, tris, n);
        cancel_reversed(s);
        const std::size_t            nt       = s.tri.size();
        const auto                   opposite = opposite_half_edges(s);
        std::vector<Kernel::Point_3> vertex_points;
        const auto  corner_vertex = split_fans(s, opposite, vertex_points);
        SurfaceMesh mesh;
        mesh.reserve(vertex_points.size(), 3 * nt / 2, nt);
        for (const auto &p : vertex_points)
          mesh.add_vertex(p);
        bool        ok     = true;
        std::size_t failed = 0;
        for (std::size_t t = 0; t < nt && ok; ++t)
          {
            ok =
              mesh.add_face(SurfaceMesh::Vertex_index(corner_vertex[3 * t]),
                            SurfaceMesh::Vertex_index(corner_vertex[3 * t + 1]),
                            SurfaceMesh::Vertex_index(
                              corner_vertex[3 * t + 2])) !=
              SurfaceMesh::null_face();
            failed = t;
          }
        if (!ok)
          repair_soup(s,
                      vertex_points[corner_vertex[3 * failed]],
                      mesh,
                      open_cause);
        return mesh;
      }
    } // namespace

    void
    clean_up(SurfaceMesh &mesh, const CleanupOptions &options)
    {
      if (options.simplification == "edge-collapse" &&
          mesh.number_of_faces() > 4)
        {
          SMS::Count_ratio_stop_predicate<SurfaceMesh> stop(
            options.simplification_ratio);
          SMS::edge_collapse(mesh, stop);
          mesh.collect_garbage();
        }
      if (options.smoothing != "none" && mesh.number_of_faces() > 4)
        {
          // Features: edges sharper than the feature angle, and their
          // vertices, stay where they are.
          auto eif =
            mesh
              .add_property_map<SurfaceMesh::Edge_index, bool>("e:feature",
                                                               false)
              .first;
          PMP::detect_sharp_edges(mesh, options.feature_angle, eif);
          auto vcm = mesh
                       .add_property_map<SurfaceMesh::Vertex_index, bool>(
                         "v:constrained", false)
                       .first;
          for (const auto e : mesh.edges())
            if (eif[e])
              {
                vcm[mesh.vertex(e, 0)] = true;
                vcm[mesh.vertex(e, 1)] = true;
              }
          if (options.smoothing == "tangential")
            PMP::tangential_relaxation(mesh,
                                       CGAL::parameters::number_of_iterations(
                                         options.smoothing_iterations)
                                         .edge_is_constrained_map(eif)
                                         .vertex_is_constrained_map(vcm));
          else
            {
              // The flow's time step scales with the square of the edge
              // length (cotangent Laplacian against the mass matrix).
              double l2 = 0;
              for (const auto e : mesh.edges())
                l2 += CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)),
                                             mesh.point(mesh.vertex(e, 1)));
              l2 /= std::max<std::size_t>(1, mesh.number_of_edges());
              PMP::smooth_shape(mesh,
                                0.05 * l2,
                                CGAL::parameters::number_of_iterations(
                                  options.smoothing_iterations)
                                  .vertex_is_constrained_map(vcm));
            }
          mesh.remove_property_map(vcm);
          mesh.remove_property_map(eif);
        }
    }

    namespace
    {
      /** The triangles of each owner (counting sort by owner): owner i's
       *  are tris[start[i] .. start[i+1]). */
      struct OwnerTriangles
      {
        std::vector<unsigned int> owners;
        std::vector<std::size_t>  start;
        std::vector<unsigned int> tris;
      };

      /** The owners of @p r's triangles, and the skipped particles (which
       *  have none). */
      OwnerTriangles
      group_by_owner(const Reconstruction            &r,
                     const std::vector<std::uint8_t> *skip)
      {
        OwnerTriangles g;
        auto          &owners = g.owners;
        owners                = r.owner;
        if (skip != nullptr)
          for (unsigned int v = 0; v < skip->size(); ++v)
            if ((*skip)[v])
              owners.push_back(r.n_fragments + v);
        std::sort(owners.begin(), owners.end());
        owners.erase(std::unique(owners.begin(), owners.end()), owners.end());
        const unsigned int max_owner = owners.empty() ? 0 : owners.back() + 1;
        std::vector<unsigned int> slot_of(max_owner, 0);
        for (unsigned int i = 0; i < owners.size(); ++i)
          slot_of[owners[i]] = i;
        g.start.assign(owners.size() + 1, 0);
        for (const auto o : r.owner)
          ++g.start[slot_of[o] + 1];
        for (std::size_t i = 0; i < owners.size(); ++i)
          g.start[i + 1] += g.start[i];
        g.tris.resize(r.owner.size());
        std::vector<std::size_t> fill(g.start.begin(), g.start.end() - 1);
        for (unsigned int t = 0; t < r.owner.size(); ++t)
          g.tris[fill[slot_of[r.owner[t]]]++] = t;
        return g;
      }

      /** Cached entries of the @p n owners (by the key @p key_of gives,
       *  invalid_unsigned_int: none) are looked up, and made, here, so
       *  that the parallel loop only reads and writes its own; those gone
       *  from the frame leave. */
      template <typename Map, typename KeyOf>
      std::vector<typename Map::mapped_type *>
      keep_or_create(Map &map, const unsigned int n, const KeyOf &key_of)
      {
        std::vector<typename Map::mapped_type *> entries(n, nullptr);
        Map                                      kept;
        for (unsigned int i = 0; i < n; ++i)
          if (const auto key = key_of(i);
              key != dealii::numbers::invalid_unsigned_int)
            {
              auto it = map.find(key);
              kept.emplace(key,
                           it != map.end() ? std::move(it->second) :
                                             typename Map::mapped_type());
            }
        map.swap(kept);
        for (unsigned int i = 0; i < n; ++i)
          if (const auto key = key_of(i);
              key != dealii::numbers::invalid_unsigned_int)
            entries[i] = &map.at(key);
        return entries;
      }

      /** A particle's surface: its triangles relative to it (@p xp),
       *  against the cached ones; built about the particle when they
       *  changed.  Returns whether it was built. */
      bool
      particle_surface(const Reconstruction &r,
                       const unsigned int   *tris,
                       const std::size_t     n,
                       const double         *xp,
                       const CleanupOptions &options,
                       CleanupCache::Entry  &entry,
                       std::vector<double>  &relative,
                       OwnerSurface         &out)
      {
        relative.resize(9 * n);
        double scale = 0;
        for (std::size_t t = 0; t < n; ++t)
          for (unsigned int k = 0; k < 9; ++k)
            {
              relative[9 * t + k] = r.position[9 * tris[t] + k] - xp[k % 3];
              scale = std::max(scale, std::abs(relative[9 * t + k]));
            }
        bool same =
          entry.mesh != nullptr && entry.relative.size() == relative.size();
        for (std::size_t k = 0; same && k < relative.size(); ++k)
          same = std::abs(relative[k] - entry.relative[k]) <= 1e-9 * scale;
        if (!same)
          {
            Reconstruction local;
            local.position = relative;
            for (std::size_t t = 0; t < n; ++t)
              local.element.push_back(r.element[tris[t]]);
            std::vector<unsigned int> ids(n);
            std::iota(ids.begin(), ids.end(), 0u);
            auto m = std::make_shared<SurfaceMesh>(
              build_mesh(local, ids.data(), n, &out.open_cause));
            clean_up(*m, options);
            entry.mesh     = m;
            entry.relative = relative;
            out.built      = true;
          }
        out.mesh = entry.mesh;
        return !same;
      }

      /** A fragment's cached surface moved by the best rigid motion
       *  (Kabsch) from the soup it was built from to its triangles
       *  @p tris now, if the largest misfit is within @p tolerance of its
       *  size.  Returns whether it was. */
      bool
      move_rigidly(const Reconstruction              &r,
                   const unsigned int                *tris,
                   const std::size_t                  n,
                   const CleanupCache::FragmentEntry &entry,
                   const double                       tolerance,
                   OwnerSurface                      &out)
      {
        const auto     &p0 = entry.soup;
        Eigen::Vector3d c0 = Eigen::Vector3d::Zero(),
                        c1 = Eigen::Vector3d::Zero();
        for (std::size_t t = 0; t < n; ++t)
          for (unsigned int k = 0; k < 3; ++k)
            {
              const double *q = &r.position[9 * tris[t] + 3 * k];
              c0 += Eigen::Vector3d(p0[9 * t + 3 * k],
                                    p0[9 * t + 3 * k + 1],
                                    p0[9 * t + 3 * k + 2]);
              c1 += Eigen::Vector3d(q[0], q[1], q[2]);
            }
        c0 /= 3. * n;
        c1 /= 3. * n;
        Eigen::Matrix3d H    = Eigen::Matrix3d::Zero();
        double          size = 0;
        for (std::size_t t = 0; t < n; ++t)
          for (unsigned int k = 0; k < 3; ++k)
            {
              const double   *q = &r.position[9 * tris[t] + 3 * k];
              Eigen::Vector3d a(p0[9 * t + 3 * k],
                                p0[9 * t + 3 * k + 1],
                                p0[9 * t + 3 * k + 2]);
              a -= c0;
              H += a * (Eigen::Vector3d(q[0], q[1], q[2]) - c1).transpose();
              size = std::max(size, a.norm());
            }
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(H,
                                              Eigen::ComputeFullU |
                                                Eigen::ComputeFullV);
        Eigen::Matrix3d                   D = Eigen::Matrix3d::Identity();
        D(2, 2) =
          (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 :
                                                                          1;
        const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
        double                misfit = 0;
        for (std::size_t t = 0; t < n && misfit <= tolerance * size; ++t)
          for (unsigned int k = 0; k < 3; ++k)
            {
              const double   *q = &r.position[9 * tris[t] + 3 * k];
              Eigen::Vector3d a(p0[9 * t + 3 * k],
                                p0[9 * t + 3 * k + 1],
                                p0[9 * t + 3 * k + 2]);
              misfit = std::max(
                misfit,
                (R * (a - c0) + c1 - Eigen::Vector3d(q[0], q[1], q[2])).norm());
            }
        if (misfit > tolerance * size)
          return false;
        auto m = std::make_shared<SurfaceMesh>(*entry.mesh);
        for (const auto v : m->vertices())
          {
            const auto     &p = m->point(v);
            Eigen::Vector3d y =
              R * (Eigen::Vector3d(p.x(), p.y(), p.z()) - c0) + c1;
            m->point(v) = Kernel::Point_3(y[0], y[1], y[2]);
          }
        out.mesh       = m;
        out.open_cause = entry.open_cause;
        return true;
      }
    } // namespace

    std::vector<OwnerSurface>
    surface_meshes(const Reconstruction            &r,
                   const CleanupOptions            &options,
                   CleanupCache                    *cache,
                   const std::vector<double>       *x,
                   const std::vector<std::uint8_t> *skip)
    {
      if (cache != nullptr && x == nullptr)
        throw std::runtime_error(
          "surface_meshes: a cache needs the node positions");
      if (skip != nullptr && cache == nullptr)
        throw std::runtime_error(
          "surface_meshes: skipped particles need a cache");
      const OwnerTriangles g      = group_by_owner(r, skip);
      const auto          &owners = g.owners;
      const unsigned int   n_own  = owners.size();
      // Cached particles (by node) and fragments (by name).
      std::vector<CleanupCache::Entry *> entry(n_own, nullptr);
      if (cache != nullptr)
        entry =
          keep_or_create(cache->particle, n_own, [&](const unsigned int i) {
            return owners[i] >= r.n_fragments ?
                     owners[i] - r.n_fragments :
                     dealii::numbers::invalid_unsigned_int;
          });
      std::vector<CleanupCache::FragmentEntry *> fentry(n_own, nullptr);
      if (cache != nullptr && cache->fragment_tolerance > 0)
        fentry =
          keep_or_create(cache->fragment, n_own, [&](const unsigned int i) {
            return owners[i] < r.n_fragments &&
                       owners[i] < r.fragment_root.size() ?
                     r.fragment_root[owners[i]] :
                     dealii::numbers::invalid_unsigned_int;
          });
      std::vector<OwnerSurface> out(n_own);
      std::vector<std::uint8_t> built(n_own, 0);
      std::vector<std::uint8_t> moved(n_own, 0);
      dealii::parallel::apply_to_subranges(
        0u,
        n_own,
        [&](const unsigned int b, const unsigned int e) {
          std::vector<double> relative;
          for (unsigned int i = b; i < e; ++i)
            {
              const std::size_t   n            = g.start[i + 1] - g.start[i];
              const unsigned int *tris         = g.tris.data() + g.start[i];
              out[i].owner                     = owners[i];
              out[i].n_triangles_reconstructed = n;
              if (entry[i] != nullptr)
                {
                  const unsigned int node = owners[i] - r.n_fragments;
                  const double      *xp   = &(*x)[3 * node];
                  out[i].translation      = {{xp[0], xp[1], xp[2]}};
                  if (skip != nullptr && (*skip)[node])
                    {
                      if (entry[i]->mesh == nullptr)
                        throw std::runtime_error(
                          "surface_meshes: a skipped particle is not cached");
                      out[i].mesh = entry[i]->mesh;
                      out[i].n_triangles_reconstructed =
                        entry[i]->relative.size() / 9;
                      continue;
                    }
                  built[i] = particle_surface(
                    r, tris, n, xp, options, *entry[i], relative, out[i]);
                  continue;
                }
              if (fentry[i] != nullptr && fentry[i]->mesh != nullptr &&
                  fentry[i]->soup.size() == 9 * n &&
                  move_rigidly(
                    r, tris, n, *fentry[i], cache->fragment_tolerance, out[i]))
                {
                  moved[i] = 1;
                  continue;
                }
              auto m = std::make_shared<SurfaceMesh>(
                build_mesh(r, tris, n, &out[i].open_cause));
              clean_up(*m, options);
              out[i].mesh  = m;
              out[i].built = true;
              built[i]     = owners[i] >= r.n_fragments;
              if (fentry[i] != nullptr)
                {
                  fentry[i]->soup.resize(9 * n);
                  for (std::size_t t = 0; t < n; ++t)
                    for (unsigned int k = 0; k < 9; ++k)
                      fentry[i]->soup[9 * t + k] = r.position[9 * tris[t] + k];
                  fentry[i]->mesh       = m;
                  fentry[i]->open_cause = out[i].open_cause;
                }
            }
        },
        16);
      if (cache != nullptr)
        {
          cache->n_built            = 0;
          cache->n_reused           = 0;
          cache->n_fragments_built  = 0;
          cache->n_fragments_reused = 0;
          for (unsigned int i = 0; i < n_own; ++i)
            if (fentry[i] != nullptr)
              (moved[i] ? cache->n_fragments_reused :
                          cache->n_fragments_built) += 1;
          for (unsigned int i = 0; i < n_own; ++i)
            if (owners[i] >= r.n_fragments)
              (built[i] ? cache->n_built : cache->n_reused) += 1;
        }
      return out;
    }
  } // namespace Render
} // namespace shatter
