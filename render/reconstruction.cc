#include "reconstruction.h"

#include <shatter/state/tetrahedron.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_set>

namespace shatter
{
  namespace Render
  {
    namespace
    {
      using State::face_vertices; // (shatter/state/tetrahedron.h)
      using P    = std::array<double, 3>;
      using Key4 = std::array<unsigned int, 4>;
      using W4   = std::array<double, 4>;
      using Base = std::array<unsigned int, 3>;

      constexpr unsigned int none = ~0u;
      constexpr Base         no_base{{~0u, ~0u, ~0u}};

      /** Sort a few vertex numbers (an entity's). */
      void
      sort_small(unsigned int *v, const unsigned int n)
      {
        for (unsigned int i = 1; i < n; ++i)
          for (unsigned int j = i; j > 0 && v[j - 1] > v[j]; --j)
            std::swap(v[j - 1], v[j]);
      }

      unsigned int
      find(std::vector<unsigned int> &parent, unsigned int i)
      {
        while (parent[i] != i)
          i = parent[i] = parent[parent[i]];
        return i;
      }

      /** A triangle's local frame (paper eq. 13): centroid, perimeter and
       *  the axes (first edge, in-plane normal to it, triangle normal). */
      struct Frame
      {
        P      c, ex, ey, ez;
        double perimeter = 0;
        bool   valid     = false;
      };

      double
      norm(const P &u)
      {
        return std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      }

      Frame
      frame(const Base &B, const std::vector<double> &pos)
      {
        Frame         F;
        const double *a = &pos[3 * B[0]], *b = &pos[3 * B[1]],
                     *c = &pos[3 * B[2]];
        P ab, ac, bc;
        for (unsigned d = 0; d < 3; ++d)
          {
            F.c[d] = (a[d] + b[d] + c[d]) / 3;
            ab[d]  = b[d] - a[d];
            ac[d]  = c[d] - a[d];
            bc[d]  = c[d] - b[d];
          }
        const double lab = norm(ab);
        F.perimeter      = lab + norm(ac) + norm(bc);
        const P      n{{ab[1] * ac[2] - ab[2] * ac[1],
                        ab[2] * ac[0] - ab[0] * ac[2],
                        ab[0] * ac[1] - ab[1] * ac[0]}};
        const double ln = norm(n);
        F.valid         = lab > 0 && ln > 1e-8 * F.perimeter * F.perimeter;
        if (!F.valid)
          return F;
        for (unsigned d = 0; d < 3; ++d)
          {
            F.ex[d] = ab[d] / lab;
            F.ez[d] = n[d] / ln;
          }
        F.ey = {{F.ez[1] * F.ex[2] - F.ez[2] * F.ex[1],
                 F.ez[2] * F.ex[0] - F.ez[0] * F.ex[2],
                 F.ez[0] * F.ex[1] - F.ez[1] * F.ex[0]}};
        return F;
      }

      /** A point in a frame's coordinates, divided by its perimeter. */
      P
      to_local(const Frame &F, const P &q)
      {
        P u;
        for (unsigned d = 0; d < 3; ++d)
          u[d] = q[d] - F.c[d];
        return P{
          {(u[0] * F.ex[0] + u[1] * F.ex[1] + u[2] * F.ex[2]) / F.perimeter,
           (u[0] * F.ey[0] + u[1] * F.ey[1] + u[2] * F.ey[2]) / F.perimeter,
           (u[0] * F.ez[0] + u[1] * F.ez[1] + u[2] * F.ez[2]) / F.perimeter}};
      }

      P
      from_local(const Frame &F, const P &l)
      {
        P q;
        for (unsigned d = 0; d < 3; ++d)
          q[d] = F.c[d] + F.perimeter *
                            (l[0] * F.ex[d] + l[1] * F.ey[d] + l[2] * F.ez[d]);
        return q;
      }

      /** An entity (vertex, edge, face or tetrahedron: its sorted
       *  vertices) seen by one owner. */
      struct Entity
      {
        unsigned int v[4];
        unsigned int n;
        W4           w;
        /** The entity's vertices that belong to the owner. */
        unsigned int owned[4];
        unsigned int m = 0;
        unsigned int o;

        P
        combine(const std::vector<double> &pos) const
        {
          P q{{0, 0, 0}};
          for (unsigned int k = 0; k < n; ++k)
            for (unsigned d = 0; d < 3; ++d)
              q[d] += w[k] * pos[3 * v[k] + d];
          return q;
        }

        P
        mean_of(const std::vector<double> &pos) const
        {
          P q{{0, 0, 0}};
          for (unsigned int k = 0; k < m; ++k)
            for (unsigned d = 0; d < 3; ++d)
              q[d] += pos[3 * owned[k] + d] / m;
          return q;
        }
      };

      /**
       * The reconstruction of one frame (see reconstruct() in the
       * header): the fragments and owners at set-up, then the three kinds
       * of triangles -- boundary faces of unfailed elements, the faces
       * they share with failed ones, and the corner regions of the split
       * elements.
       */
      class Reconstructor
      {
      public:
        Reconstructor(const RenderMesh                &mesh,
                      const std::vector<double>       &x,
                      const std::vector<std::uint8_t> &failed,
                      const std::vector<std::uint8_t> &particle,
                      ReconstructionHistory           *history,
                      const std::vector<double>       *damage,
                      const ReconstructionOptions     &options,
                      const std::vector<std::uint8_t> *skip);

        Reconstruction
        run();

      private:
        void
        find_fragments();
        void
        assign_owners();
        void
        freeze_weights();
        void
        collect_base_faces();
        void
        collect_failed_edges();

        bool
        belongs(const unsigned int v, const unsigned int o) const;
        double
        edge_fraction(const unsigned int a, const unsigned int b) const;
        W4
        compute_weights(const unsigned int *v, const unsigned int n) const;
        W4
        weights(const unsigned int *v, const unsigned int n) const;
        Base
        find_base(const unsigned int *owned,
                  const unsigned int  m,
                  const unsigned int  o) const;
        bool
        stretched(const Entity &s) const;

        P
        point(const unsigned int *v_in,
              const unsigned int  n,
              const unsigned int  o);
        P
        from_reference(const Entity &s, const P &mean) const;
        P
        tracked_point(const Entity &s, const P &mean);
        P
        predict(const ReconstructionHistory::Frozen &z, const P &mean) const;

        void
        triangle(const P &a, const P &b, const P &c, const unsigned int o);
        void
        quad(const P           &a,
             const P           &b,
             const P           &c,
             const P           &d,
             const unsigned int o);
        bool
        edge_split(const unsigned int a, const unsigned int b) const;

        void
        boundary_faces();
        void
        interface_faces();
        void
        split_elements();
        void
        corner_region(const unsigned int e,
                      const unsigned int a,
                      const unsigned int o);

        const RenderMesh                &mesh;
        const std::vector<double>       &x;
        const std::vector<std::uint8_t> &failed;
        const std::vector<std::uint8_t> &particle;
        ReconstructionHistory           *history;
        const std::vector<double>       *damage;
        const ReconstructionOptions     &options;
        const std::vector<std::uint8_t> *skip;
        const unsigned int               n_el, n_nodes;
        const bool                       use_damage;

        Reconstruction r;
        /** Fragment of every unfailed element (-1: failed). */
        std::vector<int> fragment;
        /** Owner of every node. */
        std::vector<unsigned int> owner;
        /** The fragments each node belongs to. */
        std::vector<std::vector<unsigned int>> node_fragments;
        /** Base triangles: the faces of the fragments' boundaries, and per
         *  node those through it (CSR). */
        std::vector<unsigned int> node_face_start, node_face_list;
        std::vector<std::array<unsigned int, 3>> boundary_face;
        std::vector<unsigned int>                boundary_face_fragment;
        /** Edges of failed elements (lo << 32 | hi). */
        std::unordered_set<std::uint64_t> failed_edges;
        /** The element the triangles being added come from. */
        unsigned int current_element = 0;
      };

      Reconstructor::Reconstructor(const RenderMesh                &mesh,
                                   const std::vector<double>       &x,
                                   const std::vector<std::uint8_t> &failed,
                                   const std::vector<std::uint8_t> &particle,
                                   ReconstructionHistory           *history,
                                   const std::vector<double>       *damage,
                                   const ReconstructionOptions     &options,
                                   const std::vector<std::uint8_t> *skip)
        : mesh(mesh)
        , x(x)
        , failed(failed)
        , particle(particle)
        , history(history)
        , damage(damage)
        , options(options)
        , skip(skip)
        , n_el(mesh.tets.size())
        , n_nodes(mesh.x0.size() / 3)
        , use_damage(damage != nullptr && options.damage_threshold >= 0)
      {
        if (x.size() != mesh.x0.size() || failed.size() != n_el ||
            particle.size() != n_nodes)
          throw std::runtime_error(
            "reconstruct: the frame does not match the mesh");
        if (use_damage && damage->size() != n_nodes)
          throw std::runtime_error(
            "reconstruct: the damage does not match the mesh");
      }

      Reconstruction
      Reconstructor::run()
      {
        find_fragments();
        assign_owners();
        if (use_damage && history != nullptr)
          freeze_weights();
        if (options.rotate)
          collect_base_faces();
        collect_failed_edges();
        boundary_faces();
        interface_faces();
        const std::size_t unsplit = r.owner.size();
        split_elements();
        r.n_split_triangles = r.owner.size() - unsplit;
        return std::move(r);
      }

      /** Fragments: unfailed elements joined through shared faces, each
       *  named by its lowest element (the union-find root), a name that
       *  lasts while the fragment does, for the history. */
      void
      Reconstructor::find_fragments()
      {
        std::vector<unsigned int> parent(n_el);
        std::iota(parent.begin(), parent.end(), 0u);
        for (unsigned int e = 0; e < n_el; ++e)
          if (!failed[e])
            for (unsigned int f = 0; f < 4; ++f)
              {
                const int nb = mesh.neighbour[4 * e + f];
                if (nb >= 0 && !failed[nb])
                  {
                    const unsigned a = find(parent, e), b = find(parent, nb);
                    if (a != b)
                      parent[std::max(a, b)] = std::min(a, b);
                  }
              }
        fragment.assign(n_el, -1);
        std::vector<int> id(n_el, -1);
        for (unsigned int e = 0; e < n_el; ++e)
          if (!failed[e])
            {
              const unsigned int root = find(parent, e);
              if (id[root] < 0)
                {
                  id[root] = r.n_fragments++;
                  r.fragment_body.push_back(mesh.element_body[e]);
                  r.fragment_root.push_back(root);
                }
              fragment[e] = id[root];
            }
      }

      /** Owner of every node: its particle, or the fragment of its lowest
       *  unfailed element; and the fragments each node belongs to (usually
       *  one; more where pieces touch only at a node or an edge). */
      void
      Reconstructor::assign_owners()
      {
        owner.assign(n_nodes, none);
        for (unsigned int e = 0; e < n_el; ++e)
          if (!failed[e])
            for (const auto v : mesh.tets[e])
              if (owner[v] == none)
                owner[v] = fragment[e];
        for (unsigned int v = 0; v < n_nodes; ++v)
          if (particle[v] || owner[v] == none)
            owner[v] = r.n_fragments + v;

        node_fragments.assign(n_nodes, {});
        for (unsigned int e = 0; e < n_el; ++e)
          if (!failed[e])
            for (const auto v : mesh.tets[e])
              {
                auto &l = node_fragments[v];
                if (std::find(l.begin(), l.end(), unsigned(fragment[e])) ==
                    l.end())
                  l.push_back(fragment[e]);
              }
      }

      bool
      Reconstructor::belongs(const unsigned int v, const unsigned int o) const
      {
        if (o >= r.n_fragments)
          return o == r.n_fragments + v;
        const auto &l = node_fragments[v];
        return std::find(l.begin(), l.end(), o) != l.end();
      }

      /** Split-point weights (barycentric in the entity's sorted
       *  vertices): an edge point where the nodal damage interpolated along
       *  the edge crosses the threshold (else the midpoint); face and
       *  tetrahedron points the means of their edge points. */
      double
      Reconstructor::edge_fraction(const unsigned int a,
                                   const unsigned int b) const
      {
        if (history != nullptr)
          {
            const auto it = history->weights.find(Key4{{a, b, ~0u, ~0u}});
            if (it != history->weights.end())
              return it->second[1];
          }
        const double da = (*damage)[a], db = (*damage)[b],
                     th = options.damage_threshold;
        double s        = 0.5;
        if ((da - th) * (db - th) < 0)
          s = (th - da) / (db - da);
        return std::clamp(s,
                          options.min_edge_fraction,
                          1 - options.min_edge_fraction);
      }

      W4
      Reconstructor::compute_weights(const unsigned int *v,
                                     const unsigned int  n) const
      {
        W4 w{{0, 0, 0, 0}};
        if (n == 1)
          w[0] = 1;
        else if (n == 2)
          {
            const double s = edge_fraction(v[0], v[1]);
            w[0]           = 1 - s;
            w[1]           = s;
          }
        else
          {
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = i + 1; j < n; ++j)
                {
                  const double s = edge_fraction(v[i], v[j]);
                  w[i] += 1 - s;
                  w[j] += s;
                }
            const double edges = n == 3 ? 3 : 6;
            for (unsigned int i = 0; i < n; ++i)
              w[i] /= edges;
          }
        return w;
      }

      W4
      Reconstructor::weights(const unsigned int *v, const unsigned int n) const
      {
        if (!use_damage || n == 1)
          {
            W4 w{{0, 0, 0, 0}};
            for (unsigned int i = 0; i < n; ++i)
              w[i] = 1. / n;
            return w;
          }
        if (history != nullptr)
          {
            Key4 k{{~0u, ~0u, ~0u, ~0u}};
            std::copy(v, v + n, k.begin());
            const auto it = history->weights.find(k);
            if (it != history->weights.end())
              return it->second;
          }
        return compute_weights(v, n);
      }

      /** Frozen once: the weights of every entity of a failed element,
       *  from the damage of the frame it is first seen failed in (edges
       *  first, so that faces and the tetrahedron use the frozen edge
       *  points). */
      void
      Reconstructor::freeze_weights()
      {
        for (unsigned int e = 0; e < n_el; ++e)
          if (failed[e])
            {
              const auto &t = mesh.tets[e];
              for (unsigned int n = 2; n <= 4; ++n)
                for (unsigned int mask = 0; mask < 16; ++mask)
                  if (static_cast<unsigned int>(__builtin_popcount(mask)) == n)
                    {
                      unsigned int v[4], m = 0;
                      for (unsigned int k = 0; k < 4; ++k)
                        if (mask & (1u << k))
                          v[m++] = t[k];
                      sort_small(v, n);
                      Key4 key{{~0u, ~0u, ~0u, ~0u}};
                      std::copy(v, v + n, key.begin());
                      if (history->weights.find(key) == history->weights.end())
                        history->weights.emplace(key, compute_weights(v, n));
                    }
            }
      }

      /** Base triangles for the virtual tetrahedra of fragments: per node,
       *  the faces of the fragments' boundaries through it (faces of
       *  unfailed elements without an unfailed neighbour of their
       *  fragment). */
      void
      Reconstructor::collect_base_faces()
      {
        for (unsigned int e = 0; e < n_el; ++e)
          if (!failed[e])
            for (unsigned int f = 0; f < 4; ++f)
              {
                const int nb = mesh.neighbour[4 * e + f];
                if (nb >= 0 && !failed[nb] && fragment[nb] == fragment[e])
                  continue;
                std::array<unsigned int, 3> abc{
                  {mesh.tets[e][face_vertices[f][0]],
                   mesh.tets[e][face_vertices[f][1]],
                   mesh.tets[e][face_vertices[f][2]]}};
                std::sort(abc.begin(), abc.end());
                boundary_face.push_back(abc);
                boundary_face_fragment.push_back(fragment[e]);
              }
        node_face_start.assign(n_nodes + 1, 0);
        for (const auto &f : boundary_face)
          for (const auto v : f)
            ++node_face_start[v + 1];
        for (unsigned int v = 0; v < n_nodes; ++v)
          node_face_start[v + 1] += node_face_start[v];
        node_face_list.resize(node_face_start[n_nodes]);
        std::vector<unsigned int> fill(node_face_start.begin(),
                                       node_face_start.end() - 1);
        for (unsigned int i = 0; i < boundary_face.size(); ++i)
          for (const auto v : boundary_face[i])
            node_face_list[fill[v]++] = i;
      }

      /** A base triangle of fragment o for its vertices owned[0..m) on an
       *  entity: the three themselves (the paper's case 3-1), else the
       *  lowest boundary face of o through both (an edge, case 2-x) or
       *  through one of them (a single vertex). */
      Base
      Reconstructor::find_base(const unsigned int *owned,
                               const unsigned int  m,
                               const unsigned int  o) const
      {
        if (m >= 3)
          return Base{{owned[0], owned[1], owned[2]}};
        Base best = no_base, best_one = no_base;
        for (unsigned int k = 0; k < m; ++k)
          for (unsigned int i = node_face_start[owned[k]];
               i < node_face_start[owned[k] + 1];
               ++i)
            {
              const unsigned int fi = node_face_list[i];
              if (boundary_face_fragment[fi] != o)
                continue;
              const auto &f   = boundary_face[fi];
              bool        all = true;
              for (unsigned int j = 0; j < m; ++j)
                all = all && std::find(f.begin(), f.end(), owned[j]) != f.end();
              if (all && f < best)
                best = f;
              if (f < best_one)
                best_one = f;
            }
        return best != no_base ? best : best_one;
      }

      /** The point of an entity (its vertices) for owner o: the weighted
       *  point of the current positions when all its vertices are o's;
       *  otherwise the point of o's virtual tetrahedron (see the
       *  header). */
      P
      Reconstructor::point(const unsigned int *v_in,
                           const unsigned int  n,
                           const unsigned int  o)
      {
        // In a canonical vertex order, so that every element computes a
        // shared point to the same bits.
        Entity s;
        s.n = n;
        s.o = o;
        std::copy(v_in, v_in + n, s.v);
        sort_small(s.v, n);
        s.w = weights(s.v, n);
        for (unsigned int k = 0; k < n; ++k)
          if (belongs(s.v[k], o))
            s.owned[s.m++] = s.v[k];
        if (s.m == n)
          return s.combine(x);
        const P mean = s.mean_of(x);
        if (history == nullptr)
          return from_reference(s, mean);
        return tracked_point(s, mean);
      }

      /** Eqs. 12-14 from the reference configuration: the reference point
       *  carried by the owner (turned with a base triangle of a
       *  fragment). */
      P
      Reconstructor::from_reference(const Entity &s, const P &mean) const
      {
        const P p0 = s.combine(mesh.x0);
        if (options.rotate && s.o < r.n_fragments)
          {
            const auto B = find_base(s.owned, s.m, s.o);
            if (B != no_base)
              {
                const Frame F0 = frame(B, mesh.x0), Ft = frame(B, x);
                if (F0.valid && Ft.valid)
                  return from_local(Ft, to_local(F0, p0));
              }
          }
        const P mean0 = s.mean_of(mesh.x0);
        P       q;
        for (unsigned d = 0; d < 3; ++d)
          q[d] = mean[d] + p0[d] - mean0[d];
        return q;
      }

      /** The entity's vertices have moved apart by more than 'Stretch
       *  limit' times their reference distance. */
      bool
      Reconstructor::stretched(const Entity &s) const
      {
        for (unsigned int a = 0; a < s.n; ++a)
          for (unsigned int b = a + 1; b < s.n; ++b)
            {
              double l2 = 0, L2 = 0;
              for (unsigned d = 0; d < 3; ++d)
                {
                  const double dx = x[3 * s.v[a] + d] - x[3 * s.v[b] + d];
                  const double dX =
                    mesh.x0[3 * s.v[a] + d] - mesh.x0[3 * s.v[b] + d];
                  l2 += dx * dx;
                  L2 += dX * dX;
                }
              if (l2 > options.stretch_limit * options.stretch_limit * L2)
                return true;
            }
        return false;
      }

      /** A frozen differential vector carried to this frame: turned with
       *  its base triangle, or translated with the owner's vertices. */
      P
      Reconstructor::predict(const ReconstructionHistory::Frozen &z,
                             const P                             &mean) const
      {
        if (z.base != no_base)
          {
            const Frame Ft = frame(z.base, x);
            if (Ft.valid)
              return from_local(Ft, z.local);
          }
        P q;
        for (unsigned d = 0; d < 3; ++d)
          q[d] = mean[d] + z.world[d];
        return q;
      }

      /** With the history: the point frozen where the entity is first
       *  split between owners, moved with the owner from then on. */
      P
      Reconstructor::tracked_point(const Entity &s, const P &mean)
      {
        const unsigned int o        = s.o;
        const bool         rotating = options.rotate && o < r.n_fragments;
        // Owners by names that last between frames: a particle by its
        // node, a fragment by its lowest element.
        const unsigned int          stable = o >= r.n_fragments ?
                                               0x80000000u + (o - r.n_fragments) :
                                               r.fragment_root[o];
        std::array<unsigned int, 5> key{{~0u, ~0u, ~0u, ~0u, stable}};
        std::copy(s.v, s.v + s.n, key.begin());
        auto it     = history->offset.find(key);
        bool freeze = it == history->offset.end();
        P    at;
        if (freeze)
          // First split: where the point is now -- unless the entity is
          // stretched (the frame comes late in the entity's failure, or
          // the sequence starts late).  The weighted point of stretched
          // vertices would make the owner's piece a needle reaching
          // half-way to where the other owners flew; then the piece is
          // rebuilt from the reference shape (the shards-not-needles rule,
          // doc/render.md).
          at = stretched(s) ? from_reference(s, mean) : s.combine(x);
        else if (rotating && it->second.base != no_base &&
                 !(belongs(it->second.base[0], o) &&
                   belongs(it->second.base[1], o) &&
                   belongs(it->second.base[2], o)))
          {
            // The base triangle left the fragment: a new one, from where
            // the point is.
            at     = predict(it->second, mean);
            freeze = true;
          }
        if (freeze)
          {
            ReconstructionHistory::Frozen z;
            z.base  = no_base;
            z.local = {{0, 0, 0}};
            for (unsigned d = 0; d < 3; ++d)
              z.world[d] = at[d] - mean[d];
            if (rotating)
              {
                const auto B = find_base(s.owned, s.m, o);
                if (B != no_base)
                  {
                    const Frame Fs = frame(B, x);
                    if (Fs.valid)
                      {
                        z.base  = B;
                        z.local = to_local(Fs, at);
                      }
                  }
              }
            it = history->offset.insert_or_assign(key, z).first;
          }
        return predict(it->second, mean);
      }

      void
      Reconstructor::triangle(const P           &a,
                              const P           &b,
                              const P           &c,
                              const unsigned int o)
      {
        for (const P *p : {&a, &b, &c})
          for (unsigned d = 0; d < 3; ++d)
            r.position.push_back((*p)[d]);
        r.owner.push_back(o);
        r.element.push_back(current_element);
      }

      /** A quad (a, b, c, d), split along a-c. */
      void
      Reconstructor::quad(const P           &a,
                          const P           &b,
                          const P           &c,
                          const P           &d,
                          const unsigned int o)
      {
        triangle(a, b, c, o);
        triangle(a, c, d, o);
      }

      void
      Reconstructor::collect_failed_edges()
      {
        for (unsigned int e = 0; e < n_el; ++e)
          if (failed[e])
            for (unsigned int i = 0; i < 4; ++i)
              for (unsigned int j = i + 1; j < 4; ++j)
                {
                  const std::uint64_t a = mesh.tets[e][i], b = mesh.tets[e][j];
                  failed_edges.insert(std::min(a, b) << 32 | std::max(a, b));
                }
      }

      bool
      Reconstructor::edge_split(const unsigned int a,
                                const unsigned int b) const
      {
        if (failed_edges.empty())
          return false;
        const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
        return failed_edges.count(lo << 32 | hi) > 0;
      }

      /** Faces of unfailed elements on the boundary (no neighbour): the
       *  edges of failed elements among their edges carry the split
       *  points, so that the faces meet the split pieces without
       *  T-junctions -- a fan about the face point over the corners and
       *  those edge points; a face away from the failed elements stays one
       *  triangle. */
      void
      Reconstructor::boundary_faces()
      {
        for (unsigned int e = 0; e < n_el; ++e)
          if (!failed[e])
            for (unsigned int f = 0; f < 4; ++f)
              if (mesh.neighbour[4 * e + f] < 0)
                {
                  current_element           = e;
                  const auto        &t      = mesh.tets[e];
                  const auto        &fv     = face_vertices[f];
                  const unsigned int abc[3] = {t[fv[0]], t[fv[1]], t[fv[2]]};
                  const unsigned int o      = fragment[e];
                  bool               split[3];
                  unsigned int       n_split = 0;
                  for (unsigned int k = 0; k < 3; ++k)
                    n_split += split[k] = edge_split(abc[k], abc[(k + 1) % 3]);
                  if (n_split == 0)
                    {
                      triangle(point(&abc[0], 1, o),
                               point(&abc[1], 1, o),
                               point(&abc[2], 1, o),
                               o);
                      continue;
                    }
                  P            ring[6];
                  unsigned int n_ring = 0;
                  for (unsigned int k = 0; k < 3; ++k)
                    {
                      ring[n_ring++] = point(&abc[k], 1, o);
                      if (split[k])
                        {
                          const unsigned int ab[2] = {abc[k], abc[(k + 1) % 3]};
                          ring[n_ring++]           = point(ab, 2, o);
                        }
                    }
                  const P cf = point(abc, 3, o);
                  for (unsigned int k = 0; k < n_ring; ++k)
                    triangle(cf, ring[k], ring[(k + 1) % n_ring], o);
                }
      }

      /** Faces between an unfailed element and a failed one: the failed
       *  side's corner of a vertex owned by another fragment (pieces that
       *  touch at a node or an edge) leaves that vertex's sub-quad open on
       *  the unfailed side. */
      void
      Reconstructor::interface_faces()
      {
        for (unsigned int e = 0; e < n_el; ++e)
          if (!failed[e])
            for (unsigned int f = 0; f < 4; ++f)
              {
                const int nb = mesh.neighbour[4 * e + f];
                if (nb < 0 || !failed[nb])
                  continue;
                current_element           = e;
                const auto        &t      = mesh.tets[e];
                const auto        &fv     = face_vertices[f];
                const unsigned int o      = fragment[e];
                const unsigned int abc[3] = {t[fv[0]], t[fv[1]], t[fv[2]]};
                for (unsigned int k = 0; k < 3; ++k)
                  if (owner[abc[k]] != o)
                    {
                      const unsigned int ab[2] = {abc[k], abc[(k + 1) % 3]},
                                         ac[2] = {abc[k], abc[(k + 2) % 3]};
                      quad(point(&abc[k], 1, o),
                           point(ab, 2, o),
                           point(abc, 3, o),
                           point(ac, 2, o),
                           o);
                    }
              }
      }

      /** The corner regions of every failed element (1-1-1-1 split),
       *  each given to its vertex's owner. */
      void
      Reconstructor::split_elements()
      {
        for (unsigned int e = 0; e < n_el; ++e)
          {
            if (!failed[e])
              continue;
            current_element = e;
            const auto &t   = mesh.tets[e];
            for (unsigned int a = 0; a < 4; ++a)
              {
                const unsigned int o = owner[t[a]];
                if (skip != nullptr && o >= r.n_fragments && (*skip)[t[a]])
                  continue;
                corner_region(e, a, o);
              }
          }
      }

      /** The corner region of vertex a of element e for owner o: on each
       *  of its three faces a quad (a, mid-edge, face point, mid-edge) when
       *  the face is on the outer boundary or the neighbour's corner is
       *  another owner's (never: same vertex, same owner); and towards each
       *  other vertex b of another owner an interface quad. */
      void
      Reconstructor::corner_region(const unsigned int e,
                                   const unsigned int a,
                                   const unsigned int o)
      {
        const auto &t  = mesh.tets[e];
        const P     xa = point(&t[a], 1, o);
        const P     ct = point(t.data(), 4, o);
        for (unsigned int f = 0; f < 4; ++f)
          {
            if (f == a)
              continue;
            // Face f holds a; its vertices in outward order.
            const auto  &fv = face_vertices[f];
            unsigned int k  = 0;
            while (fv[k] != a)
              ++k;
            const unsigned int b = fv[(k + 1) % 3], c = fv[(k + 2) % 3];
            const unsigned int ab[2] = {t[a], t[b]}, ac[2] = {t[a], t[c]};
            const unsigned int abc[3] = {t[fv[0]], t[fv[1]], t[fv[2]]};
            const P            mab = point(ab, 2, o), mac = point(ac, 2, o);
            const P            cf = point(abc, 3, o);
            const int          nb = mesh.neighbour[4 * e + f];
            if (nb < 0 || (!failed[nb] && unsigned(fragment[nb]) != o))
              quad(xa, mab, cf, mac, o);
            // The interface with vertex b across edge ab (once per edge:
            // from this face, the face where b follows a).
            if (owner[t[b]] != o)
              {
                // Faces of edge ab: f (a, b, c outward) and the face
                // without c; the interface quad (mab, cf, ct, cf2) oriented
                // from a's region towards b.
                const auto &gv = face_vertices[c]; // the face without vertex c
                const unsigned int abd[3] = {t[gv[0]], t[gv[1]], t[gv[2]]};
                const P            cg     = point(abd, 3, o);
                quad(mab, cg, ct, cf, o);
              }
          }
      }
    } // namespace

    Reconstruction
    reconstruct(const RenderMesh                &mesh,
                const std::vector<double>       &x,
                const std::vector<std::uint8_t> &failed,
                const std::vector<std::uint8_t> &particle,
                ReconstructionHistory           *history,
                const std::vector<double>       *damage,
                const ReconstructionOptions     &options,
                const std::vector<std::uint8_t> *skip)
    {
      return Reconstructor(
               mesh, x, failed, particle, history, damage, options, skip)
        .run();
    }

    double
    enclosed_volume(const Reconstruction &r, const unsigned int owner)
    {
      double v = 0;
      for (std::size_t t = 0; t < r.owner.size(); ++t)
        if (r.owner[t] == owner)
          {
            const double *p = &r.position[9 * t];
            v += (p[0] * (p[4] * p[8] - p[5] * p[7]) -
                  p[1] * (p[3] * p[8] - p[5] * p[6]) +
                  p[2] * (p[3] * p[7] - p[4] * p[6])) /
                 6;
          }
      return v;
    }

    bool
    is_closed(const Reconstruction &r, const unsigned int owner)
    {
      // Vertices identified by their coordinates (exact: shared points are
      // computed by the same formula).
      std::map<std::array<double, 3>, unsigned int> id;
      auto                                          key = [&](const double *p) {
        const std::array<double, 3> k{{p[0], p[1], p[2]}};
        auto                        it = id.find(k);
        if (it == id.end())
          it = id.emplace(k, id.size()).first;
        return it->second;
      };
      std::map<std::pair<unsigned int, unsigned int>, int> edges;
      for (std::size_t t = 0; t < r.owner.size(); ++t)
        if (r.owner[t] == owner)
          {
            const unsigned int v[3] = {key(&r.position[9 * t]),
                                       key(&r.position[9 * t + 3]),
                                       key(&r.position[9 * t + 6])};
            for (unsigned int k = 0; k < 3; ++k)
              {
                const unsigned int a = v[k], b = v[(k + 1) % 3];
                if (a == b)
                  return false;
                edges[{std::min(a, b), std::max(a, b)}] += a < b ? 1 : -1;
              }
          }
      // Watertight and consistently oriented: every edge is crossed as
      // often in one direction as in the other (an edge where two pieces
      // of one owner touch is used four times).
      for (const auto &[e, c] : edges)
        if (c != 0)
          return false;
      return !edges.empty();
    }
  } // namespace Render
} // namespace shatter
