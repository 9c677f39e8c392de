/**
 * @file
 * The element pass: kinematics of a linear tetrahedron in the
 * updated-Lagrangian frame, the objective (Truesdell) stress update, and the
 * internal nodal forces and stable time step of each element.
 *
 * For element e with reference gradients g_a = dN_a/dX, nodes at x_{n+1}
 * and velocities v_{n+1/2} (constant over the step):
 *   F = sum_a x_a (x) g_a,  Fdot = sum_a v_a (x) g_a,
 *   F_{n+1/2} = F - dt/2 Fdot,  L = Fdot F_{n+1/2}^{-1},  D = sym L.
 * Because the motion is linear over the step, the incremental deformation
 * gradients from t_n to t_{n+1/2} and on to t_{n+1} are exactly
 *   A_1 = (I - dt/2 L)^{-1},   A_2 = I + dt/2 L.
 * The Truesdell rate is the Piola (Oldroyd) rate of the Cauchy stress, so
 * the stress is pushed forward by A_1, receives the constitutive increment
 * dt C:D in the mid-step configuration, and is pushed forward by A_2:
 *   sigma_{n+1} = P_{A_2}[ P_{A_1}[sigma_n] + dt C:D ],  P_A[s] = A s A^T / det
 * A. This is exact for rigid rotations (then L is the Cayley transform of the
 * rotation, skew, and D = 0) and second-order accurate otherwise; for simple
 * shear it reproduces sigma_11 = G gamma^2 exactly (doc/theory.md).
 */
#ifndef shatter_time_element_kernel_h
#define shatter_time_element_kernel_h

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <deal.II/physics/transformations.h>

#include <shatter/base/simd.h>
#include <shatter/material/hydrodynamic.h>
#include <shatter/state/state.h>

#include <cmath>
#include <limits>

namespace shatter
{
  namespace Time
  {

    using Material::LawResult;

    /** What an element pass over a chunk reports. */
    struct ElementResult
    {
      /** Smallest stable time step of an element [s] and that element. */
      double       dt_min     = std::numeric_limits<double>::max();
      unsigned int dt_element = dealii::numbers::invalid_unsigned_int;
      /** Increment of the internal (strain) energy over the step [J]. */
      double internal_work = 0;
      /** Internal energy of the elements that failed in this step [J]. */
      double eroded_internal = 0;
      /** Elements eroded by the time-step criterion in this step. */
      unsigned int eroded_by_time_step = 0;
      /** First element that inverted or produced a non-finite value. */
      unsigned int bad_element  = dealii::numbers::invalid_unsigned_int;
      double       bad_jacobian = 0;

      void
      merge(const ElementResult &o)
      {
        if (o.dt_min < dt_min)
          {
            dt_min     = o.dt_min;
            dt_element = o.dt_element;
          }
        internal_work += o.internal_work;
        eroded_internal += o.eroded_internal;
        eroded_by_time_step += o.eroded_by_time_step;
        if (bad_element == dealii::numbers::invalid_unsigned_int)
          {
            bad_element  = o.bad_element;
            bad_jacobian = o.bad_jacobian;
          }
      }
    };

    namespace Kernel
    {
      /** Elements per batch: one SIMD lane each (base/simd.h). */
      constexpr unsigned int width = Simd::width;

      /** A batch of doubles, one per element. */
      using Batch = Simd::Batch;

      /** Small fixed-size helpers, for doubles and batches alike. */
      template <typename T>
      DEAL_II_ALWAYS_INLINE inline void
      cross(const T *a, const T *b, T *c)
      {
        c[0] = a[1] * b[2] - a[2] * b[1];
        c[1] = a[2] * b[0] - a[0] * b[2];
        c[2] = a[0] * b[1] - a[1] * b[0];
      }

      /**
       * Gradients of the shape functions of a tetrahedron with edge vectors
       * e_k = x_k - x_0 (k = 1..3), scaled by six times the signed volume:
       * c_k = 6 V grad N_k (k = 1..3) are e_2 x e_3, e_3 x e_1, e_1 x e_2,
       * and 6 V = e_1 . (e_2 x e_3).  Returns 6 V.
       */
      template <typename T>
      DEAL_II_ALWAYS_INLINE inline T
      scaled_gradients(const T (&e)[3][3], T (&c)[3][3])
      {
        cross(e[1], e[2], c[0]);
        cross(e[2], e[0], c[1]);
        cross(e[0], e[1], c[2]);
        return e[0][0] * c[0][0] + e[0][1] * c[0][1] + e[0][2] * c[0][2];
      }

      /** Entry (i, j) of a symmetric tensor in deal.II's unrolled order. */
      template <typename T>
      DEAL_II_ALWAYS_INLINE inline const T &
      sym(const T *s, const unsigned int i, const unsigned int j)
      {
        constexpr unsigned int index[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};
        return s[index[i][j]];
      }

      /**
       * Piola push-forward s <- A s A^T / det A of a symmetric s, given
       * r = 1 / det A.
       */
      template <typename T>
      DEAL_II_ALWAYS_INLINE inline void
      push_forward(const T (&A)[3][3], const T r, T *s)
      {
        T As[3][3];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            As[i][j] = A[i][0] * sym(s, 0, j) + A[i][1] * sym(s, 1, j) +
                       A[i][2] * sym(s, 2, j);
        auto t = [&](const unsigned int i, const unsigned int j) {
          return r *
                 (As[i][0] * A[j][0] + As[i][1] * A[j][1] + As[i][2] * A[j][2]);
        };
        const T s0 = t(0, 0), s1 = t(1, 1), s2 = t(2, 2), s3 = t(0, 1),
                s4 = t(0, 2), s5 = t(1, 2);
        s[0] = s0;
        s[1] = s1;
        s[2] = s2;
        s[3] = s3;
        s[4] = s4;
        s[5] = s5;
      }

      /** Inverse of a 3x3 matrix by cofactors; returns the determinant. */
      template <typename T>
      DEAL_II_ALWAYS_INLINE inline T
      invert(const T (&B)[3][3], T (&Binv)[3][3])
      {
        const T c00 = B[1][1] * B[2][2] - B[1][2] * B[2][1];
        const T c01 = B[1][2] * B[2][0] - B[1][0] * B[2][2];
        const T c02 = B[1][0] * B[2][1] - B[1][1] * B[2][0];
        const T det = B[0][0] * c00 + B[0][1] * c01 + B[0][2] * c02;
        const T r   = 1.0 / det;
        Binv[0][0]  = r * c00;
        Binv[1][0]  = r * c01;
        Binv[2][0]  = r * c02;
        Binv[0][1]  = r * (B[0][2] * B[2][1] - B[0][1] * B[2][2]);
        Binv[1][1]  = r * (B[0][0] * B[2][2] - B[0][2] * B[2][0]);
        Binv[2][1]  = r * (B[0][1] * B[2][0] - B[0][0] * B[2][1]);
        Binv[0][2]  = r * (B[0][1] * B[1][2] - B[0][2] * B[1][1]);
        Binv[1][2]  = r * (B[0][2] * B[1][0] - B[0][0] * B[1][2]);
        Binv[2][2]  = r * (B[0][0] * B[1][1] - B[0][1] * B[1][0]);
        return det;
      }

      /** Determinant of a 3x3 matrix. */
      template <typename T>
      DEAL_II_ALWAYS_INLINE inline T
      determinant(const T (&A)[3][3])
      {
        return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) +
               A[0][1] * (A[1][2] * A[2][0] - A[1][0] * A[2][2]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
      }
    } // namespace Kernel

    /**
     * Run the element pass over [begin, end) with the constitutive law
     * @p law (inlined: one instantiation per law is one kernel variant).
     *
     * The elements are processed in batches of Kernel::width, the
     * kinematics of a batch in SIMD lanes; the law is called per element.
     * The gradients are computed from the current vertex positions (edge
     * vectors and their cross products), which is cheaper than going through
     * F and the stored reference gradients and gives the same F: the
     * reference gradients from FEValues are checked against the same formula
     * at set-up (state/setup.cc).
     */
    template <class Law>
    void
    element_kernel(const unsigned int             begin,
                   const unsigned int             end,
                   const double                   dt,
                   const Law                     &law,
                   const double *DEAL_II_RESTRICT x,
                   const double *DEAL_II_RESTRICT v,
                   double *DEAL_II_RESTRICT       force,
                   State::Elements               &elements,
                   ElementResult                 &result)
    {
      using Kernel::Batch;
      using Kernel::cross;
      using Kernel::determinant;
      using Kernel::invert;
      using Kernel::push_forward;
      using Kernel::scaled_gradients;
      using Kernel::sym;
      using Kernel::width;
      using B            = Batch;
      constexpr auto W   = width;
      const double   hdt = 0.5 * dt;
      // Largest (omega_e / 2)^2 = 1 / dt_e^2: no square root per element.
      double       rate2_max     = 0;
      unsigned int rate2_element = dealii::numbers::invalid_unsigned_int;

      for (unsigned int e0 = begin; e0 < end; e0 += W)
        {
          // Lanes past the end repeat the last element; nothing of them is
          // written back.
          const unsigned int n_lanes = std::min(W, end - e0);
          unsigned int       node[4][W];
          for (unsigned int l = 0; l < W; ++l)
            {
              const auto &n = elements.nodes[e0 + std::min(l, n_lanes - 1)];
              for (unsigned int a = 0; a < 4; ++a)
                node[a][l] = 3 * n[a];
            }

          // Edge vectors at t_{n+1} and t_{n+1/2}, relative velocities.
          B ex[3][3], em[3][3], dv[3][3];
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int l = 0; l < W; ++l)
                {
                  dv[k][i][l] = v[node[k + 1][l] + i] - v[node[0][l] + i];
                  ex[k][i][l] = x[node[k + 1][l] + i] - x[node[0][l] + i];
                }
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int i = 0; i < 3; ++i)
              em[k][i] = ex[k][i] - hdt * dv[k][i];

          // Mid-step gradients and L = sum_a v_a (x) grad N_a.
          B       cm[3][3], cx[3][3];
          const B six_V_mid = scaled_gradients(em, cm);
          const B six_V     = scaled_gradients(ex, cx);
          B       r6V0;
          for (unsigned int l = 0; l < W; ++l)
            r6V0[l] =
              elements.inverse_six_volume0[e0 + std::min(l, n_lanes - 1)];
          const B J     = six_V * r6V0;
          const B J_mid = six_V_mid * r6V0;

          // Failed elements are out of the continuum; an active element
          // that inverted stops the run (Simulator::check_element_result).
          bool good[W];
          for (unsigned int l = 0; l < W; ++l)
            {
              const bool active = l < n_lanes && law.active(e0 + l);
              good[l] =
                active && J[l] > elements.erosion_min_ratio && J_mid[l] > 0;
              // With erosion by time step or by compression, an element
              // that inverts in one step (its step went to zero) or is
              // compressed below 'Erosion volume ratio' is eroded.
              // Cracked brittle material that inverts is eroded always.
              if (active && !good[l] &&
                  (elements.erosion_rate2 <
                     std::numeric_limits<double>::infinity() ||
                   elements.erosion_min_ratio > 0 ||
                   law.cracked_element(e0 + l)) &&
                  law.erode(e0 + l, result.eroded_internal))
                {
                  ++result.eroded_by_time_step;
                  continue;
                }
              if (active && !good[l] &&
                  result.bad_element == dealii::numbers::invalid_unsigned_int)
                {
                  result.bad_element  = e0 + l;
                  result.bad_jacobian = J[l];
                }
            }

          const B r_mid = 1.0 / six_V_mid;
          B       L[3][3];
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              L[i][j] = r_mid * (dv[0][i] * cm[0][j] + dv[1][i] * cm[1][j] +
                                 dv[2][i] * cm[2][j]);

          // Incremental deformation gradients A_1 = (I - dt/2 L)^{-1},
          // A_2 = I + dt/2 L, see the file documentation.
          B I_minus_h[3][3], A1[3][3], A2[3][3];
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              {
                const B h       = hdt * L[i][j];
                I_minus_h[i][j] = (i == j ? 1.0 : 0.0) - h;
                A2[i][j]        = (i == j ? 1.0 : 0.0) + h;
              }
          const B det_I_minus_h = invert(I_minus_h, A1);
          const B det_A2        = determinant(A2);

          // The tensor the law transports (Cauchy stress, or the effective
          // deviator of the hydrodynamic model), pushed to t_{n+1/2}.
          B s[6];
          for (unsigned int l = 0; l < W; ++l)
            {
              const double *t = law.transported(e0 + std::min(l, n_lanes - 1));
              for (unsigned int k = 0; k < 6; ++k)
                s[k][l] = t[k];
            }
          push_forward(A1, det_I_minus_h, s);

          const B   D[6] = {L[0][0],
                            L[1][1],
                            L[2][2],
                            0.5 * (L[0][1] + L[1][0]),
                            0.5 * (L[0][2] + L[2][0]),
                            0.5 * (L[1][2] + L[2][1])};
          B         fs[6];
          LawResult mod[W];
          if constexpr (Law::batched)
            {
              // The law on all lanes at once (its transcendental functions
              // in SIMD too); it reads and writes only the good lanes.
              unsigned int idx[W];
              for (unsigned int l = 0; l < W; ++l)
                idx[l] = e0 + std::min(l, n_lanes - 1);
              B work =
                law.update(idx, good, s, D, dt, J_mid, six_V_mid * (1. / 6));
              push_forward(A2, 1.0 / det_A2, s);
              const auto r = law.finish(idx,
                                        good,
                                        s,
                                        J,
                                        six_V,
                                        D[0] + D[1] + D[2],
                                        dt,
                                        fs,
                                        work,
                                        result.eroded_internal,
                                        L,
                                        cx);
              for (unsigned int l = 0; l < W; ++l)
                if (good[l])
                  {
                    const unsigned int e  = e0 + l;
                    double            *te = law.transported(e);
                    for (unsigned int k = 0; k < 6; ++k)
                      te[k] = s[k][l];
                    mod[l] = {r.lambda[l], r.two_mu[l], r.rate_factor[l]};
                    elements.jacobian[e] = J[l];
                    result.internal_work += work[l];
                  }
                else
                  for (unsigned int k = 0; k < 6; ++k)
                    fs[k][l] = 0;
            }
          else
            {
              // The constitutive increment in the mid-step configuration.
              double work[W];
              for (unsigned int l = 0; l < n_lanes; ++l)
                if (good[l])
                  {
                    dealii::SymmetricTensor<2, 3> Dl, t;
                    for (unsigned int k = 0; k < 6; ++k)
                      {
                        Dl.access_raw_entry(k) = D[k][l];
                        t.access_raw_entry(k)  = s[k][l];
                      }
                    work[l] =
                      law.update(e0 + l, t, Dl, dt, J_mid[l], six_V_mid[l] / 6);
                    for (unsigned int k = 0; k < 6; ++k)
                      s[k][l] = t.access_raw_entry(k);
                  }

              push_forward(A2, 1.0 / det_A2, s);

              // The law finishes the step (EOS, viscosity, damage, failure) and
              // gives the stress of the internal forces.
              for (unsigned int l = 0; l < W; ++l)
                if (good[l])
                  {
                    const unsigned int e = e0 + l;
                    double             t[6], sf[6];
                    for (unsigned int k = 0; k < 6; ++k)
                      t[k] = s[k][l];
                    mod[l]     = law.finish(e,
                                        t,
                                        J[l],
                                        six_V[l],
                                        D[0][l] + D[1][l] + D[2][l],
                                        dt,
                                        sf,
                                        work[l],
                                        result.eroded_internal);
                    double *te = law.transported(e);
                    for (unsigned int k = 0; k < 6; ++k)
                      {
                        te[k]    = t[k];
                        fs[k][l] = sf[k];
                      }
                    elements.jacobian[e] = J[l];
                    result.internal_work += work[l];
                  }
                else
                  for (unsigned int k = 0; k < 6; ++k)
                    fs[k][l] = 0;
            }

          // Internal forces f_a = V sigma grad N_a = sigma c_a / 6 at t_{n+1}.
          B f[4][3], c0[3];
          for (unsigned int i = 0; i < 3; ++i)
            {
              c0[i]   = -(cx[0][i] + cx[1][i] + cx[2][i]);
              f[0][i] = B{};
            }
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int i = 0; i < 3; ++i)
              {
                f[k + 1][i] = (1.0 / 6) * (sym(fs, i, 0) * cx[k][0] +
                                           sym(fs, i, 1) * cx[k][1] +
                                           sym(fs, i, 2) * cx[k][2]);
                f[0][i] -= f[k + 1][i];
              }

          // Stable time step: the largest eigenfrequency of the element with
          // lumped mass is bounded by
          //   omega^2 <= 4/rho (lambda+ tr G + 2 mu gmax(G)),
          //   G = sum_a grad N_a (x) grad N_a,
          // with gmax(G) <= tr G / 3 + sqrt(2/3) |dev G|; by Irons' theorem
          // dt <= 2 / omega_max of every element is stable for the mesh
          // (doc/theory.md).  Here in terms of Gs = (6V)^2 G.
          B Gs[6] = {c0[0] * c0[0],
                     c0[1] * c0[1],
                     c0[2] * c0[2],
                     c0[0] * c0[1],
                     c0[0] * c0[2],
                     c0[1] * c0[2]};
          for (unsigned int k = 0; k < 3; ++k)
            {
              Gs[0] += cx[k][0] * cx[k][0];
              Gs[1] += cx[k][1] * cx[k][1];
              Gs[2] += cx[k][2] * cx[k][2];
              Gs[3] += cx[k][0] * cx[k][1];
              Gs[4] += cx[k][0] * cx[k][2];
              Gs[5] += cx[k][1] * cx[k][2];
            }
          const B tr   = Gs[0] + Gs[1] + Gs[2];
          const B m    = tr / 3;
          const B dev2 = (Gs[0] - m) * (Gs[0] - m) + (Gs[1] - m) * (Gs[1] - m) +
                         (Gs[2] - m) * (Gs[2] - m) +
                         2 * (Gs[3] * Gs[3] + Gs[4] * Gs[4] + Gs[5] * Gs[5]);

          // Scatter, lane by lane (elements of a batch may share nodes).
          for (unsigned int l = 0; l < n_lanes; ++l)
            if (good[l])
              {
                for (unsigned int a = 0; a < 4; ++a)
                  {
                    double *fa = force + node[a][l];
                    for (unsigned int i = 0; i < 3; ++i)
                      fa[i] += f[a][i][l];
                  }
                const double gmax  = m[l] + std::sqrt((2.0 / 3) * dev2[l]);
                double       rate2 = mod[l].rate_factor *
                               (mod[l].lambda * tr[l] + mod[l].two_mu * gmax) /
                               (six_V[l] * six_V[l]);
                // Selective mass scaling: the element's inertia is scaled.
                if (!elements.inertia_scale.empty())
                  rate2 /= elements.inertia_scale[e0 + l];
                if (!elements.rate2.empty())
                  elements.rate2[e0 + l] = rate2;
                if (!elements.tangent.empty())
                  {
                    elements.tangent[2 * (e0 + l)] =
                      mod[l].rate_factor * mod[l].lambda;
                    elements.tangent[2 * (e0 + l) + 1] =
                      mod[l].rate_factor * mod[l].two_mu;
                  }
                // Erosion by time step (LS-DYNA ERODE/DTMIN): an element
                // crushed until its step is a small fraction of the initial
                // one fails (only where the material can fail).
                if ((rate2 > elements.erosion_rate2 ||
                     (rate2 > elements.crack_erosion_rate2 &&
                      law.fully_cracked(e0 + l))) &&
                    law.erode(e0 + l, result.eroded_internal))
                  {
                    ++result.eroded_by_time_step;
                    continue;
                  }
                if (rate2 > rate2_max)
                  {
                    rate2_max     = rate2;
                    rate2_element = e0 + l;
                  }
              }
        }
      if (rate2_max > 0 && 1 / std::sqrt(rate2_max) < result.dt_min)
        {
          result.dt_min     = 1 / std::sqrt(rate2_max);
          result.dt_element = rate2_element;
        }
    }
  } // namespace Time
} // namespace shatter

#endif
