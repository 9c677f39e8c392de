/**
 * @file
 * The paper's continuum-damage hydrodynamic model (section 3.4.2, eqs. 5-8):
 *   sigma_bar = sigma / (1 - phi) = s_bar - p I,
 *   s_bar^{nabla T} = 2 G D_D^e            (Truesdell rate, J2 return mapping),
 *   sigma_y = (A + B eps_p^n)(1 + C ln eps_dot*)(1 - T*^m)   (Johnson-Cook),
 *   rho c T_dot = eta s_bar : D_D^p        (eq. 6),
 *   e_dot = (sigma_D : D - (p + q) tr D) / rho   (eq. 7),
 *   p = (1 - Gamma_0 mu / 2) p_H(mu) + Gamma_0 rho_0 e   (eq. 8),
 * with the von Neumann-Richtmyer viscosity q, Lemaitre damage, Johnson-Cook
 * fracture and a brittle tensile criterion.  doc/theory.md section 7 has
 * the details and the choices made where the paper is silent.
 */
#ifndef shatter_material_hydrodynamic_h
#define shatter_material_hydrodynamic_h

#include <deal.II/base/symmetric_tensor.h>

#include <shatter/material/material_parameters.h>
#include <shatter/state/state.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace shatter
{
  namespace Material
  {
    using namespace dealii;

    /** Pointers to the per-element state of the hydrodynamic model. */
    struct HydroState
    {
      double *       deviator;       ///< s_bar, 6 per element [Pa]
      double *       pressure;       ///< p (EOS part, without q) [Pa]
      double *       energy;         ///< specific internal energy e [J/kg]
      double *       plastic_strain; ///< eps_p [-]
      double *       yield_stress;   ///< static flow stress [Pa]
      double *       plastic_rate;   ///< of the last plastic step [1/s]
      double *       temperature;    ///< T [K]
      double *       damage;         ///< phi (Lemaitre) [-]
      double *       fracture;       ///< Johnson-Cook damage sum [-]
      double *       strength;       ///< brittle strength per element [Pa]
      std::uint8_t * failed;         ///< 1 when the element has failed
      double *       stress;         ///< Cauchy stress for output [Pa]
      const double * volume0;        ///< V_0 [m^3]
      const double * jacobian;       ///< J_n before this step's update [-]
      double *       jacobian_eos;   ///< J of the EOS (nodal average or J) [-]
      /** Nodal volume ratios for averaged nodal pressure, or nullptr. */
      const double *                      nodal_ratio;
      /** Per node: its set of unfailed elements changed (nodal pressure). */
      const std::uint8_t *                nodal_changed;
      const std::array<unsigned int, 4> * nodes;
    };

    /** What the element kernel gets back from the law after a step. */
    struct LawResult
    {
      /** lambda+/rho and 2 mu / rho [m^2/s^2]. */
      double lambda, two_mu;
      /** Factor on the squared element frequency (viscosity) [-]. */
      double rate_factor;
    };

    /**
     * The hydrodynamic law; the template flags are the kernel variants
     * (plasticity, Mie-Grueneisen EOS), the rest are run-time switches whose
     * branches are the same for every element of a body.
     */
    template <bool plastic, bool mie_gruneisen>
    class Hydrodynamic
    {
    public:
      Hydrodynamic(const MaterialParameters &p, const HydroState &state)
        : st(state)
        , rho0(p.density)
        , G(p.shear_modulus())
        , K(p.bulk_modulus())
        , E(p.youngs_modulus)
        , nu(p.poissons_ratio)
        , jc(p.johnson_cook)
        , th(p.thermal_parameters)
        , mg(p.mie_gruneisen)
        , visc(p.viscosity_parameters)
        , lem(p.lemaitre_parameters)
        , jcf(p.jc_fracture_parameters)
        , brit(p.brittle_parameters)
        , thermal(p.thermal)
        , viscous(p.viscosity)
        , lemaitre(p.lemaitre)
        , jc_fracture(p.jc_fracture)
        , brittle(p.brittle)
      {}

      /** The tensor the Truesdell push-forward transports: s_bar. */
      DEAL_II_ALWAYS_INLINE double *
      transported(const unsigned int e) const
      {
        return st.deviator + 6 * e;
      }

      /** Failed elements are removed from the continuum. */
      DEAL_II_ALWAYS_INLINE bool
      active(const unsigned int e) const
      {
        return st.failed[e] == 0;
      }

      /**
       * Johnson-Cook flow stress and its derivative in d eps_p; @p static_stress
       * is the flow stress at the reference rate, (A + B eps^n)(1 - T*^m).
       */
      DEAL_II_ALWAYS_INLINE void
      flow_stress(const double eps,
                  const double rate,
                  const double T,
                  double &     sigma_y,
                  double &     d_eps,
                  double &     d_rate,
                  double &     d_T,
                  double &     static_stress) const
      {
        // One power per term: d/deps eps^n = n eps^n / eps.  exp(n log x)
        // rather than pow(): glibc's correctly rounded pow() took 39 % of
        // the full kernel; this is within a few ulp.
        const double eps_n     = eps > 0 ? std::exp(jc.n * std::log(eps)) : 0;
        const double hardening = jc.A + jc.B * eps_n;
        const double d_hard    = eps > 0 ? jc.B * jc.n * eps_n / eps : 0;
        const double r = rate / jc.reference_strain_rate;
        // Below the reference rate the rate term is 1 (no softening).
        const double rate_term = r > 1 ? 1 + jc.C * std::log(r) : 1;
        const double d_rate_term = r > 1 ? jc.C / rate : 0;
        double       thermal_term = 1, d_thermal = 0;
        if (thermal)
          {
            const double span = th.melting_temperature - th.initial_temperature;
            const double Ts   = std::clamp((T - th.initial_temperature) / span, 0., 1.);
            const double Ts_m = Ts > 0 ? std::exp(jc.m * std::log(Ts)) : 0;
            thermal_term      = 1 - Ts_m;
            d_thermal         = Ts > 0 && Ts < 1 ? -jc.m * Ts_m / Ts / span : 0;
          }
        static_stress = hardening * thermal_term;
        sigma_y       = static_stress * rate_term;
        d_eps         = d_hard * rate_term * thermal_term;
        d_rate        = hardening * d_rate_term * thermal_term;
        d_T           = hardening * rate_term * d_thermal;
      }

      /**
       * Plastic multiplier of the radial return: solves
       *   g(x) = q_trial - 3 G x - sigma_y(eps + x, x / dt, T(x)) = 0,
       *   T(x) = T_n + eta (q_trial - 3 G x) x / (rho c),
       * by Newton's method safeguarded by bisection on [0, q_trial / 3G].
       * Rate and heating are thereby consistent with the return.
       */
      double
      plastic_increment(const double q_trial,
                        const double eps,
                        const double T,
                        const double rho,
                        const double dt,
                        const double static_yield,
                        const double last_rate,
                        double &     static_yield_new) const
      {
        const double k  = thermal ? th.taylor_quinney / (rho * th.specific_heat) : 0;
        double       lo = 0, hi = q_trial / (3 * G), x = 0;
        // Start from the last plastic step's rate (it changes little from
        // step to step: 6 Newton iterations on average became about 3 on
        // the full-kernel benchmark), else from the return of the static
        // flow stress kept from the last plastic step with its hardening
        // slope n (sigma_y - A) / eps: no power needed.
        if (last_rate > 0 && dt > 0 && last_rate * dt < hi)
          x = last_rate * dt;
        else
          {
            const double d_eps = eps > 0 ? jc.n * std::max(static_yield - jc.A, 0.) / eps : 0;
            x = std::clamp((q_trial - static_yield) / (3 * G + d_eps), 0., hi);
          }
        for (unsigned int it = 0; it < 50; ++it)
          {
            const double Tx = T + k * (q_trial - 3 * G * x) * x;
            double       sy, d_eps, d_rate, d_T;
            flow_stress(eps + x, dt > 0 ? x / dt : 0, Tx, sy, d_eps, d_rate, d_T,
                        static_yield_new);
            const double g = q_trial - 3 * G * x - sy;
            // The static flow stress at the returned state comes with the
            // last evaluation (eps + x, T(x)): no evaluation after.
            if (std::abs(g) <= 1e-10 * q_trial)
              return x;
            if (g > 0)
              lo = x;
            else
              hi = x;
            const double dg =
              -3 * G - d_eps - (dt > 0 ? d_rate / dt : 0) -
              d_T * k * (q_trial - 6 * G * x);
            double next = dg < 0 ? x - g / dg : 0.5 * (lo + hi);
            if (!(next > lo && next < hi))
              next = 0.5 * (lo + hi);
            x = next;
          }
        {
          double sy, d_eps, d_rate, d_T;
          flow_stress(eps + x, dt > 0 ? x / dt : 0, T + k * (q_trial - 3 * G * x) * x, sy,
                      d_eps, d_rate, d_T, static_yield_new);
        }
        return x;
      }

      /**
       * The constitutive increment in the mid-step configuration: @p t is
       * P_{A_1}[s_bar_n] on entry and s_bar at the end of the step (before
       * the last push-forward) on exit.  Returns the deviatoric work
       * (1 - phi) s_bar : D_D V dt, trapezoidal.
       */
      DEAL_II_ALWAYS_INLINE double
      update(const unsigned int           e,
             SymmetricTensor<2, 3> &      t,
             const SymmetricTensor<2, 3> &D,
             const double                 dt,
             const double                 J_mid,
             const double                 V_mid) const
      {
        // The Truesdell transport of a deviator has a trace: drop it, the
        // pressure is a state function (EOS).
        const SymmetricTensor<2, 3> before = deviator(t);
        const SymmetricTensor<2, 3> D_dev  = deviator(D);
        SymmetricTensor<2, 3>       s      = before + (2 * G * dt) * D_dev;
        double                      d_eps  = 0;
        if constexpr (plastic)
          {
            const double q_trial = std::sqrt(1.5 * (s * s));
            const double rho     = rho0 / J_mid;
            // The static flow stress changes only in plastic steps: it is
            // kept per element, so elastic elements need no pow().
            if (q_trial > st.yield_stress[e])
              {
                double static_yield_new = 0;
                d_eps = plastic_increment(q_trial,
                                          st.plastic_strain[e],
                                          thermal ? st.temperature[e] :
                                                    th.initial_temperature,
                                          rho,
                                          dt,
                                          st.yield_stress[e],
                                          st.plastic_rate[e],
                                          static_yield_new);
                st.plastic_rate[e] = dt > 0 ? d_eps / dt : 0;
                const double q_new = q_trial - 3 * G * d_eps;
                s *= q_new / q_trial;
                st.plastic_strain[e] += d_eps;
                if (thermal)
                  // eq. 6: rho c dT = eta s : D_D^p dt = eta sigma_y d eps_p.
                  st.temperature[e] +=
                    th.taylor_quinney * q_new * d_eps / (rho * th.specific_heat);
                damage_growth(e, s, q_new, d_eps, dt);
                st.yield_stress[e] = static_yield_new;
              }
          }
        t = s;
        const double phi = lemaitre ? st.damage[e] : 0;
        return (1 - phi) * 0.5 * ((before + s) * D_dev) * dt * V_mid;
      }

      /** Lemaitre damage and Johnson-Cook fracture sum for a plastic step. */
      DEAL_II_ALWAYS_INLINE void
      damage_growth(const unsigned int           e,
                    const SymmetricTensor<2, 3> &s,
                    const double                 q,
                    const double                 d_eps,
                    const double                 dt) const
      {
        (void)s;
        if (!(lemaitre || jc_fracture) || !(q > 0))
          return;
        // Triaxiality with the pressure of the previous step.
        const double eta = -st.pressure[e] / q;
        if (lemaitre && st.plastic_strain[e] > lem.threshold_plastic_strain)
          {
            const double R =
              2. / 3 * (1 + nu) + 3 * (1 - 2 * nu) * eta * eta;
            const double Y = q * q * R / (2 * E);
            st.damage[e] += std::pow(Y / lem.S, lem.exponent) * d_eps;
          }
        if (jc_fracture)
          {
            const double rate = dt > 0 ? d_eps / dt / jc.reference_strain_rate : 0;
            double       Ts   = 0;
            if (thermal)
              Ts = std::clamp((st.temperature[e] - th.initial_temperature) /
                                (th.melting_temperature - th.initial_temperature),
                              0.,
                              1.);
            const double eps_f =
              (jcf.D[0] + jcf.D[1] * std::exp(jcf.D[2] * eta)) *
              (1 + jcf.D[3] * std::log(std::max(rate, 1.))) * (1 + jcf.D[4] * Ts);
            st.fracture[e] += d_eps / std::max(eps_f, 1e-12);
          }
      }

      /** Hugoniot pressure of the linear U_s-u_p fit and its derivative. */
      DEAL_II_ALWAYS_INLINE void
      hugoniot(const double mu, double &pH, double &dpH) const
      {
        const double k = rho0 * mg.c0 * mg.c0;
        if (mu <= 0)
          {
            pH  = k * mu;
            dpH = k;
            return;
          }
        // Keep away from the pole of the fit at mu = 1 / (s - 1).
        const double d = std::max(1 - (mg.s - 1) * mu, 0.05);
        pH             = k * mu * (1 + mu) / (d * d);
        dpH            = k * ((1 + 2 * mu) * d + 2 * (mg.s - 1) * mu * (1 + mu)) /
              (d * d * d);
      }

      /**
       * After the last push-forward: the deviator is made deviatoric and
       * stored, the pressure follows from the EOS with the time-centred
       * energy equation (eq. 7), the viscosity q is added, the failure
       * criteria are checked, and @p force_stress receives
       * (1 - phi) s_bar - (p + q) I.  Adds the volumetric work to @p work.
       */
      DEAL_II_ALWAYS_INLINE LawResult
      finish(const unsigned int e,
             double *           t,
             const double       J,
             const double       six_V,
             const double       trD,
             const double,
             double *           force_stress,
             double &           work,
             double &           eroded) const
      {
        SymmetricTensor<2, 3> s;
        for (unsigned int k = 0; k < 6; ++k)
          s.access_raw_entry(k) = t[k];
        s = deviator(s);
        for (unsigned int k = 0; k < 6; ++k)
          t[k] = s.access_raw_entry(k);

        const double V0  = st.volume0[e];
        const double M   = rho0 * V0;
        // Averaged nodal pressure: the volume ratio of the EOS is the mean
        // of the nodal ones (doc/theory.md section 7).
        double J_eos = J;
        if (st.nodal_ratio)
          {
            const auto &n = st.nodes[e];
            J_eos         = 0.25 * (st.nodal_ratio[n[0]] + st.nodal_ratio[n[1]] +
                              st.nodal_ratio[n[2]] + st.nodal_ratio[n[3]]);
          }
        const double V = six_V / 6;
        // The work increment of the energy equation: the change of J_eos.
        // In a step where a neighbour failed and left the nodal averages,
        // J_eos jumps without any motion; the work of that step is then the
        // element's own volume change, the one its nodal forces -(p + q)
        // dV/dx work on (doc/theory.md section 7).  Booking the jump created
        // 1e4 J in 0.6 us in a 2 km/s copper-on-steel impact with erosion.
        double dV = (J_eos - st.jacobian_eos[e]) * V0;
        if (st.nodal_ratio)
          {
            const auto &n = st.nodes[e];
            if (st.nodal_changed[n[0]] | st.nodal_changed[n[1]] |
                st.nodal_changed[n[2]] | st.nodal_changed[n[3]])
              dV = (J - st.jacobian[e]) * V0;
          }
        st.jacobian_eos[e] = J_eos;
        const double rho = rho0 / J_eos;
        const double mu  = 1 / J_eos - 1;

        // Bulk modulus of the current state, for q and the time step.
        double a, b, K_now;
        if constexpr (mie_gruneisen)
          {
            double pH, dpH;
            hugoniot(mu, pH, dpH);
            a = (1 - 0.5 * mg.gamma0 * mu) * pH;
            b = mg.gamma0 * rho0;
            const double dp_dmu = (1 - 0.5 * mg.gamma0 * mu) * dpH - 0.5 * mg.gamma0 * pH;
            K_now = std::max((1 + mu) * dp_dmu, 0.1 * rho0 * mg.c0 * mg.c0);
          }
        else
          {
            a     = -K * std::log(J_eos);
            b     = 0;
            K_now = K;
          }
        const double c2 = (K_now + 4 * G / 3) / rho;
        double       q  = 0, rate_factor = 1;
        if (viscous && trD < 0)
          {
            const double l = std::cbrt(V);
            const double c = std::sqrt(c2);
            const double Q = visc.linear * c + visc.quadratic * l * (-trD);
            q              = rho * l * Q * (-trD);
            // LS-DYNA: dt = l / (Q + sqrt(Q^2 + c^2)) instead of l / c.
            const double f = (Q + std::sqrt(Q * Q + c2)) / c;
            rate_factor    = f * f;
          }
        // Time-centred energy (eq. 7): p_{n+1} = a + b e_{n+1} is linear
        // in e_{n+1}, so the centred update is solved in closed form.
        const double p_n   = st.pressure[e];
        const double e_old = st.energy[e];
        const double e_new =
          (M * e_old + work - q * dV - 0.5 * (p_n + a) * dV) / (M + 0.5 * b * dV);
        const double p = a + b * e_new;
        work += -q * dV - 0.5 * (p_n + p) * dV;
        st.energy[e]   = e_new;
        st.pressure[e] = p;

        const double phi = lemaitre ? st.damage[e] : 0;
        for (unsigned int k = 0; k < 6; ++k)
          force_stress[k] = (1 - phi) * t[k];
        for (unsigned int k = 0; k < 3; ++k)
          force_stress[k] -= p;
        for (unsigned int k = 0; k < 6; ++k)
          st.stress[6 * e + k] = force_stress[k];
        for (unsigned int k = 0; k < 3; ++k)
          force_stress[k] -= q;

        // A failed element still gives the forces of this step (whose work
        // is in its energy) and is out of the continuum from the next one.
        if (failure(e, force_stress, p))
          {
            st.failed[e] = 1;
            eroded += M * e_new;
          }
        return {std::max(K_now - 2 * G / 3, 0.) / (rho0 / J),
                2 * G / (rho0 / J),
                rate_factor};
      }

      /**
       * Fail element @p e now (erosion by time step), booking its internal
       * energy as eroded; false if the material cannot fail.
       */
      DEAL_II_ALWAYS_INLINE bool
      erode(const unsigned int e, double &eroded) const
      {
        if (st.failed == nullptr || st.failed[e])
          return false;
        st.failed[e] = 1;
        eroded += rho0 * st.volume0[e] * st.energy[e];
        return true;
      }

      /** Any failure criterion met at the end of the step? */
      DEAL_II_ALWAYS_INLINE bool
      failure(const unsigned int e, const double *sigma, const double p) const
      {
        if (lemaitre && st.damage[e] >= lem.critical_damage)
          return true;
        if (jc_fracture && st.fracture[e] >= 1)
          return true;
        if (brittle)
          {
            if (brit.spall_pressure > 0 && p < -brit.spall_pressure)
              return true;
            if (max_principal(sigma) >= st.strength[e])
              return true;
          }
        return false;
      }

      /** Largest eigenvalue of a symmetric 3x3 (unrolled order), closed form. */
      static double
      max_principal(const double *s)
      {
        const double m  = (s[0] + s[1] + s[2]) / 3;
        const double a  = s[0] - m, b = s[1] - m, c = s[2] - m;
        const double p2 = (a * a + b * b + c * c + 2 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])) / 6;
        if (p2 <= 1e-30 * (m * m + 1e-300))
          return m;
        const double p  = std::sqrt(p2);
        // det((s - m I) / p) / 2 = cos(3 theta)
        const double det = a * (b * c - s[5] * s[5]) - s[3] * (s[3] * c - s[5] * s[4]) +
                           s[4] * (s[3] * s[5] - b * s[4]);
        const double r = std::clamp(det / (2 * p * p * p), -1., 1.);
        return m + 2 * p * std::cos(std::acos(r) / 3);
      }

    private:
      HydroState                    st;
      double                        rho0, G, K, E, nu;
      JohnsonCookParameters         jc;
      ThermalParameters             th;
      MieGruneisenParameters        mg;
      ViscosityParameters           visc;
      LemaitreParameters            lem;
      JohnsonCookFractureParameters jcf;
      BrittleParameters             brit;
      bool thermal, viscous, lemaitre, jc_fracture, brittle;
    };
  } // namespace Material
} // namespace shatter

#endif
