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
 *   sigma_{n+1} = P_{A_2}[ P_{A_1}[sigma_n] + dt C:D ],  P_A[s] = A s A^T / det A.
 * This is exact for rigid rotations (then L is the Cayley transform of the
 * rotation, skew, and D = 0) and second-order accurate otherwise; for simple
 * shear it reproduces sigma_11 = G gamma^2 exactly (doc/theory.md).
 */
#ifndef shatter_time_element_kernel_h
#define shatter_time_element_kernel_h

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/physics/transformations.h>

#include <shatter/state/state.h>

#include <cmath>
#include <limits>

namespace shatter
{
  namespace Time
  {
    using namespace dealii;

    /** What an element pass over a chunk reports. */
    struct ElementResult
    {
      /** Smallest stable time step of an element [s] and that element. */
      double       dt_min     = std::numeric_limits<double>::max();
      unsigned int dt_element = numbers::invalid_unsigned_int;
      /** Increment of the internal (strain) energy over the step [J]. */
      double internal_work = 0;
      /** First element that inverted or produced a non-finite value. */
      unsigned int bad_element = numbers::invalid_unsigned_int;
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
        if (bad_element == numbers::invalid_unsigned_int)
          {
            bad_element  = o.bad_element;
            bad_jacobian = o.bad_jacobian;
          }
      }
    };

    /**
     * Run the element pass over [begin, end) with the constitutive law
     * @p law (inlined: one instantiation per law is one kernel variant).
     */
    template <class Law>
    void
    element_kernel(const unsigned int begin,
                   const unsigned int end,
                   const double       dt,
                   const Law &        law,
                   const double *DEAL_II_RESTRICT x,
                   const double *DEAL_II_RESTRICT v,
                   State::Elements &              elements,
                   ElementResult &                result)
    {
      const Tensor<2, 3> I = unit_symmetric_tensor<3>();
      for (unsigned int e = begin; e < end; ++e)
        {
          const auto &  n = elements.nodes[e];
          const double *g = &elements.grad0[12 * e];

          Tensor<2, 3> F, Fdot;
          for (unsigned int a = 0; a < 4; ++a)
            {
              const double *xa = x + 3 * n[a];
              const double *va = v + 3 * n[a];
              for (unsigned int i = 0; i < 3; ++i)
                for (unsigned int j = 0; j < 3; ++j)
                  {
                    F[i][j] += xa[i] * g[3 * a + j];
                    Fdot[i][j] += va[i] * g[3 * a + j];
                  }
            }
          const Tensor<2, 3> F_mid = F - (0.5 * dt) * Fdot;
          const double       J     = determinant(F);
          const double       J_mid = determinant(F_mid);
          if (!(J > 0 && J_mid > 0))
            {
              if (result.bad_element == numbers::invalid_unsigned_int)
                {
                  result.bad_element  = e;
                  result.bad_jacobian = J;
                }
              continue;
            }

          const Tensor<2, 3> L  = Fdot * invert(F_mid);
          const Tensor<2, 3> h  = (0.5 * dt) * L;
          const Tensor<2, 3> A1 = invert(I - h);
          const Tensor<2, 3> A2 = I + h;
          const SymmetricTensor<2, 3> D = symmetrize(L);

          double *              s = &elements.stress[6 * e];
          SymmetricTensor<2, 3> sigma;
          for (unsigned int k = 0; k < 6; ++k)
            sigma.access_raw_entry(k) = s[k];

          sigma = Physics::Transformations::Piola::push_forward(sigma, A1);
          const SymmetricTensor<2, 3> sigma_before = sigma;
          law.update(e, sigma, D, dt, J_mid);
          const double V0 = elements.volume0[e];
          result.internal_work +=
            0.5 * dt * J_mid * V0 * ((sigma_before + sigma) * D);
          sigma = Physics::Transformations::Piola::push_forward(sigma, A2);

          for (unsigned int k = 0; k < 6; ++k)
            s[k] = sigma.access_raw_entry(k);
          elements.jacobian[e] = J;

          // Internal forces f_a = V sigma grad_x N_a, grad_x N_a = F^{-T} g_a.
          const Tensor<2, 3> Finv  = invert(F);
          const double       V     = J * V0;
          double *           f     = &elements.force[12 * e];
          double             g2max = 0;
          for (unsigned int a = 0; a < 4; ++a)
            {
              Tensor<1, 3> gx;
              for (unsigned int i = 0; i < 3; ++i)
                for (unsigned int k = 0; k < 3; ++k)
                  gx[i] += Finv[k][i] * g[3 * a + k];
              g2max = std::max(g2max, gx.norm_square());
              const Tensor<1, 3> fa = V * (sigma * gx);
              for (unsigned int i = 0; i < 3; ++i)
                f[3 * a + i] = fa[i];
            }
          // |grad N_a| = 1 / (altitude from vertex a): the smallest altitude
          // is the characteristic length of the tetrahedron.
          const double dt_e =
            1.0 / std::sqrt(g2max * law.wave_speed_squared(e, J));
          if (dt_e < result.dt_min)
            {
              result.dt_min     = dt_e;
              result.dt_element = e;
            }
        }
    }
  } // namespace Time
} // namespace shatter

#endif
