#include "reconstruction.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

namespace shatter
{
  namespace Render
  {
    namespace
    {
      constexpr unsigned int face_vertices[4][3] = {{1, 2, 3},
                                                     {0, 3, 2},
                                                     {0, 1, 3},
                                                     {0, 2, 1}};
      using P = std::array<double, 3>;

      unsigned int
      find(std::vector<unsigned int> &parent, unsigned int i)
      {
        while (parent[i] != i)
          i = parent[i] = parent[parent[i]];
        return i;
      }
    } // namespace

    Reconstruction
    reconstruct(const RenderMesh &               mesh,
                const std::vector<double> &      x,
                const std::vector<std::uint8_t> &failed,
                const std::vector<std::uint8_t> &particle,
                ReconstructionHistory *          history)
    {
      const unsigned int n_el = mesh.tets.size(), n_nodes = mesh.x0.size() / 3;
      if (x.size() != mesh.x0.size() || failed.size() != n_el || particle.size() != n_nodes)
        throw std::runtime_error("reconstruct: the frame does not match the mesh");

      // Fragments: unfailed elements joined through shared faces.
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
      Reconstruction r;
      std::vector<int>          fragment(n_el, -1);
      std::vector<unsigned int> fragment_root;
      {
        std::vector<int> id(n_el, -1);
        for (unsigned int e = 0; e < n_el; ++e)
          if (!failed[e])
            {
              const unsigned int root = find(parent, e);
              if (id[root] < 0)
                {
                  id[root] = r.n_fragments++;
                  r.fragment_body.push_back(mesh.element_body[e]);
                  // Its lowest element (the union-find root): a name that
                  // lasts while the fragment does, for the history.
                  fragment_root.push_back(root);
                }
              fragment[e] = id[root];
            }
      }
      // Owner of every node: its particle, or the fragment of its lowest
      // unfailed element.
      const unsigned int none = ~0u;
      std::vector<unsigned int> owner(n_nodes, none);
      for (unsigned int e = 0; e < n_el; ++e)
        if (!failed[e])
          for (const auto v : mesh.tets[e])
            if (owner[v] == none)
              owner[v] = fragment[e];
      for (unsigned int v = 0; v < n_nodes; ++v)
        if (particle[v] || owner[v] == none)
          owner[v] = r.n_fragments + v;

      // The fragments each node belongs to (usually one; more where pieces
      // touch only at a node or an edge).
      std::vector<std::vector<unsigned int>> node_fragments(n_nodes);
      for (unsigned int e = 0; e < n_el; ++e)
        if (!failed[e])
          for (const auto v : mesh.tets[e])
            {
              auto &l = node_fragments[v];
              if (std::find(l.begin(), l.end(), unsigned(fragment[e])) == l.end())
                l.push_back(fragment[e]);
            }
      auto belongs = [&](const unsigned int v, const unsigned int o) {
        if (o >= r.n_fragments)
          return o == r.n_fragments + v;
        const auto &l = node_fragments[v];
        return std::find(l.begin(), l.end(), o) != l.end();
      };
      auto cur = [&](const unsigned int v) { return P{{x[3 * v], x[3 * v + 1], x[3 * v + 2]}}; };
      auto ref = [&](const unsigned int v) {
        return P{{mesh.x0[3 * v], mesh.x0[3 * v + 1], mesh.x0[3 * v + 2]}};
      };
      // The point of an entity (its vertices) for owner o: the reference
      // centroid moved with the mean displacement of o's vertices on it
      // (the current centroid when they are all o's).
      auto point = [&](const unsigned int *v_in, const unsigned int n, const unsigned int o) {
        // In a canonical vertex order, so that every element computes a
        // shared point to the same bits.
        unsigned int v[4];
        std::copy(v_in, v_in + n, v);
        std::sort(v, v + n);
        P            c{{0, 0, 0}}, u{{0, 0, 0}}, mean{{0, 0, 0}};
        unsigned int m = 0;
        for (unsigned int k = 0; k < n; ++k)
          {
            const P r0 = ref(v[k]);
            for (unsigned d = 0; d < 3; ++d)
              c[d] += r0[d] / n;
            if (belongs(v[k], o))
              {
                const P xc = cur(v[k]);
                for (unsigned d = 0; d < 3; ++d)
                  {
                    u[d] += xc[d] - r0[d];
                    mean[d] += xc[d];
                  }
                ++m;
              }
          }
        for (unsigned d = 0; d < 3; ++d)
          {
            u[d] /= m;
            mean[d] /= m;
          }
        if (m == n)
          {
            // All the owner's: the current centroid.
            P cc{{0, 0, 0}};
            for (unsigned int k = 0; k < n; ++k)
              {
                const P xc = cur(v[k]);
                for (unsigned d = 0; d < 3; ++d)
                  cc[d] += xc[d] / n;
              }
            return cc;
          }
        if (history == nullptr)
          {
            for (unsigned d = 0; d < 3; ++d)
              c[d] += u[d];
            return c;
          }
        // Owners by names that last between frames: a particle by its
        // node, a fragment by its lowest element.
        const unsigned int stable =
          o >= r.n_fragments ? 0x80000000u + (o - r.n_fragments) : fragment_root[o];
        std::array<unsigned int, 5> key{{~0u, ~0u, ~0u, ~0u, stable}};
        std::copy(v, v + n, key.begin());
        auto it = history->offset.find(key);
        if (it == history->offset.end())
          {
            // First split: where the point is now (the current centroid),
            // relative to the owner's vertices on the entity.
            P cc{{0, 0, 0}};
            for (unsigned int k = 0; k < n; ++k)
              {
                const P xc = cur(v[k]);
                for (unsigned d = 0; d < 3; ++d)
                  cc[d] += xc[d] / n;
              }
            P off;
            for (unsigned d = 0; d < 3; ++d)
              off[d] = cc[d] - mean[d];
            it = history->offset.emplace(key, off).first;
          }
        P q;
        for (unsigned d = 0; d < 3; ++d)
          q[d] = mean[d] + it->second[d];
        return q;
      };
      unsigned int current_element = 0;
      auto triangle = [&](const P &a, const P &b, const P &c, const unsigned int o) {
        for (const P *p : {&a, &b, &c})
          for (unsigned d = 0; d < 3; ++d)
            r.position.push_back((*p)[d]);
        r.owner.push_back(o);
        r.element.push_back(current_element);
      };
      // A quad (a, b, c, d), split along a-c.
      auto quad = [&](const P &a, const P &b, const P &c, const P &d, const unsigned int o) {
        triangle(a, b, c, o);
        triangle(a, c, d, o);
      };

      // Faces of unfailed elements on the boundary (no neighbour), in the
      // split's subdivision (three quads about the mid-edges and the face
      // point), so that they meet the split pieces without T-junctions.
      for (unsigned int e = 0; e < n_el; ++e)
        if (!failed[e])
          for (unsigned int f = 0; f < 4; ++f)
            if (mesh.neighbour[4 * e + f] < 0)
              {
                current_element = e;
                const auto &       t      = mesh.tets[e];
                const auto &       fv     = face_vertices[f];
                const unsigned int abc[3] = {t[fv[0]], t[fv[1]], t[fv[2]]};
                const unsigned int o      = fragment[e];
                const P            cf     = point(abc, 3, o);
                for (unsigned int k = 0; k < 3; ++k)
                  {
                    const unsigned int ab[2] = {abc[k], abc[(k + 1) % 3]},
                                       ac[2] = {abc[k], abc[(k + 2) % 3]};
                    quad(point(&abc[k], 1, o), point(ab, 2, o), cf, point(ac, 2, o), o);
                  }
              }
      // Faces between an unfailed element and a failed one: the failed
      // side's corner of a vertex owned by another fragment (pieces that
      // touch at a node or an edge) leaves that vertex's sub-quad open on
      // the unfailed side.
      for (unsigned int e = 0; e < n_el; ++e)
        if (!failed[e])
          for (unsigned int f = 0; f < 4; ++f)
            {
              const int nb = mesh.neighbour[4 * e + f];
              if (nb < 0 || !failed[nb])
                continue;
              current_element = e;
              const auto &       t  = mesh.tets[e];
              const auto &       fv = face_vertices[f];
              const unsigned int o  = fragment[e];
              const unsigned int abc[3] = {t[fv[0]], t[fv[1]], t[fv[2]]};
              for (unsigned int k = 0; k < 3; ++k)
                if (owner[abc[k]] != o)
                  {
                    const unsigned int ab[2] = {abc[k], abc[(k + 1) % 3]},
                                       ac[2] = {abc[k], abc[(k + 2) % 3]};
                    quad(point(&abc[k], 1, o), point(ab, 2, o), point(abc, 3, o),
                         point(ac, 2, o), o);
                  }
            }
      const std::size_t unsplit = r.owner.size();
      for (unsigned int e = 0; e < n_el; ++e)
        {
          if (!failed[e])
            continue;
          current_element = e;
          const auto &t = mesh.tets[e];
          for (unsigned int a = 0; a < 4; ++a)
            {
              const unsigned int o = owner[t[a]];
              const P            xa = point(&t[a], 1, o);
              const P            ct = point(t.data(), 4, o);
              // The corner region of vertex a: on each of its three faces a
              // quad (a, mid-edge, face point, mid-edge) when the face is on
              // the outer boundary or the neighbour's corner is another
              // owner's (never: same vertex, same owner); and towards each
              // other vertex b of another owner an interface quad.
              for (unsigned int f = 0; f < 4; ++f)
                {
                  if (f == a)
                    continue;
                  // Face f holds a; its vertices in outward order.
                  const auto &fv = face_vertices[f];
                  unsigned int k = 0;
                  while (fv[k] != a)
                    ++k;
                  const unsigned int b = fv[(k + 1) % 3], c = fv[(k + 2) % 3];
                  const unsigned int ab[2] = {t[a], t[b]}, ac[2] = {t[a], t[c]};
                  const unsigned int abc[3] = {t[fv[0]], t[fv[1]], t[fv[2]]};
                  const P            mab = point(ab, 2, o), mac = point(ac, 2, o);
                  const P            cf  = point(abc, 3, o);
                  const int          nb  = mesh.neighbour[4 * e + f];
                  if (nb < 0 || (!failed[nb] && unsigned(fragment[nb]) != o))
                    quad(xa, mab, cf, mac, o);
                  // The interface with vertex b across edge ab (once per
                  // edge: from this face, the face where b follows a).
                  if (owner[t[b]] != o)
                    {
                      // Faces of edge ab: f (a, b, c outward) and the face
                      // without c; the interface quad (mab, cf, ct, cf2)
                      // oriented from a's region towards b.
                      const unsigned int g = c; // the face without vertex c
                      const auto &       gv = face_vertices[g];
                      const unsigned int abd[3] = {t[gv[0]], t[gv[1]], t[gv[2]]};
                      const P            cg = point(abd, 3, o);
                      quad(mab, cg, ct, cf, o);
                    }
                }
            }
        }
      r.n_split_triangles = r.owner.size() - unsplit;
      return r;
    }

    double
    enclosed_volume(const Reconstruction &r, const unsigned int owner)
    {
      double v = 0;
      for (std::size_t t = 0; t < r.owner.size(); ++t)
        if (r.owner[t] == owner)
          {
            const double *p = &r.position[9 * t];
            v += (p[0] * (p[4] * p[8] - p[5] * p[7]) - p[1] * (p[3] * p[8] - p[5] * p[6]) +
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
      auto key = [&](const double *p) {
        const std::array<double, 3> k{{p[0], p[1], p[2]}};
        auto it = id.find(k);
        if (it == id.end())
          it = id.emplace(k, id.size()).first;
        return it->second;
      };
      std::map<std::pair<unsigned int, unsigned int>, int> edges;
      for (std::size_t t = 0; t < r.owner.size(); ++t)
        if (r.owner[t] == owner)
          {
            const unsigned int v[3] = {key(&r.position[9 * t]), key(&r.position[9 * t + 3]),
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
