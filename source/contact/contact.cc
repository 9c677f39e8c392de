#include <deal.II/base/parallel.h>

#include <shatter/base/parallel.h>
#include <shatter/contact/contact.h>
#include <shatter/state/contact_interfaces.h>
#include <shatter/state/setup.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

using namespace dealii;

namespace shatter
{
  namespace Contact
  {
    namespace
    {
      /**
       * The penetration the penalty acts on, g_eff = g - g0 <= 0, with an
       * offset g0 <= 0 (LS-DYNA's IGNORE, generalised): in one step a
       * contact's penetration may grow by at most twice the approach of
       * its surfaces (|v_n| dt); a deeper jump -- a segment exposed by
       * erosion behind a node, the node switching to a deeper segment,
       * bodies placed interpenetrating -- moves into the offset, so the
       * penalty stores no energy it was not given.  The offset follows the
       * node out (g0 = max(g0, g)), so the force never pulls, and is
       * forgotten when the contact opens.  @p g_last: this contact's g_eff
       * of the last step (0 when it was open).  @p vn: the relative normal
       * velocity (negative approaching).
       */
      inline double
      penetration_with_offset(const double g,
                              double      &g0,
                              double      &g_last,
                              const double vn,
                              const double dt)
      {
        if (g >= 0)
          {
            if (g0 != 0 || g_last != 0) // no write when already clear
              g0 = g_last = 0;
            return g;
          }
        g0                   = std::max(g0, g);
        double       g_eff   = g - g0;
        const double deepest = g_last - 2 * std::max(-vn, 0.) * dt - 1e-12;
        if (g_eff < deepest)
          {
            g0    = g - deepest;
            g_eff = deepest;
          }
        g_last = g_eff;
        return g_eff;
      }

      inline void
      sub(const double *a, const double *b, double *r)
      {
        r[0] = a[0] - b[0];
        r[1] = a[1] - b[1];
        r[2] = a[2] - b[2];
      }
      inline double
      dot(const double *a, const double *b)
      {
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
      }
      inline void
      cross(const double *a, const double *b, double *r)
      {
        r[0] = a[1] * b[2] - a[2] * b[1];
        r[1] = a[2] * b[0] - a[0] * b[2];
        r[2] = a[0] * b[1] - a[1] * b[0];
      }

      using State::face_vertices; // (shatter/state/state.h)


      /**
       * Coulomb friction with an elastic stick predictor: update the
       * tangential force @p ft (in place) for the normal force @p fn, the
       * unit normal @p n, the tangential stiffness @p kt and the relative
       * velocity @p v over @p dt; returns the dissipation.
       */
      inline double
      coulomb(double       *ft,
              double       *applied,
              const double  fn,
              const double *n,
              const double  kt,
              const double  ct,
              const double  mu,
              const double *v,
              const double  dt)
      {
        if (mu <= 0 || fn <= 0)
          {
            ft[0] = ft[1] = ft[2] = applied[0] = applied[1] = applied[2] = 0;
            return 0;
          }
        const double vn = dot(v, n), fn_old = dot(ft, n);
        double       trial[3], vt[3];
        for (unsigned int d = 0; d < 3; ++d)
          {
            vt[d]    = v[d] - vn * n[d];
            trial[d] = (ft[d] - fn_old * n[d]) - kt * dt * vt[d];
          }
        // Stick: the elastic spring plus a viscous part (damps the
        // stick-slip chatter of bodies at rest, with the normal damping).
        double total[3];
        for (unsigned int d = 0; d < 3; ++d)
          total[d] = trial[d] - ct * vt[d];
        const double t     = std::sqrt(dot(total, total));
        const double limit = mu * fn;
        if (t <= limit)
          {
            for (unsigned int d = 0; d < 3; ++d)
              {
                ft[d]      = trial[d];
                applied[d] = total[d];
              }
            return 0;
          }
        const double te = std::sqrt(dot(trial, trial));
        for (unsigned int d = 0; d < 3; ++d)
          {
            applied[d] = total[d] * (limit / t);
            ft[d]      = applied[d];
          }
        return kt > 0 ? limit * std::max(te - limit, 0.) / kt : 0;
      }

      /**
       * The penalty force of one contact (a slave on a plane or a mesh
       * pair): the normal force -k g (k: @p k, g < 0 the penetration along
       * the unit normal @p n), less the normal damping 2 zeta sqrt(k m)
       * (v_r . n) and never pulling, plus Coulomb friction with the
       * tangential stiffness k_t = ratio k and its damping 2 zeta sqrt(k_t
       * m).  @p sqrt_km(k) gives sqrt(k m) for the contact's mass.  Writes
       * the force on the slave into @p f; returns the frictional
       * dissipation.
       */
      template <class SqrtKM>
      inline double
      penalty_force(const ContactParameters &params,
                    const double             k,
                    const double             g,
                    const double            *n,
                    const double            *vr,
                    double                  *ft,
                    const double             mu,
                    const double             dt,
                    const SqrtKM            &sqrt_km,
                    double                  *f)
      {
        double fn = -k * g;
        if (params.damping > 0)
          fn = std::max(0., fn - 2 * params.damping * sqrt_km(k) * dot(vr, n));
        double       fa[3];
        const double kt       = params.tangential_ratio * k;
        const double friction = coulomb(
          ft, fa, fn, n, kt, 2 * params.damping * sqrt_km(kt), mu, vr, dt);
        for (unsigned int c = 0; c < 3; ++c)
          f[c] = fn * n[c] + fa[c];
        return friction;
      }

    } // namespace

    ContactSolver::ContactSolver(
      const ContactParameters                 &params,
      const std::vector<RigidPlaneParameters> &planes,
      const State::State                      &state,
      const std::vector<double>               &bulk_modulus)
      : params(params)
      , planes(planes)
    {
      const auto &nodes = state.nodes;
      const auto &el    = state.elements;
      node_bulk.assign(nodes.n, 0);
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          node_bulk[i] = bulk_modulus[nodes.body[i]];
          n_bodies     = std::max(n_bodies, nodes.body[i] + 1);
        }

      face_neighbour = State::face_neighbours(el);

      normal.assign(3 * nodes.n, 0);
      if (params.mesh_contact)
        friction_mesh.assign(3 * nodes.n, 0);
      friction_plane.assign(3 * nodes.n * planes.size(), 0);
      offset_mesh.assign(nodes.n, 0);
      offset_plane.assign(nodes.n * planes.size(), 0);
      last_mesh.assign(nodes.n, 0);
      last_plane.assign(nodes.n * planes.size(), 0);
      stiffness_mesh.assign(nodes.n, 0);
      update_surfaces(state);
    }

    void
    ContactSolver::update_surfaces(const State::State &state)
    {
      const auto &nodes       = state.nodes;
      const auto &el          = state.elements;
      const bool  have_failed = !el.failed.empty();
      auto        active      = [&](const int e) {
        return !have_failed || el.failed[e] == 0;
      };

      // What the last search found, for an incremental update below.
      const bool incremental = params.mesh_contact && !search_needed &&
                               !segments.empty() && !candidates.empty();
      std::vector<unsigned int> old_keys, old_slaves, old_offset,
        old_candidates;
      if (incremental)
        {
          old_keys.reserve(segments.size());
          for (const auto &sg : segments)
            old_keys.push_back(4 * sg.element + sg.face);
          old_slaves.swap(slaves);
          old_offset.swap(candidate_offset);
          old_candidates.swap(candidates);
        }

      segments.clear();
      std::vector<double>       area(nodes.n, 0);
      std::vector<unsigned int> n_active(nodes.n, 0);
      for (unsigned int e = 0; e < el.n; ++e)
        {
          if (!active(e))
            continue;
          for (const auto i : el.nodes[e])
            ++n_active[i];
          for (unsigned int f = 0; f < 4; ++f)
            {
              const int nb = face_neighbour[4 * e + f];
              if (nb >= 0 && active(nb))
                continue;
              Segment s;
              for (unsigned int j = 0; j < 3; ++j)
                s.nodes[j] = el.nodes[e][face_vertices[f][j]];
              // Orient outwards (away from the opposite vertex), in the
              // reference configuration.
              const double *x0 = nodes.x0.data();
              double        a[3], b[3], c[3], nrm[3];
              sub(x0 + 3 * s.nodes[1], x0 + 3 * s.nodes[0], a);
              sub(x0 + 3 * s.nodes[2], x0 + 3 * s.nodes[0], b);
              sub(x0 + 3 * el.nodes[e][f], x0 + 3 * s.nodes[0], c);
              cross(a, b, nrm);
              if (dot(nrm, c) > 0)
                std::swap(s.nodes[1], s.nodes[2]);
              const double A = 0.5 * std::sqrt(dot(nrm, nrm));
              const double V = el.volume0[e];
              s.element      = e;
              s.face         = f;
              s.body         = el.body[e];
              s.height       = 3 * V / A;
              s.stiffness =
                params.penalty_scale * node_bulk[s.nodes[0]] * A * A / V;
              for (const auto i : s.nodes)
                area[i] += A / 3;
              segments.push_back(s);
            }
        }

      // Slaves: the vertices of the segments and the particles (nodes all
      // of whose elements have failed), in node order.
      slaves.clear();
      slave_particle.clear();
      slave_stiffness.clear();
      h_min        = std::numeric_limits<double>::max();
      double edges = 0;
      for (const auto &s : segments)
        {
          h_min = std::min(h_min, s.height);
          for (unsigned int j = 0; j < 3; ++j)
            {
              double d[3];
              sub(&nodes.x0[3 * s.nodes[j]],
                  &nodes.x0[3 * s.nodes[(j + 1) % 3]],
                  d);
              edges += std::sqrt(dot(d, d));
            }
        }
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          const bool particle = n_active[i] == 0 && nodes.lumped_volume[i] > 0;
          if (area[i] == 0 && !particle)
            continue;
          double A = area[i], V = nodes.lumped_volume[i];
          if (particle)
            {
              // The sphere of the particle's volume.
              const double r = std::cbrt(3 * V / (4 * M_PI));
              A              = M_PI * r * r;
              h_min          = std::min(h_min, 2 * r);
              edges += 6 * r;
            }
          slaves.push_back(i);
          slave_particle.push_back(particle);
          slave_stiffness.push_back(params.penalty_scale * node_bulk[i] * A *
                                    A / V);
        }
      if (h_min == std::numeric_limits<double>::max())
        h_min = 0;
      // The segments of each slave (for its normal).
      {
        std::vector<unsigned int> slave_of(nodes.n,
                                           numbers::invalid_unsigned_int);
        for (unsigned int k = 0; k < slaves.size(); ++k)
          slave_of[slaves[k]] = k;
        slave_segment_offset.assign(slaves.size() + 1, 0);
        for (const auto &sg : segments)
          for (const auto i : sg.nodes)
            ++slave_segment_offset[slave_of[i] + 1];
        for (unsigned int k = 0; k < slaves.size(); ++k)
          slave_segment_offset[k + 1] += slave_segment_offset[k];
        slave_segments.resize(slave_segment_offset.back());
        std::vector<unsigned int> pos(slave_segment_offset.begin(),
                                      slave_segment_offset.end() - 1);
        for (unsigned int q = 0; q < segments.size(); ++q)
          for (const auto i : segments[q].nodes)
            slave_segments[pos[slave_of[i]]++] = q;
      }
      const double mean_edge =
        segments.empty() ? h_min : edges / (3. * segments.size());
      skin.length   = params.skin * mean_edge;
      search_needed = true;
      if (incremental)
        update_candidates(
          state, old_keys, old_slaves, old_offset, old_candidates);
    }

    void
    ContactSolver::update_segment_geometry(const unsigned int q,
                                           const double      *x)
    {
      const auto &sn = segments[q].nodes;
      double      a[3], c[3], n[3];
      sub(x + 3 * sn[1], x + 3 * sn[0], a);
      sub(x + 3 * sn[2], x + 3 * sn[0], c);
      cross(a, c, n);
      const double a2 = std::sqrt(dot(n, n));
      double      *g  = &segment_geometry[4 * q];
      for (unsigned int d = 0; d < 3; ++d)
        g[d] = a2 > 0 ? n[d] / a2 : 0;
      g[3] = a2;
    }

    void
    ContactSolver::update_slave_normal(const unsigned int k)
    {
      double *n = &normal[3 * slaves[k]];
      n[0] = n[1] = n[2] = 0;
      for (unsigned int q = slave_segment_offset[k];
           q < slave_segment_offset[k + 1];
           ++q)
        {
          const double *g = &segment_geometry[4 * slave_segments[q]];
          for (unsigned int d = 0; d < 3; ++d)
            n[d] += g[3] * g[d];
        }
      const double l = std::sqrt(dot(n, n));
      if (l > 0)
        for (unsigned int d = 0; d < 3; ++d)
          n[d] /= l;
    }

    bool
    ContactSolver::is_candidate(const State::State &state,
                                const unsigned int  k,
                                const unsigned int  s) const
    {
      const double      *x   = state.nodes.x.data();
      const unsigned int i   = slaves[k];
      const double      *xi  = x + 3 * i;
      const Segment     &seg = segments[s];
      const double       m   = 0.6 * seg.height + skin.length;
      for (unsigned int d = 0; d < 3; ++d)
        {
          const double a = x[3 * seg.nodes[0] + d], b = x[3 * seg.nodes[1] + d],
                       c = x[3 * seg.nodes[2] + d];
          if (xi[d] < std::min({a, b, c}) - m ||
              xi[d] > std::max({a, b, c}) + m)
            return false;
        }
      if (!params.self_contact && seg.body == state.nodes.body[i])
        return false;
      const auto &en = state.elements.nodes[seg.element];
      if (en[0] == i || en[1] == i || en[2] == i || en[3] == i)
        return false;
      const double *gs = &segment_geometry[4 * s];
      const double *ni = &normal[3 * i];
      if (dot(ni, gs) > 0.5)
        return false;
      double ap[3];
      sub(xi, x + 3 * seg.nodes[0], ap);
      const double g = dot(ap, gs);
      return !(g > skin.length || g < -(0.6 * seg.height + skin.length));
    }

    void
    ContactSolver::update_candidates(
      const State::State              &state,
      const std::vector<unsigned int> &old_keys,
      const std::vector<unsigned int> &old_slaves,
      const std::vector<unsigned int> &old_offset,
      const std::vector<unsigned int> &old_candidates)
    {
      // Erosion changed a few segments: keep the last search's candidates
      // of the segments that remain, and test only the new segments
      // against every slave and the new slaves against every segment --
      // unless that is more work than a full search.
      const auto        &el   = state.elements;
      const unsigned int nseg = segments.size(), ns = slaves.size();
      face_segment.resize(4 * el.n, -1);
      for (unsigned int q = 0; q < nseg; ++q)
        face_segment[4 * segments[q].element + segments[q].face] = q;
      std::vector<std::uint8_t> is_old(nseg, 0);
      std::vector<int>          old_to_new(old_keys.size(), -1);
      for (unsigned int c = 0; c < old_keys.size(); ++c)
        if ((old_to_new[c] = face_segment[old_keys[c]]) >= 0)
          is_old[old_to_new[c]] = 1;
      std::vector<unsigned int> new_segments, new_slaves;
      for (unsigned int q = 0; q < nseg; ++q)
        if (!is_old[q])
          new_segments.push_back(q);
      std::vector<int> old_slave_of(state.nodes.n, -1);
      for (unsigned int k = 0; k < old_slaves.size(); ++k)
        old_slave_of[old_slaves[k]] = k;
      for (unsigned int k = 0; k < ns; ++k)
        if (old_slave_of[slaves[k]] < 0)
          new_slaves.push_back(k);
      const double work =
        double(new_segments.size()) * ns + double(new_slaves.size()) * nseg;
      if (work > 8. * (ns + nseg) * 16)
        {
          for (const auto &sg : segments)
            face_segment[4 * sg.element + sg.face] = -1;
          return; // search_needed stays true: a full search
        }

      // Current geometry: the segments' normals and the slaves' normals.
      const double *x = state.nodes.x.data();
      segment_geometry.resize(4 * nseg);
      for (unsigned int q = 0; q < nseg; ++q)
        update_segment_geometry(q, x);
      for (unsigned int k = 0; k < ns; ++k)
        update_slave_normal(k);

      std::vector<std::pair<unsigned int, unsigned int>> pairs;
      pairs.reserve(old_candidates.size() + 64);
      for (unsigned int k = 0; k < ns; ++k)
        {
          const int ko = old_slave_of[slaves[k]];
          if (ko >= 0)
            for (unsigned int c = old_offset[ko]; c < old_offset[ko + 1]; ++c)
              {
                const int q = old_to_new[old_candidates[c]];
                if (q >= 0)
                  pairs.emplace_back(k, q);
              }
          for (const auto q : new_segments)
            if (is_candidate(state, k, q))
              pairs.emplace_back(k, q);
        }
      for (const auto k : new_slaves)
        for (unsigned int q = 0; q < nseg; ++q)
          if (is_old[q] && is_candidate(state, k, q))
            pairs.emplace_back(k, q);
      std::sort(pairs.begin(), pairs.end());
      pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
      candidate_offset.assign(ns + 1, 0);
      candidates.resize(pairs.size());
      for (std::size_t c = 0; c < pairs.size(); ++c)
        {
          ++candidate_offset[pairs[c].first + 1];
          candidates[c] = pairs[c].second;
        }
      for (unsigned int k = 0; k < ns; ++k)
        candidate_offset[k + 1] += candidate_offset[k];
      for (const auto &sg : segments)
        face_segment[4 * sg.element + sg.face] = -1;
      collect_needed();
      search_needed = false;
      ++incremental_updates;
    }

    void
    ContactSolver::collect_needed()
    {
      // What the steps until the next search need: the normals of the
      // slaves with candidates, the geometry of their segments.
      const unsigned int nseg = segments.size();
      normal_slaves.clear();
      std::vector<std::uint8_t> needed(nseg, 0);
      for (unsigned int k = 0; k < slaves.size(); ++k)
        if (candidate_offset[k + 1] > candidate_offset[k])
          {
            normal_slaves.push_back(k);
            for (unsigned int q = slave_segment_offset[k];
                 q < slave_segment_offset[k + 1];
                 ++q)
              needed[slave_segments[q]] = 1;
            for (unsigned int q = candidate_offset[k];
                 q < candidate_offset[k + 1];
                 ++q)
              needed[candidates[q]] = 1;
          }
      geometry_segments.clear();
      for (unsigned int q = 0; q < nseg; ++q)
        if (needed[q])
          geometry_segments.push_back(q);
    }

    void
    ContactSolver::search(const State::State &state)
    {
      const auto start = std::chrono::steady_clock::now();
      struct Stop
      {
        std::chrono::steady_clock::time_point start;
        double                               &seconds;
        ~Stop()
        {
          seconds += std::chrono::duration<double>(
                       std::chrono::steady_clock::now() - start)
                       .count();
        }
      } stop{start, search_time};
      ++searches;
      travel                = 0;
      search_needed         = false;
      const double      *x  = state.nodes.x.data();
      const auto        &el = state.elements;
      const unsigned int ns = slaves.size();
      candidate_offset.assign(ns + 1, 0);
      candidates.clear();
      if (!params.mesh_contact || segments.empty())
        return;

      // Inflated boxes of the segments: penetration up to 0.6 h behind,
      // and the skin all round.
      const unsigned int  nseg = segments.size();
      std::vector<double> box(6 * nseg);
      std::vector<double> extent(nseg);
      for (unsigned int s = 0; s < nseg; ++s)
        {
          double      *b = &box[6 * s];
          const double m = 0.6 * segments[s].height + skin.length;
          for (unsigned int d = 0; d < 3; ++d)
            {
              b[d] = std::min({x[3 * segments[s].nodes[0] + d],
                               x[3 * segments[s].nodes[1] + d],
                               x[3 * segments[s].nodes[2] + d]}) -
                     m;
              b[3 + d] = std::max({x[3 * segments[s].nodes[0] + d],
                                   x[3 * segments[s].nodes[1] + d],
                                   x[3 * segments[s].nodes[2] + d]}) +
                         m;
            }
          extent[s] = std::max({b[3] - b[0], b[4] - b[1], b[5] - b[2]});
        }
      // The cell: the median box (not the mean: a few elements stretched
      // between separating fragments would make every cell hold every
      // segment).  Boxes over many cells are checked against every slave.
      std::nth_element(extent.begin(), extent.begin() + nseg / 2, extent.end());
      const Neighbours::Grid    grid(extent[nseg / 2]);
      std::vector<unsigned int> oversized;

      // The grid cells each box overlaps (entries (cell, segment) sorted,
      // each occupied cell a range of them; Neighbours::CellTable).
      std::vector<std::pair<std::uint64_t, unsigned int>> entries;
      entries.reserve(8 * nseg);
      for (unsigned int s = 0; s < nseg; ++s)
        {
          const double *b = &box[6 * s];
          long          lo[3], hi[3];
          grid.cell(b, lo);
          grid.cell(b + 3, hi);
          if ((hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1) >
              512)
            {
              oversized.push_back(s);
              continue;
            }
          for (long i = lo[0]; i <= hi[0]; ++i)
            for (long j = lo[1]; j <= hi[1]; ++j)
              for (long k = lo[2]; k <= hi[2]; ++k)
                entries.emplace_back(Neighbours::Grid::key(i, j, k), s);
        }
      std::sort(entries.begin(), entries.end());
      cells.build(entries.size(),
                  [&](const unsigned int q) { return entries[q].first; });

      // Candidates of each slave: its cell's segments whose box holds it,
      // without its own faces and elements (and other parts of its own
      // body unless self contact).  Two passes: count, then fill.
      auto visit = [&](const unsigned int k, auto &&emit) {
        const unsigned int i      = slaves[k];
        const double      *xi     = x + 3 * i;
        const unsigned int cell   = cells.find(grid.key_of(xi));
        const unsigned int first  = cell == ~0u ? 0 : cells.begin(cell);
        const unsigned int n_cell = cell == ~0u ? 0 : cells.end(cell) - first;
        const unsigned int body   = state.nodes.body[i];
        unsigned int       last   = numbers::invalid_unsigned_int;
        for (unsigned int q = 0; q < n_cell + oversized.size(); ++q)
          {
            const unsigned int s =
              q < n_cell ? entries[first + q].second : oversized[q - n_cell];
            if (s == last)
              continue;
            last               = s;
            const Segment &seg = segments[s];
            const double  *b   = &box[6 * s];
            if (xi[0] < b[0] || xi[0] > b[3] || xi[1] < b[1] || xi[1] > b[4] ||
                xi[2] < b[2] || xi[2] > b[5])
              continue;
            if (!params.self_contact && seg.body == body)
              continue;
            const auto &en = el.nodes[seg.element];
            if (en[0] == i || en[1] == i || en[2] == i || en[3] == i)
              continue;
            // Pairs that cannot come into contact while the nodes move
            // less than the skin: surfaces facing the same way (within 60
            // degrees; the contact test needs 96) and nodes far from the
            // segment's plane.
            const double *gs = &segment_geometry[4 * s];
            const double *ni = &normal[3 * i];
            if (dot(ni, gs) > 0.5)
              continue;
            double ap[3];
            sub(xi, x + 3 * seg.nodes[0], ap);
            const double g = dot(ap, gs);
            if (g > skin.length || g < -(0.6 * seg.height + skin.length))
              continue;
            emit(s);
          }
      };
      std::vector<unsigned int> count(ns, 0);
      dealii::parallel::apply_to_subranges(
        0u,
        ns,
        [&](const unsigned int b, const unsigned int e) {
          for (unsigned int k = b; k < e; ++k)
            visit(k, [&](unsigned int) { ++count[k]; });
        },
        256);
      for (unsigned int k = 0; k < ns; ++k)
        candidate_offset[k + 1] = candidate_offset[k] + count[k];
      candidates.resize(candidate_offset[ns]);
      dealii::parallel::apply_to_subranges(
        0u,
        ns,
        [&](const unsigned int b, const unsigned int e) {
          for (unsigned int k = b; k < e; ++k)
            {
              unsigned int pos = candidate_offset[k];
              visit(k, [&](const unsigned int s) { candidates[pos++] = s; });
            }
        },
        256);
    }

    std::vector<std::string>
    ContactSolver::interface_names(const std::vector<std::string> &bodies,
                                   const std::vector<std::string> &planes,
                                   const bool                      mesh_contact)
    {
      std::vector<std::string> names;
      for (const auto &p : planes)
        for (const auto &b : bodies)
          {
            names.push_back("plane " + p + " / " + b);
            names.push_back("plane " + p + " / " + b + " particles");
          }
      if (mesh_contact)
        for (const auto &a : bodies)
          for (const auto &b : bodies)
            {
              names.push_back(a + " / " + b);
              names.push_back(a + " particles / " + b);
            }
      return names;
    }

    struct ContactSolver::Partial
    {
      /** (speed: the largest squared slave speed.) */
      double power = 0, friction = 0, omega2 = 0, omega2_mesh = 0, speed = 0;
      double vlo[3] = {1e300, 1e300, 1e300}, vhi[3] = {-1e300, -1e300, -1e300};
      unsigned int        n_active = 0;
      std::vector<double> plane_force;

      void
      merge(const Partial &o)
      {
        power += o.power;
        friction += o.friction;
        omega2      = std::max(omega2, o.omega2);
        omega2_mesh = std::max(omega2_mesh, o.omega2_mesh);
        speed       = std::max(speed, o.speed);
        for (unsigned int d = 0; d < 3; ++d)
          {
            vlo[d] = std::min(vlo[d], o.vlo[d]);
            vhi[d] = std::max(vhi[d], o.vhi[d]);
          }
        n_active += o.n_active;
        if (plane_force.size() < o.plane_force.size())
          plane_force.resize(o.plane_force.size(), 0.);
        for (unsigned int k = 0; k < o.plane_force.size(); ++k)
          plane_force[k] += o.plane_force[k];
      }
    };

    double
    ContactSolver::previous_power(const double *v) const
    {
      // Power of last step's contact forces at v_{n+1/2}: the first half
      // of the trapezoidal work over the step.
      double power = 0;
      for (std::size_t k = 0; k < previous_pairs.size(); ++k)
        {
          const auto &p  = previous_pairs[k];
          const auto &sn = previous_segment_nodes[k];
          double      vr[3];
          for (unsigned int d = 0; d < 3; ++d)
            vr[d] = v[3 * p.slave + d] - p.bary[0] * v[3 * sn[0] + d] -
                    p.bary[1] * v[3 * sn[1] + d] - p.bary[2] * v[3 * sn[2] + d];
          power += dot(p.force, vr);
        }
      for (const auto &c : previous_plane_contacts)
        power += dot(c.force, v + 3 * c.node);
      return power;
    }

    void
    ContactSolver::update_geometry(const State::State &state)
    {
      // Unit normals and doubled areas of the segments, and the slaves'
      // area-weighted normals (current geometry; mesh contact only): all of
      // them when the candidates are searched, otherwise only those the
      // candidate pairs need.
      const double      *x    = state.nodes.x.data();
      const unsigned int nseg = segments.size();
      if (params.mesh_contact)
        {
          const bool full = search_needed || skin.expired(travel);
          segment_geometry.resize(4 * nseg);
          const unsigned int n_geometry =
            full ? nseg : (unsigned int)geometry_segments.size();
          dealii::parallel::apply_to_subranges(
            0u,
            n_geometry,
            [&](const unsigned int b, const unsigned int e) {
              for (unsigned int q = b; q < e; ++q)
                update_segment_geometry(full ? q : geometry_segments[q], x);
            },
            512);
          const unsigned int n_normals = full ?
                                           (unsigned int)slaves.size() :
                                           (unsigned int)normal_slaves.size();
          dealii::parallel::apply_to_subranges(
            0u,
            n_normals,
            [&](const unsigned int b, const unsigned int e) {
              for (unsigned int k = b; k < e; ++k)
                update_slave_normal(full ? k : normal_slaves[k]);
            },
            512);
          if (full)
            {
              search(state);
              collect_needed();
            }
        }
      else if (search_needed)
        search(state);
    }

    bool
    ContactSolver::plane_contacts(const StepContext &c,
                                  const unsigned int k,
                                  Partial           &r)
    {
      const unsigned int i    = slaves[k];
      const double      *xi   = c.x + 3 * i;
      const double      *vi   = c.v + 3 * i;
      const double      *mass = c.mass;
      const unsigned int np   = planes.size();
      // (Read only for a slave near a plane.)
      auto k_plane_of = [&]() {
        return c.soft ? c.soft_factor * mass[i] : slave_stiffness[k];
      };
      bool touching = false;
      for (unsigned int p = 0; p < np; ++p)
        {
          const auto &pl = planes[p];
          // Kinematic walls act in the node pass.
          if (pl.enforcement == RigidPlaneParameters::Enforcement::kinematic)
            {
              on_plane[np * k + p] = 0;
              continue;
            }
          const double n[3] = {pl.normal[0], pl.normal[1], pl.normal[2]};
          double       d[3];
          for (unsigned int e = 0; e < 3; ++e)
            d[e] = xi[e] - pl.point[e];
          double g = dot(d, n);
          // Stiffness bound of the pairs that can touch in the next step.
          if (g < c.reach)
            r.omega2 = std::max(r.omega2, k_plane_of() / mass[i]);
          on_plane[np * k + p]  = 0;
          const unsigned int ip = np * i + p;
          double            *ft = &friction_plane[3 * ip];
          if (g >= 0)
            {
              // Clear: friction, offset and last penetration reset
              // (written and read only if set: most slaves are far from
              // most planes, and memory traffic is most of this loop).
              if (state_plane[ip])
                {
                  ft[0] = ft[1] = ft[2] = 0;
                  offset_plane[ip] = last_plane[ip] = 0;
                  state_plane[ip]                   = 0;
                }
              continue;
            }
          state_plane[ip] = 1;
          g               = penetration_with_offset(
            g, offset_plane[ip], last_plane[ip], dot(vi, n), c.dt);
          if (g >= 0)
            {
              if (ft[0] != 0 || ft[1] != 0 || ft[2] != 0)
                ft[0] = ft[1] = ft[2] = 0;
              continue;
            }
          touching = true;
          auto &f  = plane_f[np * k + p];
          r.friction += penalty_force(
            params,
            k_plane_of(),
            g,
            n,
            vi,
            ft,
            pl.friction,
            c.dt,
            [&](const double kk) { return std::sqrt(kk * mass[i]); },
            f.data());
          for (unsigned int e = 0; e < 3; ++e)
            {
              r.plane_force[3 * p + e] += f[e];
              c.force[3 * i + e] -= f[e];
            }
          on_plane[np * k + p] = 1;
          r.power += dot(f.data(), vi);
        }
      return touching;
    }

    int
    ContactSolver::nearest_segment(const StepContext &c,
                                   const unsigned int k,
                                   double            &best_g,
                                   double            *best_n,
                                   double            *best_l,
                                   Partial           &r,
                                   double            *g_now) const
    {
      // The segment the slave penetrates least deeply (the nearest
      // surface), its projection inside the triangle.
      const unsigned int i          = slaves[k];
      const double      *xi         = c.x + 3 * i;
      const double      *x          = c.x;
      const double      *mass       = c.mass;
      const double      *ni         = &normal[3 * i];
      const bool         has_normal = dot(ni, ni) > 0;
      int                best_q     = -1;
      best_g                        = -std::numeric_limits<double>::max();
      // Barycentric coordinates l of the projection of the slave (at ap
      // from the segment's first node, gap g along its unit normal n, twice
      // its area a2) into the triangle; false outside it (2 % slack).
      auto projection = [&](const Segment &s,
                            const double  *xa,
                            const double  *ap,
                            const double   g,
                            const double  *n,
                            const double   a2,
                            double        *l) {
        double ab[3], ac[3], p[3], t[3];
        sub(x + 3 * s.nodes[1], xa, ab);
        sub(x + 3 * s.nodes[2], xa, ac);
        for (unsigned int e = 0; e < 3; ++e)
          p[e] = ap[e] - g * n[e];
        cross(p, ac, t);
        l[1] = dot(t, n) / a2;
        cross(ab, p, t);
        l[2]             = dot(t, n) / a2;
        l[0]             = 1 - l[1] - l[2];
        const double eps = 0.02;
        return !(l[0] < -eps || l[1] < -eps || l[2] < -eps);
      };
      for (unsigned int q = candidate_offset[k]; q < candidate_offset[k + 1];
           ++q)
        {
          const unsigned int sq = candidates[q];
          const double      *gq = &segment_geometry[4 * sq];
          // Facing surfaces only (not the continuation of an adjacent face
          // of the same corner): the cheapest test first.
          if (has_normal && dot(ni, gq) > -0.1)
            continue;
          const Segment &s  = segments[sq];
          const double  *xa = x + 3 * s.nodes[0];
          const double   a2 = gq[3];
          if (!(a2 > 0))
            continue;
          double ap[3];
          sub(xi, xa, ap);
          const double g = dot(ap, gq);
          if (g < -0.6 * s.height || g >= c.reach)
            continue;
          if (c.v_pred)
            {
              // Kinematic: the segment the slave will penetrate least
              // deeply at the next step without contact (gap predicted
              // along the segment's normal at the projection).
              double l[3];
              if (!projection(s, xa, ap, g, gq, a2, l))
                continue;
              const double *vp = c.v_pred;
              double        vn = 0;
              for (unsigned int e = 0; e < 3; ++e)
                vn += gq[e] * (vp[3 * i + e] - l[0] * vp[3 * s.nodes[0] + e] -
                               l[1] * vp[3 * s.nodes[1] + e] -
                               l[2] * vp[3 * s.nodes[2] + e]);
              const double gp = g + c.dt * vn;
              if (gp >= 0 || gp <= best_g)
                continue;
              best_g = gp;
              best_q = sq;
              if (g_now)
                *g_now = g;
              for (unsigned int e = 0; e < 3; ++e)
                {
                  best_n[e] = gq[e];
                  best_l[e] = std::max(l[e], 0.);
                }
              continue;
            }
          if (!c.soft)
            r.omega2_mesh =
              std::max(r.omega2_mesh,
                       std::min(s.stiffness, slave_stiffness[k]) *
                         (1 / mass[i] + 1 / std::min({mass[s.nodes[0]],
                                                      mass[s.nodes[1]],
                                                      mass[s.nodes[2]]})));
          else
            r.omega2_mesh = c.soft_factor;
          if (g >= 0 || g <= best_g)
            continue;
          double l[3];
          if (!projection(s, xa, ap, g, gq, a2, l))
            continue;
          best_g = g;
          best_q = candidates[q];
          for (unsigned int e = 0; e < 3; ++e)
            {
              best_n[e] = gq[e];
              best_l[e] = std::max(l[e], 0.);
            }
        }
      return best_q;
    }

    bool
    ContactSolver::mesh_contact(const StepContext &c,
                                const unsigned int k,
                                Partial           &r)
    {
      const unsigned int i    = slaves[k];
      const double      *vi   = c.v + 3 * i;
      const double      *v    = c.v;
      const double      *mass = c.mass;
      double             best_g, best_n[3] = {0, 0, 0}, best_l[3] = {0, 0, 0};
      double            *ft = &friction_mesh[3 * i];
      if (c.v_pred)
        {
          // Kinematic: the pair only; its impulse once every pair is known
          // (kinematic_impulses()).
          double g_now = 0;
          best[k] = nearest_segment(c, k, best_g, best_n, best_l, r, &g_now);
          if (best[k] < 0)
            {
              ft[0] = ft[1] = ft[2] = 0;
              return false;
            }
          const double lsum = best_l[0] + best_l[1] + best_l[2];
          Pair        &pr   = found[k];
          pr.slave          = i;
          pr.segment        = best[k];
          auto &kp          = kinematic_found[k];
          for (unsigned int e = 0; e < 3; ++e)
            {
              pr.bary[e]  = best_l[e] / lsum;
              pr.force[e] = 0;
              kp.n[e]     = best_n[e];
            }
          kp.g_now  = g_now;
          kp.g_pred = best_g;
          kp.heat   = 0;
          return true;
        }
      best[k] = nearest_segment(c, k, best_g, best_n, best_l, r);
      if (best[k] >= 0)
        {
          double         vr0[3];
          const Segment &s = segments[best[k]];
          for (unsigned int e = 0; e < 3; ++e)
            vr0[e] = vi[e] - best_l[0] * v[3 * s.nodes[0] + e] -
                     best_l[1] * v[3 * s.nodes[1] + e] -
                     best_l[2] * v[3 * s.nodes[2] + e];
          best_g = penetration_with_offset(
            best_g, offset_mesh[i], last_mesh[i], dot(vr0, best_n), c.dt);
          if (!(best_g < 0))
            best[k] = -1;
        }
      else
        offset_mesh[i] = last_mesh[i] = 0;
      if (best[k] < 0)
        {
          ft[0] = ft[1] = ft[2] = 0;
          stiffness_mesh[i]     = 0;
          return false;
        }
      const Segment &s    = segments[best[k]];
      const double   lsum = best_l[0] + best_l[1] + best_l[2];
      for (unsigned int e = 0; e < 3; ++e)
        best_l[e] /= lsum;
      double inv_mm = 0;
      for (unsigned int a = 0; a < 3; ++a)
        inv_mm += best_l[a] * best_l[a] / mass[s.nodes[a]];
      // The pair's stiffness, latched when the contact began and never
      // raised while it lasts: a slave crossing onto a stiffer segment (a
      // graded mesh, or heavier nodes under the soft penalty) would raise
      // 1/2 k g^2 while penetrated.  Two mirror-image sphere meshes head
      // on, node facing node, gained 18 % of the impact energy so; with
      // the latch the contact only ever loses energy
      // (tests/core/contact_hertz).
      const double kp_now  = c.soft ? c.soft_factor / (1 / mass[i] + inv_mm) :
                                      std::min(s.stiffness, slave_stiffness[k]);
      double      &latched = stiffness_mesh[i];
      latched              = latched > 0 ? std::min(latched, kp_now) : kp_now;
      double vr[3];
      for (unsigned int e = 0; e < 3; ++e)
        vr[e] = vi[e] - best_l[0] * v[3 * s.nodes[0] + e] -
                best_l[1] * v[3 * s.nodes[1] + e] -
                best_l[2] * v[3 * s.nodes[2] + e];
      Pair &pr   = found[k];
      pr.slave   = i;
      pr.segment = best[k];
      r.friction += penalty_force(
        params,
        latched,
        best_g,
        best_n,
        vr,
        ft,
        params.friction,
        c.dt,
        [&](const double kk) { return std::sqrt(kk / (1 / mass[i] + inv_mm)); },
        pr.force);
      for (unsigned int e = 0; e < 3; ++e)
        pr.bary[e] = best_l[e];
      r.power += dot(pr.force, vr);
      return true;
    }

    void
    ContactSolver::kinematic_impulses(const StepContext &c, Partial &r)
    {
      // Projected Gauss-Seidel on the pairs (serial, in slave order:
      // deterministic): each sweep gives every pair the normal impulse that
      // closes its predicted gap with the velocities the impulses so far
      // leave, keeping each pair's total impulse compressive.  The nodes'
      // true masses; the sweeps couple the pairs that share nodes (the
      // two-pass contact of two surfaces, a node under several slaves).
      const double      *mass = c.mass;
      const double      *v    = c.v;
      double            *vp   = v_pred.data();
      const unsigned int ns   = found.size();
      active_pairs.clear();
      for (unsigned int k = 0; k < ns; ++k)
        if (best[k] >= 0)
          active_pairs.push_back(k);
      const unsigned int np = active_pairs.size();
      if (np == 0)
        return;

      impulse.assign(np, 0.);
      auto relative = [&](const unsigned int k, double *vr) {
        const Pair    &p = found[k];
        const Segment &s = segments[p.segment];
        for (unsigned int e = 0; e < 3; ++e)
          vr[e] = vp[3 * p.slave + e] - p.bary[0] * vp[3 * s.nodes[0] + e] -
                  p.bary[1] * vp[3 * s.nodes[1] + e] -
                  p.bary[2] * vp[3 * s.nodes[2] + e];
      };
      auto push = [&](const unsigned int k, const double *J) {
        const Pair    &p = found[k];
        const Segment &s = segments[p.segment];
        for (unsigned int e = 0; e < 3; ++e)
          {
            vp[3 * p.slave + e] += J[e] / mass[p.slave];
            for (unsigned int a = 0; a < 3; ++a)
              vp[3 * s.nodes[a] + e] -= p.bary[a] * J[e] / mass[s.nodes[a]];
          }
      };
      constexpr unsigned int sweeps = 8;
      for (unsigned int sweep = 0; sweep < sweeps; ++sweep)
        for (unsigned int q = 0; q < np; ++q)
          {
            const unsigned int k      = active_pairs[q];
            const Pair        &p      = found[k];
            const auto        &kp     = kinematic_found[k];
            const Segment     &s      = segments[p.segment];
            double             inv_mu = 1 / mass[p.slave];
            for (unsigned int a = 0; a < 3; ++a)
              inv_mu += p.bary[a] * p.bary[a] / mass[s.nodes[a]];
            double vr[3];
            relative(k, vr);
            // The gap at the next step, no deeper than now and no push out
            // of what is already in (that would create energy).
            const double g_pred   = kp.g_now + c.dt * dot(vr, kp.n);
            const double g_target = std::min(kp.g_now, 0.);
            const double dI_want  = (g_target - g_pred) / (c.dt * inv_mu);
            const double I_new    = std::max(impulse[q] + dI_want, 0.);
            const double dI       = I_new - impulse[q];
            if (dI == 0)
              continue;
            impulse[q] = I_new;
            double J[3];
            for (unsigned int e = 0; e < 3; ++e)
              J[e] = dI * kp.n[e];
            push(k, J);
          }
      // Coulomb: per pair the tangential impulse that stops the predicted
      // sliding, at most friction times its normal impulse (one sweep).
      if (params.friction > 0)
        for (unsigned int q = 0; q < np; ++q)
          {
            const unsigned int k      = active_pairs[q];
            const Pair        &p      = found[k];
            const auto        &kp     = kinematic_found[k];
            const Segment     &s      = segments[p.segment];
            double             inv_mu = 1 / mass[p.slave];
            for (unsigned int a = 0; a < 3; ++a)
              inv_mu += p.bary[a] * p.bary[a] / mass[s.nodes[a]];
            double vr[3], vt[3];
            relative(k, vr);
            const double vn = dot(vr, kp.n);
            for (unsigned int e = 0; e < 3; ++e)
              vt[e] = vr[e] - vn * kp.n[e];
            const double vt_abs = std::sqrt(dot(vt, vt));
            if (!(vt_abs > 0))
              continue;
            const double it =
              std::min(vt_abs / inv_mu, params.friction * impulse[q]);
            double J[3];
            for (unsigned int e = 0; e < 3; ++e)
              {
                J[e]                        = -it * vt[e] / vt_abs;
                friction_impulse[3 * k + e] = J[e];
              }
            push(k, J);
          }
      for (unsigned int q = 0; q < np; ++q)
        {
          const unsigned int k  = active_pairs[q];
          Pair              &p  = found[k];
          auto              &kp = kinematic_found[k];
          double            *ft = &friction_mesh[3 * p.slave];
          ft[0] = ft[1] = ft[2] = 0;
          if (!(impulse[q] > 0))
            {
              best[k] = -1;
              continue;
            }
          double vr[3], vr_new[3];
          relative(k, vr_new);
          for (unsigned int e = 0; e < 3; ++e)
            {
              // The force on the slave over the next kick, with the sign of
              // the internal forces (scatter() subtracts it).
              p.force[e] =
                (impulse[q] * kp.n[e] +
                 (params.friction > 0 ? friction_impulse[3 * k + e] : 0.)) /
                c.dt;
              const Segment &s = segments[p.segment];
              vr[e] = v[3 * p.slave + e] - p.bary[0] * v[3 * s.nodes[0] + e] -
                      p.bary[1] * v[3 * s.nodes[1] + e] -
                      p.bary[2] * v[3 * s.nodes[2] + e];
            }
          // Its dissipation as the energy balance books it: the work of
          // its force over the kick, dt F . (v_{n+1/2} + v_{n+3/2}) / 2.
          double w_kick = 0;
          for (unsigned int e = 0; e < 3; ++e)
            w_kick += p.force[e] * (vr[e] + vr_new[e]);
          kp.heat = std::max(-0.5 * c.dt * w_kick, 0.);
          r.power += dot(p.force, vr);
        }
    }

    double
    ContactSolver::deposit_heat(State::State      &state,
                                const unsigned int k,
                                const double       heat,
                                ContactResult     &result)
    {
      auto          &el    = state.elements;
      auto          &nodes = state.nodes;
      const Pair    &p     = found[k];
      const Segment &s     = segments[p.segment];
      if (el.energy.size() != el.n || heat_density.empty())
        return 0;
      auto holds = [&](const unsigned int e) {
        return (el.failed.empty() || !el.failed[e]) &&
               heat_density[el.body[e]] > 0;
      };
      auto put = [&](const unsigned int e, const double H) {
        const unsigned int b = el.body[e];
        const double       M = heat_density[b] * el.volume0[e];
        el.energy[e] += H / M;
        if (heat_specific_heat[b] > 0 && el.temperature.size() == el.n)
          el.temperature[e] += H / (M * heat_specific_heat[b]);
        result.body_heat[b] += H;
      };
      // Heat of a node's mass: over its elements by their share of it.
      auto capacity = [&](const unsigned int i) {
        double m = 0;
        for (unsigned int q = nodes.slot_offset[i];
             q < nodes.slot_offset[i + 1];
             ++q)
          {
            const unsigned int e = nodes.slots[q] / 4;
            if (holds(e))
              m += el.volume0[e] * heat_density[el.body[e]];
          }
        return m;
      };
      auto put_at = [&](const unsigned int i, const double m, const double H) {
        for (unsigned int q = nodes.slot_offset[i];
             q < nodes.slot_offset[i + 1];
             ++q)
          {
            const unsigned int e = nodes.slots[q] / 4;
            if (holds(e))
              put(e, H * el.volume0[e] * heat_density[el.body[e]] / m);
          }
      };
      // The collision's loss belongs to the masses that collided: half to
      // the slave node, half to the segment's nodes by their weights, each
      // node's part over its elements by mass; a side that holds none (a
      // particle, a hypoelastic body) leaves it all to the other.
      const double m_slave = capacity(p.slave);
      double       m_master[3], w_master = 0;
      for (unsigned int a = 0; a < 3; ++a)
        {
          m_master[a] = p.bary[a] > 0 ? capacity(s.nodes[a]) : 0.;
          if (m_master[a] > 0)
            w_master += p.bary[a];
        }
      const double to_slave =
        m_slave > 0 ? (w_master > 0 ? 0.5 * heat : heat) : 0.;
      const double to_master = w_master > 0 ? heat - to_slave : 0.;
      if (to_slave > 0)
        put_at(p.slave, m_slave, to_slave);
      if (to_master > 0)
        for (unsigned int a = 0; a < 3; ++a)
          if (m_master[a] > 0)
            put_at(s.nodes[a], m_master[a], to_master * p.bary[a] / w_master);
      return to_master + to_slave;
    }

    void
    ContactSolver::scatter(State::State &state, ContactResult &result)
    {
      // The mesh pairs in slave order: deterministic, and the segment
      // nodes may be slaves of other pairs.
      auto              &nodes = state.nodes;
      double            *force = nodes.force.data();
      const unsigned int np    = planes.size();
      const unsigned int nb    = n_bodies;
      auto plane_interface = [&](const unsigned int p, const unsigned int k) {
        return State::plane_interface(p,
                                      nodes.body[slaves[k]],
                                      slave_particle[k],
                                      nb);
      };
      auto mesh_interface = [&](const unsigned int k,
                                const unsigned int master) {
        return State::mesh_interface(
          nodes.body[slaves[k]], master, slave_particle[k], np, nb);
      };
      previous_pairs.clear();
      previous_segment_nodes.clear();
      for (unsigned int k = 0; k < found.size(); ++k)
        if (best[k] >= 0)
          {
            const Pair    &p = found[k];
            const Segment &s = segments[p.segment];
            double *fi = &result.interface_force[mesh_interface(k, s.body)];
            for (unsigned int c = 0; c < 3; ++c)
              {
                fi[c] += p.force[c];
                force[3 * p.slave + c] -= p.force[c];
                result.body_force[nodes.body[p.slave]][c] += p.force[c];
                for (unsigned int a = 0; a < 3; ++a)
                  {
                    force[3 * s.nodes[a] + c] += p.bary[a] * p.force[c];
                    result.body_force[nodes.body[s.nodes[a]]][c] -=
                      p.bary[a] * p.force[c];
                  }
              }
            if (params.enforcement ==
                  ContactParameters::Enforcement::kinematic &&
                kinematic_found[k].heat > 0)
              result.heat +=
                deposit_heat(state, k, kinematic_found[k].heat, result);
            previous_pairs.push_back(p);
            ++result.n_mesh_pairs;
            previous_segment_nodes.push_back(s.nodes);
          }
      previous_plane_contacts.clear();
      for (unsigned int k = 0; k < slaves.size(); ++k)
        for (unsigned int p = 0; p < np; ++p)
          if (on_plane[np * k + p])
            {
              PlaneContact c{slaves[k], p, {0, 0, 0}};
              double      *fi = &result.interface_force[plane_interface(p, k)];
              for (unsigned int d = 0; d < 3; ++d)
                {
                  c.force[d] = plane_f[np * k + p][d];
                  fi[d] += c.force[d];
                  result.body_force[nodes.body[c.node]][d] += c.force[d];
                }
              previous_plane_contacts.push_back(c);
            }
    }

    ContactResult
    ContactSolver::compute(State::State &state,
                           const double  dt,
                           const double  dt_element)
    {
      ContactResult result;
      result.plane_force.assign(planes.size(), Tensor<1, 3>());
      result.body_force.assign(n_bodies, Tensor<1, 3>());
      if (!enabled())
        return result;
      // The interfaces (interface_names()): plane p against the mesh
      // nodes or particles of body b, then slaves of body a against the
      // surface of body b.
      result.interface_force.assign(
        State::n_interface_values(planes.size(), n_bodies, params.mesh_contact),
        0.);

      auto       &nodes = state.nodes;
      StepContext c;
      c.x     = nodes.x.data();
      c.v     = nodes.v.data();
      c.mass  = nodes.mass.data();
      c.force = nodes.force.data();
      c.soft  = params.stiffness == ContactParameters::Stiffness::soft;
      const double dt_soft = std::min(dt_element, soft_reference_step);
      c.soft_factor        = params.penalty_scale / (dt_soft * dt_soft);
      // Gap within which a pair can close in the next step: twice the
      // relative speed bound of the last step over the element step (all
      // pairs in the first step).
      c.reach = last_span < std::numeric_limits<double>::max() ?
                  2 * last_span * dt_element + 1e-3 * h_min :
                  std::numeric_limits<double>::max();
      c.dt    = dt;
      const bool kinematic =
        params.mesh_contact &&
        params.enforcement == ContactParameters::Enforcement::kinematic;
      if (kinematic)
        {
          // The velocities of the next kick without contact (the element
          // and particle forces of this step are in nodes.force, with the
          // sign of internal forces).
          const unsigned int n = nodes.n;
          v_pred.resize(3 * n);
          if (params.friction > 0)
            friction_impulse.assign(3 * slaves.size(), 0.);
          dealii::parallel::apply_to_subranges(
            0u,
            n,
            [&](const unsigned int b, const unsigned int e) {
              for (unsigned int i = b; i < e; ++i)
                {
                  const double dt_m = dt / nodes.mass[i];
                  for (unsigned int d = 0; d < 3; ++d)
                    v_pred[3 * i + d] =
                      c.v[3 * i + d] - dt_m * c.force[3 * i + d];
                }
            },
            Parallel::chunk_size);
          c.v_pred = v_pred.data();
          kinematic_found.resize(slaves.size());
          result.body_heat.assign(n_bodies, 0.);
        }

      const double power_previous = previous_power(c.v);
      update_geometry(state);

      // Per slave, in parallel: plane contacts (forces straight onto the
      // slave, which no other slave touches) and the best mesh segment.
      const unsigned int ns = slaves.size();
      const unsigned int np = planes.size();
      // Work arrays kept between steps (no allocation in the step).
      best.resize(ns);
      found.resize(params.mesh_contact ? ns : 0);
      on_plane.resize(ns * np);
      plane_f.resize(ns * np);
      if (state_plane.size() != offset_plane.size())
        {
          // (After a restart.)
          state_plane.resize(offset_plane.size());
          for (std::size_t q = 0; q < offset_plane.size(); ++q)
            state_plane[q] = offset_plane[q] != 0 || last_plane[q] != 0 ||
                             friction_plane[3 * q] != 0 ||
                             friction_plane[3 * q + 1] != 0 ||
                             friction_plane[3 * q + 2] != 0;
        }

      std::vector<Partial> partials;
      const Partial        sum = Parallel::chunked_reduce(
        0u,
        ns,
        [&](const unsigned int b, const unsigned int e, Partial &partial) {
          // The sums in a local (kept in registers; the partial in memory
          // could alias the nodal arrays and would be reloaded per slave).
          Partial r;
          r.plane_force.assign(3 * np, 0.);
          for (unsigned int k = b; k < e; ++k)
            {
              const double *vi = c.v + 3 * slaves[k];
              best[k]          = -1;
              // The squared speed (its root after the reduction).
              r.speed = std::max(r.speed, dot(vi, vi));
              for (unsigned int d = 0; d < 3; ++d)
                {
                  r.vlo[d] = std::min(r.vlo[d], vi[d]);
                  r.vhi[d] = std::max(r.vhi[d], vi[d]);
                }
              bool touching = plane_contacts(c, k, r);
              if (params.mesh_contact)
                touching = mesh_contact(c, k, r) || touching;
              if (touching)
                ++r.n_active;
            }
          partial = std::move(r);
        },
        partials);
      Partial total = sum;
      if (kinematic)
        kinematic_impulses(c, total);
      scatter(state, result);
      const Partial &sum_all = total;

      result.work     = 0.5 * dt * (power_previous + sum_all.power);
      result.friction = sum_all.friction;
      result.n_active = sum_all.n_active;
      for (unsigned int p = 0; p < np; ++p)
        for (unsigned int d = 0; d < 3; ++d)
          result.plane_force[p][d] =
            sum.plane_force.empty() ? 0. : sum.plane_force[3 * p + d];
      // Stability: Weyl's bound adds the contact omega^2 of planes and
      // mesh pairs to the elements'.
      result.omega2 = sum.omega2 + sum.omega2_mesh;
      // No tunnelling: the relative motion per step stays below a fraction
      // of the thinnest surface element.
      double span = 0;
      if (ns > 0)
        {
          double s2 = 0;
          for (unsigned int d = 0; d < 3; ++d)
            s2 += (sum.vhi[d] - sum.vlo[d]) * (sum.vhi[d] - sum.vlo[d]);
          span = std::sqrt(s2);
          if (np > 0)
            span = std::max(span, std::sqrt(sum.speed));
        }
      if (span > 0 && h_min > 0)
        result.dt_motion = params.motion_limit * h_min / span;
      last_span = span;
      travel += dt * std::sqrt(sum.speed);
      return result;
    }
  } // namespace Contact
} // namespace shatter
