#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/vector.h>

#include <shatter/time/element_kernel.h>
#include <shatter/time/global_step.h>

#include <algorithm>
#include <cmath>

using namespace dealii;

namespace shatter
{
  namespace Time
  {
    GlobalStableStep::GlobalStableStep(State::State                    &state,
                                       const std::vector<ElementRange> &ranges,
                                       std::vector<double> element_mass,
                                       const unsigned int  interval)
      : state(state)
      , ranges(ranges)
      , element_mass(std::move(element_mass))
      , interval(std::max(1u, interval))
    {
      state.elements.tangent.assign(2 * state.elements.n, 0.);
    }

    void
    GlobalStableStep::stiffness_product(const double *u, double *y) const
    {
      const auto         &el = state.elements;
      const double       *x  = state.nodes.x.data();
      const std::uint8_t *failed =
        el.failed.empty() ? nullptr : el.failed.data();
      std::fill(y, y + 3 * state.nodes.n, 0.);
      // Colour by colour as the element pass: the blocks of one colour
      // share no node, so their sums into y do not race, and the result
      // does not depend on the threads.
      for (const auto &r : ranges)
        for_each_element_by_colour(r, [&](const unsigned int e) {
          const double lambda = el.tangent[2 * e],
                       two_mu = el.tangent[2 * e + 1];
          if ((failed && failed[e]) || (lambda == 0 && two_mu == 0))
            return;
          const auto &n = el.nodes[e];
          double      ed[3][3], g[4][3];
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int i = 0; i < 3; ++i)
              ed[k][i] = x[3 * n[k + 1] + i] - x[3 * n[0] + i];
          double       cx[3][3];
          const double r6V = 1 / Kernel::scaled_gradients(ed, cx);
          // grad N_a, a = 0..3.
          for (unsigned int i = 0; i < 3; ++i)
            {
              g[0][i] = -r6V * (cx[0][i] + cx[1][i] + cx[2][i]);
              for (unsigned int k = 0; k < 3; ++k)
                g[k + 1][i] = r6V * cx[k][i];
            }
          // Strain of u, stress of the tangent (over rho), and the nodal
          // forces m_e sigma grad N_a = V rho (sigma / rho) grad N_a.
          double G[3][3] = {};
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                G[i][j] += u[3 * n[a] + i] * g[a][j];
          const double tr = G[0][0] + G[1][1] + G[2][2];
          double       s[3][3];
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              s[i][j] = element_mass[e] * (0.5 * two_mu * (G[i][j] + G[j][i]) +
                                           (i == j ? lambda * tr : 0.));
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int i = 0; i < 3; ++i)
              y[3 * n[a] + i] +=
                s[i][0] * g[a][0] + s[i][1] * g[a][1] + s[i][2] * g[a][2];
        });
    }

    EigenEstimate
    GlobalStableStep::estimate(const unsigned int max_iterations)
    {
      const unsigned int n_dofs = 3 * state.nodes.n;
      inverse_sqrt_mass.resize(state.nodes.n);
      for (unsigned int i = 0; i < state.nodes.n; ++i)
        {
          const double m       = state.nodes.mass[i];
          inverse_sqrt_mass[i] = m > 0 ? 1 / std::sqrt(m) : 0.;
        }
      auto dot = [&](const std::vector<double> &a,
                     const std::vector<double> &b) {
        double s = 0;
        for (unsigned int k = 0; k < n_dofs; ++k)
          s += a[k] * b[k];
        return s;
      };
      // A fixed pseudo-random start (a linear congruential sequence): rich
      // in the short-wave content the top of the spectrum is made of, and
      // the same in every run and on every thread count.
      basis.resize(1);
      basis[0].resize(n_dofs);
      std::uint64_t seed = 0x9e3779b97f4a7c15ull;
      for (unsigned int k = 0; k < n_dofs; ++k)
        {
          seed        = seed * 6364136223846793005ull + 1442695040888963407ull;
          basis[0][k] = (inverse_sqrt_mass[k / 3] > 0) ?
                          double(seed >> 11) / double(1ull << 53) - 0.5 :
                          0.;
        }
      {
        const double norm = std::sqrt(dot(basis[0], basis[0]));
        if (!(norm > 0))
          return EigenEstimate();
        for (auto &q : basis[0])
          q /= norm;
      }
      u.resize(n_dofs);
      w.resize(n_dofs);
      std::vector<double> alpha, beta;
      EigenEstimate       result;
      for (unsigned int j = 0; j < max_iterations; ++j)
        {
          // w = M^-1/2 K M^-1/2 q_j.
          const auto &q = basis[j];
          for (unsigned int k = 0; k < n_dofs; ++k)
            u[k] = inverse_sqrt_mass[k / 3] * q[k];
          stiffness_product(u.data(), w.data());
          ++products;
          for (unsigned int k = 0; k < n_dofs; ++k)
            w[k] *= inverse_sqrt_mass[k / 3];
          alpha.push_back(dot(q, w));
          // Full reorthogonalisation (twice, classical Gram-Schmidt): the
          // basis is short, and without it the top Ritz value repeats.
          for (unsigned int pass = 0; pass < 2; ++pass)
            for (unsigned int i = 0; i <= j; ++i)
              {
                const double h = dot(basis[i], w);
                for (unsigned int k = 0; k < n_dofs; ++k)
                  w[k] -= h * basis[i][k];
              }
          const double b = std::sqrt(dot(w, w));

          // Ritz values of T_j: the largest and its residual b |s_last|.
          const unsigned int       m = alpha.size();
          LAPACKFullMatrix<double> T(m, m);
          for (unsigned int i = 0; i < m; ++i)
            {
              T(i, i) = alpha[i];
              if (i + 1 < m)
                T(i, i + 1) = T(i + 1, i) = beta[i];
            }
          Vector<double>     values;
          FullMatrix<double> vectors;
          T.compute_eigenvalues_symmetric(-std::numeric_limits<double>::max(),
                                          std::numeric_limits<double>::max(),
                                          0,
                                          values,
                                          vectors);
          unsigned int top = 0;
          for (unsigned int i = 1; i < values.size(); ++i)
            if (values[i] > values[top])
              top = i;
          result.ritz = values.size() > 0 ? values[top] : 0.;
          result.residual =
            values.size() > 0 ? b * std::abs(vectors(m - 1, top)) : 0.;
          result.iterations = m;
          // Converged to 1 % (the estimate is ritz + residual), or an
          // invariant subspace was found.
          if (b <= 1e-12 * std::abs(result.ritz) ||
              result.residual < 0.01 * result.ritz)
            break;
          beta.push_back(b);
          basis.emplace_back(n_dofs);
          for (unsigned int k = 0; k < n_dofs; ++k)
            basis.back()[k] = w[k] / b;
        }
      last = result;
      ++estimates;
      return result;
    }

    double
    GlobalStableStep::stable_step(const double dt_elements)
    {
      // A new estimate every 'interval' steps.  In between, the step
      // follows the element bound down: elements that deform stiffen, and
      // the stiffest one's bound is the guard.  Failed elements leave K
      // while their mass stays on the nodes: the frequencies can only fall
      // (Cauchy interlacing), so a failure needs no new estimate.  (A new
      // estimate whenever the bound fell by 5 % made one every third step
      // in a fracture scene, whose bound jumps as elements crack and fail.)
      if (fallen_back)
        return dt_elements;
      const bool due = estimates == 0 || since >= interval;
      if (due && dt_elements < std::numeric_limits<double>::max())
        {
          const EigenEstimate e = estimate();
          // The global step never below the element bound (Irons: the
          // assembled frequency is at most the stiffest element's).
          dt_global      = e.omega2() > 0 ?
                             std::max(dt_elements, 2 / std::sqrt(e.omega2())) :
                             dt_elements;
          dt_elements_at = dt_elements;
          since          = 0;
        }
      ++since;
      if (!(dt_elements < std::numeric_limits<double>::max()) ||
          dt_elements_at <= 0)
        return dt_elements;
      return std::max(dt_elements,
                      dt_global * std::min(1., dt_elements / dt_elements_at));
    }
  } // namespace Time
} // namespace shatter
