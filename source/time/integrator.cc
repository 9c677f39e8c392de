#include <shatter/base/parallel.h>
#include <shatter/time/integrator.h>

namespace shatter
{
  namespace Time
  {
    Integrator::Integrator(State::State &            state,
                           const State::Setup &      setup,
                           std::vector<ElementRange> ranges,
                           const Tensor<1, 3> &      gravity)
      : state(state)
      , setup(setup)
      , ranges(std::move(ranges))
      , gravity(gravity)
    {}

    void
    Integrator::nodal_volumes()
    {
      auto &      nodes = state.nodes;
      const auto &el    = state.elements;
      const double *x   = nodes.x.data();
      // Failed elements leave the averages: their nodes' reference volume
      // becomes the sum over the unfailed elements (a failed element whose
      // nodes became particles flying apart reached J = 84 and, still
      // counted, pulled its neighbours' pressure to -5 TPa).
      const std::uint8_t *failed = el.failed.empty() ? nullptr : el.failed.data();
      std::fill(nodes.volume_ratio.begin(), nodes.volume_ratio.end(), 0.);
      volume0_new.assign(nodes.n, 0.);
      double *V  = nodes.volume_ratio.data();
      double *V0 = volume0_new.data();
      for (const auto &r : ranges)
        if (r.nodal_pressure)
          for (unsigned int c = 0; c + 1 < r.colour_offsets.size(); ++c)
            dealii::parallel::apply_to_subranges(
              r.colour_offsets[c],
              r.colour_offsets[c + 1],
              [&](const unsigned int begin, const unsigned int end) {
                for (unsigned int b = begin; b < end; ++b)
                  for (unsigned int e = r.block_offsets[b]; e < r.block_offsets[b + 1];
                       ++e)
                    {
                      if (failed && failed[e])
                        continue;
                      const auto &  n  = el.nodes[e];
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
                    }
              },
              1);
      // The same sums in the same order: bitwise equal unless the set of
      // unfailed elements of the node changed.
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          nodes.average_changed[i] = V0[i] != nodes.volume0[i];
          nodes.volume0[i]         = V0[i];
          V[i] = V0[i] > 0 ? V[i] / V0[i] : 1;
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
      double *      f = state.nodes.force.data();
      // Colour by colour; the blocks of one colour share no node and run in
      // parallel, each accumulating into the nodal forces.  Partials are
      // merged in block order: the result does not depend on the threads.
      for (const auto &r : ranges)
        for (unsigned int c = 0; c + 1 < r.colour_offsets.size(); ++c)
          {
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
              result.merge(p);
          }
      return result;
    }

    NodeResult
    Integrator::node_pass(const double dt_old,
                          const double dt_new,
                          const double t_half)
    {
      State::Nodes &      nodes       = state.nodes;
      const auto &        constraints = state.constraints;
      double *            force       = nodes.force.data();
      const double        dt_avg      = 0.5 * (dt_old + dt_new);
      // Weight of v_{n+1/2} in the synchronous velocity v_n.
      const double w = dt_avg > 0 ? 0.5 * dt_old / dt_avg : 0;
      const double g[3] = {gravity[0], gravity[1], gravity[2]};
      // The velocity functions keep their time: set it once, outside the
      // threaded loop.
      for (const auto &fn : setup.velocity_functions)
        fn->set_time(t_half);

      return Parallel::chunked_reduce(
        0u,
        nodes.n,
        [&](const unsigned int b, const unsigned int e, NodeResult &result) {
          // The sums in a local (registers: the partial in memory would be
          // stored and reloaded in every iteration, as it could alias the
          // nodal arrays).
          NodeResult r;
          for (unsigned int i = b; i < e; ++i)
            {
              const double m = nodes.mass[i];
              double *     fi   = force + 3 * i;
              const double f[3] = {m * g[0] - fi[0],
                                   m * g[1] - fi[1],
                                   m * g[2] - fi[2]};
              // Consumed: the next element pass accumulates afresh.
              fi[0] = fi[1] = fi[2] = 0;
              double *     v = &nodes.v[3 * i];
              const double v_old[3] = {v[0], v[1], v[2]};
              // One division per node (three were most of the pass).
              const double dt_m = dt_avg / m;
              double       v_new[3];
              for (unsigned int d = 0; d < 3; ++d)
                v_new[d] = v_old[d] + dt_m * f[d];

              const int c = nodes.constraint[i];
              double    v_free[3] = {v_new[0], v_new[1], v_new[2]};
              if (c >= 0)
                {
                  const auto &k = constraints[c];
                  if (k.type == State::Constraint::Type::fixed)
                    v_new[0] = v_new[1] = v_new[2] = 0;
                  else if (k.type == State::Constraint::Type::slide)
                    for (unsigned int j = 0; j < k.n_normals; ++j)
                      {
                        const auto & nj = k.normals[j];
                        const double vn =
                          v_new[0] * nj[0] + v_new[1] * nj[1] + v_new[2] * nj[2];
                        for (unsigned int d = 0; d < 3; ++d)
                          v_new[d] -= vn * nj[d];
                      }
                  else
                    {
                      const Point<3> x0(nodes.x0[3 * i],
                                        nodes.x0[3 * i + 1],
                                        nodes.x0[3 * i + 2]);
                      const auto &fn = *setup.velocity_functions[k.function];
                      for (unsigned int d = 0; d < 3; ++d)
                        v_new[d] = fn.value(x0, d);
                    }
                }

              double vn[3];
              for (unsigned int d = 0; d < 3; ++d)
                vn[d] = v_old[d] + w * (v_new[d] - v_old[d]);
              if (c >= 0)
                // Reaction R = m (v_new - v_free) / dt_avg acting over dt_avg
                // on a node moving at v_{n-1/2} for the first half of the
                // kick and at v_{n+1/2} for the second.
                for (unsigned int d = 0; d < 3; ++d)
                  {
                    r.constraint_work_first +=
                      0.5 * m * (v_new[d] - v_free[d]) * v_old[d];
                    r.constraint_work_second +=
                      0.5 * m * (v_new[d] - v_free[d]) * v_new[d];
                  }

              // Kinetic energy at t_n: 1/2 m v_{n-1/2} . v_{n+1/2}, the form
              // that leapfrog conserves exactly together with the
              // (trapezoidal) strain energy of a linear system; at the end of
              // a run (dt_new = 0) v_new is the synchronous v_n.
              double *x = &nodes.x[3 * i];
              for (unsigned int d = 0; d < 3; ++d)
                {
                  r.kinetic += 0.5 * m * (dt_new > 0 ? v_old[d] : v_new[d]) * v_new[d];
                  r.gravitational -= m * g[d] * (x[d] - nodes.x0[3 * i + d]);
                  r.momentum[d] += m * vn[d];
                  v[d] = v_new[d];
                  x[d] += dt_new * v_new[d];
                }
              r.mass += m;
            }
          result = r;
        },
        node_partials);
    }
  } // namespace Time
} // namespace shatter
