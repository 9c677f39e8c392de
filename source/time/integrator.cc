#include <shatter/base/parallel.h>
#include <shatter/time/integrator.h>

using namespace dealii;

namespace shatter
{
  namespace Time
  {
    Integrator::Integrator(
      State::State                                          &state,
      const std::vector<std::unique_ptr<FunctionParser<3>>> &velocity_functions,
      std::vector<ElementRange>                              ranges,
      const Tensor<1, 3>                                    &gravity)
      : state(state)
      , velocity_functions(velocity_functions)
      , ranges(std::move(ranges))
      , gravity(gravity)
    {}

    void
    Integrator::nodal_volumes()
    {
      auto         &nodes = state.nodes;
      const auto   &el    = state.elements;
      const double *x     = nodes.x.data();
      // Failed elements leave the averages: their nodes' reference volume
      // becomes the sum over the unfailed elements (a failed element whose
      // nodes became particles flying apart reached J = 84 and, still
      // counted, pulled its neighbours' pressure to -5 TPa).
      const std::uint8_t *failed =
        el.failed.empty() ? nullptr : el.failed.data();
      std::fill(nodes.volume_ratio.begin(), nodes.volume_ratio.end(), 0.);
      volume0_new.assign(nodes.n, 0.);
      double *V  = nodes.volume_ratio.data();
      double *V0 = volume0_new.data();
      for (const auto &r : ranges)
        if (r.nodal_pressure)
          for_each_element_by_colour(r, [&](const unsigned int e) {
            if (failed && failed[e])
              return;
            const auto   &n  = el.nodes[e];
            const double *x0 = x + 3 * n[0];
            double        ed[3][3];
            for (unsigned int k = 0; k < 3; ++k)
              for (unsigned int i = 0; i < 3; ++i)
                ed[k][i] = x[3 * n[k + 1] + i] - x0[i];
            const double quarter_V =
              (ed[0][0] * (ed[1][1] * ed[2][2] - ed[1][2] * ed[2][1]) +
               ed[0][1] * (ed[1][2] * ed[2][0] - ed[1][0] * ed[2][2]) +
               ed[0][2] * (ed[1][0] * ed[2][1] - ed[1][1] * ed[2][0])) /
              24;
            const double quarter_V0 = 0.25 * el.volume0[e];
            for (const auto i : n)
              {
                V[i] += quarter_V;
                V0[i] += quarter_V0;
              }
          });
      // The same sums in the same order: bitwise equal unless the set of
      // unfailed elements of the node changed.
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          nodes.average_changed[i] = V0[i] != nodes.volume0[i];
          nodes.volume0[i]         = V0[i];
          V[i]                     = V0[i] > 0 ? V[i] / V0[i] : 1;
        }
    }

    ElementResult
    Integrator::element_pass(const double dt)
    {
      if (!state.nodes.volume_ratio.empty())
        nodal_volumes();
      ElementResult result;
      const double *x = state.nodes.x.data();
      const double *v = state.nodes.v.data();
      double       *f = state.nodes.force.data();
      // Colour by colour; the blocks of one colour share no node and run in
      // parallel, each accumulating into the nodal forces.  Partials are
      // merged in block order: the result does not depend on the threads.
      last_range_results.assign(ranges.size(), ElementResult());
      for (unsigned int ri = 0; ri < ranges.size(); ++ri)
        for (unsigned int c = 0; c + 1 < ranges[ri].colour_offsets.size(); ++c)
          {
            const auto        &r  = ranges[ri];
            const unsigned int b0 = r.colour_offsets[c];
            const unsigned int b1 = r.colour_offsets[c + 1];
            element_partials.assign(b1 - b0, ElementResult());
            dealii::parallel::apply_to_subranges(
              b0,
              b1,
              [&](const unsigned int begin, const unsigned int end) {
                for (unsigned int b = begin; b < end; ++b)
                  r.kernel(r.block_offsets[b],
                           r.block_offsets[b + 1],
                           dt,
                           x,
                           v,
                           f,
                           state.elements,
                           element_partials[b - b0]);
              },
              1);
            for (const auto &p : element_partials)
              last_range_results[ri].merge(p);
          }
      for (const auto &p : last_range_results)
        result.merge(p);
      return result;
    }

    namespace
    {
      /** The node pass's sums with the particles' moves. */
      struct NodeAndMoves
      {
        NodeResult        nodes;
        Neighbours::Moves moves;
        void
        merge(const NodeAndMoves &o)
        {
          nodes.merge(o.nodes);
          moves.merge(o.moves);
        }
      };
    } // namespace

    NodeResult
    Integrator::node_pass(const double               dt_old,
                          const double               dt_new,
                          const double               t_half,
                          Neighbours::RecordedNodes *recorded)
    {
      if (!walls.ground_triangles.empty() && dt_new > 0)
        walls.area_vectors(state.nodes.x.data(), state.nodes.n);
      const NodeKick update(
        state, velocity_functions, gravity, dt_old, dt_new, t_half, walls);
      if (recorded == nullptr || !recorded->owns_node_update())
        return Parallel::chunked_reduce(
          0u,
          state.nodes.n,
          [&](const unsigned int b, const unsigned int e, NodeResult &result) {
            // The sums in a local (registers: the partial in memory would
            // be stored and reloaded in every iteration, as it could alias
            // the nodal arrays).
            NodeResult r;
            for (unsigned int i = b; i < e; ++i)
              update(i, r);
            result = r;
          },
          node_partials);

      // The neighbour list's records (the particles' pair lists) written
      // here, in node order (the gather of the pair loop's positions and
      // velocities in slot order read the nodes a second time, out of
      // order).
      const auto    records = recorded->node_records(state.nodes.n);
      const double *x = state.nodes.x.data(), *v = state.nodes.v.data();
      std::vector<NodeAndMoves> partials;
      const NodeAndMoves        sums = Parallel::chunked_reduce(
        0u,
        state.nodes.n,
        [&](const unsigned int b, const unsigned int e, NodeAndMoves &result) {
          NodeAndMoves r;
          for (unsigned int i = b; i < e; ++i)
            {
              // A later node's record on its way (slot order is not node
              // order: the writes land anywhere in the records).
              if (i + 8 < e && records.slot[i + 8] != ~0u)
                __builtin_prefetch(records.xv + 8 * records.slot[i + 8], 1);
              update(i, r.nodes);
              const unsigned int q = records.slot[i];
              if (q == ~0u)
                continue;
              double *p = records.xv + 8 * q;
              for (unsigned int d = 0; d < 3; ++d)
                {
                  p[d]     = x[3 * i + d];
                  p[3 + d] = v[3 * i + d];
                }
              r.moves.add(p, records.x_build + 3 * i);
            }
          result = r;
        },
        partials);
      recorded->nodes_recorded(sums.moves);
      return sums.nodes;
    }
  } // namespace Time
} // namespace shatter

namespace shatter
{
  namespace Time
  {
    namespace
    {
      /** Half the cross product (b - a) x (c - a) of triangle @p t at the
       *  positions @p x: its area vector (outward for the ordered ground
       *  triangles). */
      std::array<double, 3>
      area_vector_of(const double *x, const std::array<unsigned int, 3> &t)
      {
        const double *a = x + 3 * t[0], *b = x + 3 * t[1], *c = x + 3 * t[2];
        const double  u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double  w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        return {{0.5 * (u[1] * w[2] - u[2] * w[1]),
                 0.5 * (u[2] * w[0] - u[0] * w[2]),
                 0.5 * (u[0] * w[1] - u[1] * w[0])}};
      }
    } // namespace

    std::vector<double>
    kinematic_wave_times(const State::State        &state,
                         const std::vector<double> &c_p)
    {
      // A third of the areas of the boundary triangles at each node.
      const auto         &nodes = state.nodes;
      std::vector<double> area(nodes.n, 0.);
      const double       *X = nodes.x0.data();
      for (const auto &t : kinematic_boundary_triangles(state))
        {
          const auto   n = area_vector_of(X, t);
          const double A =
            std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / 3;
          for (const unsigned int v : t)
            area[v] += A;
        }
      std::vector<double> tau(nodes.n, 0.);
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          const double c = c_p[nodes.body.empty() ? 0 : nodes.body[i]];
          const double V = nodes.lumped_volume[i], A = area[i];
          tau[i] = A > 0 ? V / (A * c) : 0.5 * std::cbrt(V) / c;
        }
      return tau;
    }

    std::vector<std::array<unsigned int, 3>>
    kinematic_boundary_triangles(const State::State &state)
    {
      const auto &el = state.elements;
      std::vector<std::array<unsigned int, 5>>
        faces; // sorted vertices, element, opposite
      faces.reserve(4 * el.n);
      for (unsigned int e = 0; e < el.n; ++e)
        {
          if (!el.failed.empty() && el.failed[e])
            continue;
          const auto &v = el.nodes[e];
          for (unsigned int f = 0; f < 4; ++f)
            {
              std::array<unsigned int, 3> t;
              for (unsigned int a = 0, j = 0; a < 4; ++a)
                if (a != f)
                  t[j++] = v[a];
              std::sort(t.begin(), t.end());
              faces.push_back({{t[0], t[1], t[2], e, v[f]}});
            }
        }
      std::sort(faces.begin(), faces.end());
      std::vector<std::array<unsigned int, 3>> triangles;
      const double                            *X = state.nodes.x0.data();
      for (std::size_t k = 0; k < faces.size();)
        {
          std::size_t j = k + 1;
          while (j < faces.size() && faces[j][0] == faces[k][0] &&
                 faces[j][1] == faces[k][1] && faces[j][2] == faces[k][2])
            ++j;
          if (j == k + 1)
            {
              std::array<unsigned int, 3> t = {
                {faces[k][0], faces[k][1], faces[k][2]}};
              const double *a = X + 3 * t[0], *o = X + 3 * faces[k][4];
              const auto    n = area_vector_of(X, t);
              // Outward: away from the element's fourth vertex.
              if (n[0] * (o[0] - a[0]) + n[1] * (o[1] - a[1]) +
                    n[2] * (o[2] - a[2]) >
                  0)
                std::swap(t[1], t[2]);
              triangles.push_back(t);
            }
          k = j;
        }
      return triangles;
    }

    void
    KinematicWalls::area_vectors(const double *x, const unsigned int n_nodes)
    {
      area_vector.assign(3 * n_nodes, 0.);
      for (const auto &t : ground_triangles)
        {
          // A third of the area vector to each vertex.
          const auto n = area_vector_of(x, t);
          for (const unsigned int v : t)
            for (unsigned int d = 0; d < 3; ++d)
              area_vector[3 * v + d] += n[d] / 3;
        }
    }
  } // namespace Time
} // namespace shatter
