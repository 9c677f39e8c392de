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

#include <shatter/base/simd.h>
#include <shatter/material/material_parameters.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace shatter
{
  namespace Material
  {

    /** Pointers to the per-element state of the hydrodynamic model. */
    struct HydroState
    {
      double       *deviator;       ///< s_bar, 6 per element [Pa]
      double       *pressure;       ///< p (EOS part, without q) [Pa]
      double       *energy;         ///< specific internal energy e [J/kg]
      double       *plastic_strain; ///< eps_p [-]
      double       *yield_stress;   ///< static flow stress [Pa]
      double       *plastic_rate;   ///< of the last plastic step [1/s]
      double       *temperature;    ///< T [K]
      double       *damage;         ///< phi (Lemaitre) [-]
      double       *fracture;       ///< Johnson-Cook damage sum [-]
      double       *strength;       ///< brittle strength per element [Pa]
      std::uint8_t *failed;         ///< 1 when the element has failed
      double       *stress;         ///< Cauchy stress for output [Pa]
      const double *volume0;        ///< V_0 [m^3]
      const double *jacobian;       ///< J_n before this step's update [-]
      double       *jacobian_eos;   ///< J of the EOS (nodal average or J) [-]
      /** Nodal volume ratios for averaged nodal pressure, or nullptr. */
      const double *nodal_ratio;
      /** Per node: its set of unfailed elements changed (nodal pressure). */
      const std::uint8_t                *nodal_changed;
      const std::array<unsigned int, 4> *nodes;
      /** (1 - eta) W_p per mass [J/kg] (EOS with temperature), or nullptr. */
      double *stored_energy = nullptr;
      /** Smeared-crack model (State::Elements::crack_*), or nullptr. */
      double       *crack_damage = nullptr;
      double       *crack_kappa  = nullptr;
      double       *crack_strain = nullptr;
      double       *crack_rate   = nullptr;
      double       *crack_energy = nullptr;
      double       *crack_normal = nullptr;
      std::uint8_t *cracked      = nullptr;
      /** q of the last step (State::Elements::viscous_pressure), or nullptr
       *  without a viscosity. */
      double *viscous_pressure = nullptr;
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
     * (plasticity, Mie-Grueneisen EOS, the smeared-crack brittle model),
     * the rest are run-time switches whose branches are the same for every
     * element of a body.
     */
    template <bool plastic, bool mie_gruneisen, bool cracking = false>
    class Hydrodynamic
    {
    public:
      using Batch = Simd::Batch;
      using Mask  = Simd::Mask;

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
      {
        crack_ratio = brit.compressive_strength > 0 ?
                        brit.tensile_strength / brit.compressive_strength :
                        0.;
        crack_speed = brit.crack_speed_ratio * p.rayleigh_speed();
        if constexpr (mie_gruneisen)
          if (thermal)
            tabulate_isentrope();
      }

      /**
       * EOS with temperature: the energy of the isentrope through (rho_0,
       * T_0, e = 0), de_s/dmu = p(mu, e_s) / (rho_0 (1 + mu)^2), on mu in
       * [isentrope_lo, isentrope_hi] (RK4 from mu = 0 both ways).  With
       * Gamma constant (eq. 8) the isentrope's temperature is T_0 (1 +
       * mu)^Gamma, and a constant specific heat gives T = T_0 (1 + mu)^Gamma
       * + (e - e_s(mu) - e_stored) / c (doc/theory.md 7).
       */
      void
      tabulate_isentrope()
      {
        const unsigned int n = isentrope_points;
        isentrope_e.assign(n + 1, 0.);
        const double h    = (isentrope_hi - isentrope_lo) / n;
        const double k0   = rho0 * mg.c0 * mg.c0;
        auto         rate = [&](const double mu, const double e) {
          const double d = std::max(1 - (mg.s - 1) * mu, 0.05);
          const double pH = mu > 0 ? k0 * mu * (1 + mu) / (d * d) : k0 * mu;
          const double p =
            (1 - 0.5 * mg.gamma0 * mu) * pH + mg.gamma0 * rho0 * (1 + mu) * e;
          return p / (rho0 * (1 + mu) * (1 + mu));
        };
        const int zero = static_cast<int>(std::lround(-isentrope_lo / h));
        for (const int dir : {1, -1})
          {
            double e = 0;
            for (int i = zero; dir > 0 ? i < int(n) : i > 0; i += dir)
              {
                const double mu = isentrope_lo + i * h, s = dir * h;
                const double k1 = rate(mu, e),
                             k2 = rate(mu + s / 2, e + s / 2 * k1),
                             k3 = rate(mu + s / 2, e + s / 2 * k2),
                             k4 = rate(mu + s, e + s * k3);
                e += s / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
                isentrope_e[i + dir] = e;
              }
          }
        // What the step needs: T_s(mu) - e_s(mu) / c in one table, T =
        // that + (e - e_stored) / c.
        for (unsigned int i = 0; i <= n; ++i)
          isentrope_e[i] = th.initial_temperature *
                             std::pow(1 + isentrope_lo + i * h, mg.gamma0) -
                           isentrope_e[i] / th.specific_heat;
      }

      /** T_s(mu) - e_s(mu) / c from the table (linear; clamped to its
       *  ends). */
      DEAL_II_ALWAYS_INLINE double
      isentrope_temperature(const double mu) const
      {
        const double x =
          (std::min(std::max(mu, isentrope_lo), isentrope_hi) - isentrope_lo) /
          (isentrope_hi - isentrope_lo) * isentrope_points;
        const unsigned int i =
          std::min(static_cast<unsigned int>(x), isentrope_points - 1);
        const double w = x - i;
        return (1 - w) * isentrope_e[i] + w * isentrope_e[i + 1];
      }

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

      /** Lanes per batch of the batched interface. */
      static constexpr unsigned int W = Simd::width;
      /** The element kernel calls the batched interface. */
      static constexpr bool batched = true;

      /**
       * Johnson-Cook flow stress and its derivatives in eps_p, the rate
       * and T, on all lanes; @p static_stress is the flow stress at the
       * reference rate, (A + B eps^n)(1 - T*^m).
       */
      DEAL_II_ALWAYS_INLINE void
      flow_stress(const Batch eps,
                  const Batch rate,
                  const Batch T,
                  Batch      &sigma_y,
                  Batch      &d_eps,
                  Batch      &d_rate,
                  Batch      &d_T,
                  Batch      &static_stress) const
      {
        // One power per term: d/deps eps^n = n eps^n / eps.
        const Mask  has_eps   = eps > 0;
        const Batch eps_n     = Simd::select(has_eps, Simd::pow(eps, jc.n), 0.);
        const Batch hardening = jc.A + jc.B * eps_n;
        const Batch d_hard =
          Simd::select(has_eps, (jc.B * jc.n) * eps_n / eps, 0.);
        const Batch r = rate * (1 / jc.reference_strain_rate);
        // Below the reference rate the rate term is 1 (no softening).
        const Mask  fast      = r > 1;
        const Batch rate_term = Simd::select(fast, 1 + jc.C * Simd::log(r), 1.);
        const Batch d_rate_term  = Simd::select(fast, jc.C / rate, 0.);
        Batch       thermal_term = Batch{} + 1, d_thermal = Batch{};
        if (thermal)
          {
            const double span = th.melting_temperature - th.initial_temperature;
            const Batch  Ts =
              Simd::clamp((T - th.initial_temperature) * (1 / span), 0., 1.);
            const Mask  hot  = Ts > 0;
            const Batch Ts_m = Simd::select(hot, Simd::pow(Ts, jc.m), 0.);
            thermal_term     = 1 - Ts_m;
            d_thermal =
              Simd::select(hot & (Ts < 1), (-jc.m / span) * Ts_m / Ts, 0.);
          }
        static_stress = hardening * thermal_term;
        sigma_y       = static_stress * rate_term;
        d_eps         = d_hard * rate_term * thermal_term;
        d_rate        = hardening * d_rate_term * thermal_term;
        d_T           = hardening * rate_term * d_thermal;
      }

      /**
       * Plastic multiplier of the radial return on the lanes of @p yielding:
       * solves
       *   g(x) = q_trial - 3 G x - sigma_y(eps + x, x / dt, T(x)) = 0,
       *   T(x) = T_n + eta (q_trial - 3 G x) x / (rho c),
       * by Newton's method safeguarded by bisection on [0, q_trial / 3G],
       * all lanes together until every one has converged.  Rate and
       * heating are thereby consistent with the return.
       */
      Batch
      plastic_increment(const Mask   yielding,
                        const Batch  q_trial,
                        const Batch  eps,
                        const Batch  T,
                        const Batch  rho,
                        const double dt,
                        const Batch  static_yield,
                        const Batch  last_rate,
                        Batch       &static_yield_new) const
      {
        const Batch k =
          thermal ? th.taylor_quinney / (rho * th.specific_heat) : Batch{};
        Batch lo = Batch{}, hi = q_trial * (1 / (3 * G));
        // Start from the last plastic step's rate (it changes little from
        // step to step: 6 Newton iterations on average became about 3 on
        // the full-kernel benchmark), else from the return of the static
        // flow stress kept from the last plastic step with its hardening
        // slope n (sigma_y - A) / eps: no power needed.
        const Batch d_eps0 =
          Simd::select(eps > 0,
                       jc.n * Simd::max(static_yield - jc.A, Batch{}) / eps,
                       0.);
        const Batch from_yield = Simd::min(
          Simd::max((q_trial - static_yield) / (3 * G + d_eps0), Batch{}), hi);
        const Batch from_rate = last_rate * dt;
        Batch       x         = Simd::select((last_rate > 0) & (from_rate < hi),
                               from_rate,
                               from_yield);
        if (!(dt > 0))
          x = from_yield;
        const double rdt  = dt > 0 ? 1 / dt : 0;
        Mask         done = ~yielding;
        for (unsigned int it = 0; it < 50; ++it)
          {
            const Batch Tx = T + k * (q_trial - 3 * G * x) * x;
            Batch       sy, d_eps, d_rate, d_T, sy0;
            flow_stress(eps + x, x * rdt, Tx, sy, d_eps, d_rate, d_T, sy0);
            const Batch g = q_trial - 3 * G * x - sy;
            // The static flow stress at the returned state comes with the
            // last evaluation (eps + x, T(x)): no evaluation after.
            static_yield_new = Simd::select(done, static_yield_new, sy0);
            done |= Simd::abs(g) <= 1e-10 * q_trial;
            if (Simd::all(done))
              return x;
            const Mask up = g > 0;
            lo            = Simd::select(up, x, lo);
            hi            = Simd::select(up, hi, x);
            const Batch dg =
              -3 * G - d_eps - d_rate * rdt - d_T * k * (q_trial - 6 * G * x);
            const Batch mid  = 0.5 * (lo + hi);
            Batch       next = Simd::select(dg < 0, x - g / dg, mid);
            next = Simd::select((next > lo) & (next < hi), next, mid);
            x    = Simd::select(done, x, next);
          }
        Batch sy, d_eps, d_rate, d_T, sy0;
        flow_stress(eps + x,
                    x * rdt,
                    T + k * (q_trial - 3 * G * x) * x,
                    sy,
                    d_eps,
                    d_rate,
                    d_T,
                    sy0);
        static_yield_new = Simd::select(done, static_yield_new, sy0);
        return x;
      }

      /**
       * The constitutive increment in the mid-step configuration on the
       * lanes of @p good (elements @p idx): @p t is P_{A_1}[s_bar_n] on
       * entry and s_bar at the end of the step (before the last
       * push-forward) on exit.  Returns the deviatoric work
       * (1 - phi) s_bar : D_D V dt, trapezoidal.
       */
      DEAL_II_ALWAYS_INLINE Batch
      update(const unsigned int (&idx)[W],
             const bool (&good)[W],
             Batch (&t)[6],
             const Batch (&D)[6],
             const double dt,
             const Batch  J_mid,
             const Batch  V_mid) const
      {
        // The Truesdell transport of a deviator has a trace: drop it, the
        // pressure is a state function (EOS).
        Batch before[6], D_dev[6], s[6];
        deviator(t, before);
        deviator(D, D_dev);
        for (unsigned int k = 0; k < 6; ++k)
          s[k] = before[k] + (2 * G * dt) * D_dev[k];
        if constexpr (plastic)
          {
            const Batch q_trial = Simd::sqrt(1.5 * contract(s, s));
            // The static flow stress changes only in plastic steps: it is
            // kept per element, so elastic elements need no power.
            const Batch yield    = Simd::gather(st.yield_stress, idx);
            const Mask  yielding = (q_trial > yield) & Simd::mask(good);
            if (Simd::any(yielding))
              {
                const Batch rho = rho0 / J_mid;
                const Batch eps = Simd::gather(st.plastic_strain, idx);
                const Batch T   = thermal ? Simd::gather(st.temperature, idx) :
                                            Batch{} + th.initial_temperature;
                Batch       static_yield_new = yield;
                const Batch d_eps =
                  plastic_increment(yielding,
                                    q_trial,
                                    eps,
                                    T,
                                    rho,
                                    dt,
                                    yield,
                                    Simd::gather(st.plastic_rate, idx),
                                    static_yield_new);
                const Batch q_new = q_trial - 3 * G * d_eps;
                const Batch scale = Simd::select(yielding, q_new / q_trial, 1.);
                for (unsigned int k = 0; k < 6; ++k)
                  s[k] *= scale;
                // eq. 6: rho c dT = eta s : D_D^p dt = eta sigma_y d eps_p.
                const Batch T_new = T + th.taylor_quinney * q_new * d_eps /
                                          (rho * th.specific_heat);
                const Batch eps_new = eps + d_eps;
                bool        y[W];
                for (unsigned int l = 0; l < W; ++l)
                  y[l] = yielding[l] != 0;
                Simd::scatter(st.plastic_rate,
                              idx,
                              y,
                              d_eps * (dt > 0 ? 1 / dt : 0));
                Simd::scatter(st.plastic_strain, idx, y, eps_new);
                if (thermal)
                  Simd::scatter(st.temperature, idx, y, T_new);
                if (st.stored_energy)
                  Simd::scatter(st.stored_energy,
                                idx,
                                y,
                                Simd::gather(st.stored_energy, idx) +
                                  (1 - th.taylor_quinney) * q_new * d_eps /
                                    rho);
                damage_growth(
                  idx, y, yielding, eps_new, T_new, q_new, d_eps, dt);
                Simd::scatter(st.yield_stress, idx, y, static_yield_new);
              }
          }
        for (unsigned int k = 0; k < 6; ++k)
          t[k] = s[k];
        Batch work = 0.5 * dt * V_mid;
        {
          Batch sum[6];
          for (unsigned int k = 0; k < 6; ++k)
            sum[k] = before[k] + s[k];
          work *= contract(sum, D_dev);
        }
        if (lemaitre)
          work *= 1 - Simd::gather(st.damage, idx);
        return work;
      }

      /**
       * Lemaitre damage and Johnson-Cook fracture sum on the lanes
       * @p y / @p yielding of a plastic step (plastic strain, temperature
       * and equivalent stress after the return).
       */
      DEAL_II_ALWAYS_INLINE void
      damage_growth(const unsigned int (&idx)[W],
                    const bool (&y)[W],
                    const Mask   yielding,
                    const Batch  eps_p,
                    const Batch  T,
                    const Batch  q,
                    const Batch  d_eps,
                    const double dt) const
      {
        if (!(lemaitre || jc_fracture))
          return;
        const Mask grow = yielding & (q > 0);
        bool       g[W];
        for (unsigned int l = 0; l < W; ++l)
          g[l] = y[l] && grow[l] != 0;
        // Triaxiality with the pressure of the previous step.
        const Batch eta = -Simd::gather(st.pressure, idx) / q;
        if (lemaitre)
          {
            const Batch R   = 2. / 3 * (1 + nu) + 3 * (1 - 2 * nu) * eta * eta;
            const Batch Y   = q * q * R * (1 / (2 * E));
            const Batch phi = Simd::gather(st.damage, idx);
            const Batch grown =
              phi + Simd::pow(Y * (1 / lem.S), lem.exponent) * d_eps;
            bool l_on[W];
            for (unsigned int l = 0; l < W; ++l)
              l_on[l] = g[l] && eps_p[l] > lem.threshold_plastic_strain;
            Simd::scatter(st.damage, idx, l_on, grown);
          }
        if (jc_fracture)
          {
            const Batch rate =
              d_eps * (dt > 0 ? 1 / dt / jc.reference_strain_rate : 0);
            Batch Ts = Batch{};
            if (thermal)
              Ts = Simd::clamp((T - th.initial_temperature) *
                                 (1 / (th.melting_temperature -
                                       th.initial_temperature)),
                               0.,
                               1.);
            const Batch eps_f =
              (jcf.D[0] + jcf.D[1] * Simd::exp(jcf.D[2] * eta)) *
              (1 + jcf.D[3] * Simd::log(Simd::max(rate, Batch{} + 1))) *
              (1 + jcf.D[4] * Ts);
            Simd::scatter(st.fracture,
                          idx,
                          g,
                          Simd::gather(st.fracture, idx) +
                            d_eps / Simd::max(eps_f, Batch{} + 1e-12));
          }
      }

      /** Hugoniot pressure of the linear U_s-u_p fit and its derivative. */
      DEAL_II_ALWAYS_INLINE void
      hugoniot(const Batch mu, Batch &pH, Batch &dpH) const
      {
        const double k = rho0 * mg.c0 * mg.c0;
        // Keep away from the pole of the fit at mu = 1 / (s - 1).
        const Batch d          = Simd::max(1 - (mg.s - 1) * mu, Batch{} + 0.05);
        const Batch rd         = 1 / d;
        const Mask  compressed = mu > 0;
        pH = Simd::select(compressed, k * mu * (1 + mu) * rd * rd, k * mu);
        dpH =
          Simd::select(compressed,
                       k * ((1 + 2 * mu) * d + 2 * (mg.s - 1) * mu * (1 + mu)) *
                         (rd * rd * rd),
                       k);
      }

      /** What finish() gives back per lane: see LawResult. */
      struct BatchResult
      {
        Batch lambda, two_mu, rate_factor;
      };

      /**
       * After the last push-forward, on the lanes of @p good (elements
       * @p idx): the deviator is made deviatoric and stored, the pressure
       * follows from the EOS with the time-centred energy equation (eq. 7),
       * the viscosity q is added, the failure criteria are checked, and
       * @p force_stress receives (1 - phi) s_bar - (p + q) I.  Adds the
       * volumetric work to @p work.
       */
      DEAL_II_ALWAYS_INLINE BatchResult
      finish(const unsigned int (&idx)[W],
             const bool (&good)[W],
             Batch (&t)[6],
             const Batch  J,
             const Batch  six_V,
             const Batch  trD,
             const double dt,
             Batch (&force_stress)[6],
             Batch  &work,
             double &eroded,
             const Batch (*Lv)[3]   = nullptr,
             const Batch (*grad)[3] = nullptr) const
      {
        {
          Batch s[6];
          deviator(t, s);
          for (unsigned int k = 0; k < 6; ++k)
            t[k] = s[k];
        }
        const Batch V0        = Simd::gather(st.volume0, idx);
        const Batch M         = rho0 * V0;
        const Batch J_eos_old = Simd::gather(st.jacobian_eos, idx);
        // Averaged nodal pressure: the volume ratio of the EOS is the mean
        // of the nodal ones (doc/theory.md section 7).
        Batch J_eos = J;
        // The work increment of the energy equation: the change of J_eos.
        // In a step where a neighbour failed and left the nodal averages,
        // J_eos jumps without any motion; the work of that step is then the
        // element's own volume change, the one its nodal forces -(p + q)
        // dV/dx work on (doc/theory.md section 7).  Booking the jump created
        // 1e4 J in 0.6 us in a 2 km/s copper-on-steel impact with erosion.
        Mask changed = Mask{};
        if (st.nodal_ratio)
          for (unsigned int l = 0; l < W; ++l)
            {
              const auto &n = st.nodes[idx[l]];
              J_eos[l]   = 0.25 * (st.nodal_ratio[n[0]] + st.nodal_ratio[n[1]] +
                                 st.nodal_ratio[n[2]] + st.nodal_ratio[n[3]]);
              changed[l] = (st.nodal_changed[n[0]] | st.nodal_changed[n[1]] |
                            st.nodal_changed[n[2]] | st.nodal_changed[n[3]]) ?
                             -1 :
                             0;
            }
        const Batch dV = Simd::select(changed,
                                      (J - Simd::gather(st.jacobian, idx)) * V0,
                                      (J_eos - J_eos_old) * V0);
        Simd::scatter(st.jacobian_eos, idx, good, J_eos);
        const Batch rho = rho0 / J_eos;
        const Batch mu  = 1 / J_eos - 1;
        const Batch V   = six_V * (1. / 6);

        // Bulk modulus of the current state, for q and the time step.
        Batch a, b, K_now;
        if constexpr (mie_gruneisen)
          {
            Batch pH, dpH;
            hugoniot(mu, pH, dpH);
            // Eq. 8, p = (1 - Gamma mu / 2) p_H + Gamma rho e, with the
            // current density in the thermal term: on the Hugoniot (e_H =
            // p_H mu / (2 rho)) it gives p_H, as the fit U_s = c_0 + s u_p
            // demands.  Gamma rho_0 e there instead made an aluminium shock
            // of 89 GPa 12 % weak and 16 % slow (doc/validation.md).
            a = (1 - 0.5 * mg.gamma0 * mu) * pH;
            b = mg.gamma0 * rho;
            // The isentropic bulk modulus rho dp/drho|_s = rho dp/drho|_e +
            // (p / rho) dp/de|_rho, with the last step's energy and pressure.
            const Batch e_n    = Simd::gather(st.energy, idx);
            const Batch p_prev = Simd::gather(st.pressure, idx);
            const Batch dp_dmu = (1 - 0.5 * mg.gamma0 * mu) * dpH -
                                 0.5 * mg.gamma0 * pH + mg.gamma0 * rho0 * e_n;
            K_now = Simd::max((1 + mu) * dp_dmu +
                                mg.gamma0 * Simd::max(p_prev, Batch{}),
                              Batch{} + 0.1 * rho0 * mg.c0 * mg.c0);
          }
        else
          {
            a     = -K * Simd::log(J_eos);
            b     = Batch{};
            K_now = Batch{} + K;
          }
        const Batch c2 = (K_now + 4 * G / 3) / rho;
        Batch       q = Batch{}, rate_factor = Batch{} + 1, q_old = Batch{};
        if (viscous)
          {
            q_old                  = Simd::gather(st.viscous_pressure, idx);
            const Mask compressing = trD < 0;
            {
              const Batch l = Simd::cbrt(V);
              const Batch c = Simd::sqrt(c2);
              // The quadratic term in compression only; the linear one
              // in expansion too with 'Linear term in expansion'
              // (Abaqus/Explicit's b1): it damps the ringing behind the
              // release fronts as it does behind the compressive ones.
              const Batch Q =
                visc.linear * c - visc.quadratic * l * Simd::min(trD, Batch{});
              const Batch f = (Q + Simd::sqrt(Q * Q + c2)) / c;
              q             = -rho * l * Q * trD;
              // LS-DYNA: dt = l / (Q + sqrt(Q^2 + c^2)) instead of l / c.
              rate_factor = f * f;
              // Compression only without the expansion term, and in
              // cracked brittle material always: a crack that opens is
              // no bulk expansion to damp, and the viscous tension
              // b1 rho c dv across it (7 MPa for porcelain at 10 m/s)
              // would glue the fragments.
              Mask damped = compressing;
              if (visc.expansion)
                {
                  damped = Mask{} - 1;
                  if constexpr (cracking)
                    for (unsigned int l = 0; l < W; ++l)
                      if (good[l] && st.crack_strain[idx[l]] > 0)
                        damped[l] = compressing[l];
                }
              q = Simd::select(damped, q, 0.);
              // The step's factor in expansion too (the quadratic term
              // there 0): a step that shrank in every compression and
              // grew back in every expansion, in phase with a vibration,
              // pumped energy into it (variable-step leapfrog is not
              // conservative): 0.2-0.4 % in 100 us of a slab vibrating in
              // its thickness mode, 2e-5 with the factor kept.
            }
            Simd::scatter(st.viscous_pressure, idx, good, q);
          }
        // The viscous work of the step: q_n acts in the forces of t_n and
        // q_{n+1} in those of t_{n+1}, and leapfrog's kinetic energy sees
        // their mean over the step's volume change (the trapezoid of the
        // EOS pressure).  Booking q_{n+1} dV alone booked more dissipation
        // than the forces did: a vibrating elastic slab gained 2.5 % of its
        // energy in 100 us (doc/theory.md section 4).
        const Batch q_dV = 0.5 * (q_old + q) * dV;
        // Time-centred energy (eq. 7): p_{n+1} = a + b e_{n+1} is linear
        // in e_{n+1}, so the centred update is solved in closed form.
        const Batch p_n   = Simd::gather(st.pressure, idx);
        const Batch e_old = Simd::gather(st.energy, idx);
        const Batch e_new =
          (M * e_old + work - q_dV - 0.5 * (p_n + a) * dV) / (M + 0.5 * b * dV);
        const Batch p = a + b * e_new;
        work += -q_dV - 0.5 * (p_n + p) * dV;
        Simd::scatter(st.energy, idx, good, e_new);
        Simd::scatter(st.pressure, idx, good, p);
        if constexpr (mie_gruneisen)
          if (thermal && !isentrope_e.empty())
            {
              // The temperature from the internal energy (doc/theory.md 7):
              // what is not on the isentrope and not stored plastic work
              // is heat -- the plastic work's eta share, the shock's
              // entropy, the kinematic contact's heat.
              const Batch stored = st.stored_energy ?
                                     Simd::gather(st.stored_energy, idx) :
                                     Batch{};
              Batch       base;
              for (unsigned int l = 0; l < W; ++l)
                base[l] = isentrope_temperature(mu[l]);
              const Batch T_new =
                Simd::max(base + (e_new - stored) * (1 / th.specific_heat),
                          Batch{} + 1);
              Simd::scatter(st.temperature, idx, good, T_new);
            }

        const Batch phi = lemaitre ? Simd::gather(st.damage, idx) : Batch{};
        for (unsigned int k = 0; k < 6; ++k)
          force_stress[k] = (1 - phi) * t[k];
        for (unsigned int k = 0; k < 3; ++k)
          force_stress[k] -= p;
        if constexpr (cracking)
          {
            // Only lanes with a crack, or whose stress may reach their
            // strength, take the spectral path: sigma_1 <= m + sqrt(2/3)|s|
            // and -sigma_3 <= -m + sqrt(2/3)|s| bound sigma_eq from above.
            const Batch r = Simd::sqrt((2. / 3) * contract(t, t));
            const Batch bound =
              -p + r + crack_ratio * Simd::max(p + r, Batch{});
            for (unsigned int l = 0; l < W; ++l)
              if (good[l] && (st.crack_strain[idx[l]] > 0 ||
                              bound[l] >= st.strength[idx[l]]))
                {
                  double Ll[3][3], cl[3][3], fl[6], tl[6];
                  for (unsigned int k = 0; k < 6; ++k)
                    {
                      fl[k] = force_stress[k][l];
                      tl[k] = t[k][l];
                    }
                  for (unsigned int a = 0; a < 3; ++a)
                    for (unsigned int i = 0; i < 3; ++i)
                      {
                        cl[a][i] = grad ? grad[a][i][l] : 0.;
                        Ll[a][i] =
                          Lv ? Lv[a][i][l] : (a == i ? trD[l] / 3 : 0.);
                      }
                  const double W_c =
                    crack_point(idx[l], dt, six_V[l] / 6, Ll, cl, fl, tl);
                  if (W_c == 0 && st.crack_strain[idx[l]] == 0)
                    continue;
                  for (unsigned int k = 0; k < 6; ++k)
                    {
                      force_stress[k][l] = fl[k];
                      t[k][l]            = tl[k];
                    }
                  // The work of the carried stress, not the effective one.
                  work[l]           = W_c - q_dV[l];
                  const double e_c  = e_old[l] + work[l] / M[l];
                  st.energy[idx[l]] = e_c;
                  if (st.failed[idx[l]])
                    eroded += M[l] * e_c;
                }
          }
        for (unsigned int l = 0; l < W; ++l)
          if (good[l])
            for (unsigned int k = 0; k < 6; ++k)
              st.stress[6 * idx[l] + k] = force_stress[k][l];
        for (unsigned int k = 0; k < 3; ++k)
          force_stress[k] -= q;

        // A failed element still gives the forces of this step (whose work
        // is in its energy) and is out of the continuum from the next one.
        if (lemaitre || jc_fracture || (brittle && !cracking))
          for (unsigned int l = 0; l < W; ++l)
            if (good[l] && !st.failed[idx[l]])
              {
                double sf[6];
                for (unsigned int k = 0; k < 6; ++k)
                  sf[k] = force_stress[k][l];
                if (failure(idx[l], sf, p[l]))
                  {
                    st.failed[idx[l]] = 1;
                    eroded += M[l] * e_new[l];
                  }
              }
        const Batch r_rho = J * (1 / rho0);
        return {Simd::max(K_now - 2 * G / 3, Batch{}) * r_rho,
                (2 * G) * r_rho,
                rate_factor};
      }

      /**
       * The scalar interface, one element (material-point tests): the
       * batched functions on lane 0.
       */
      double
      update(const unsigned int                   e,
             dealii::SymmetricTensor<2, 3>       &t,
             const dealii::SymmetricTensor<2, 3> &D,
             const double                         dt,
             const double                         J_mid,
             const double                         V_mid) const
      {
        unsigned int idx[W];
        bool         good[W] = {true};
        Batch        tb[6], Db[6];
        for (unsigned int l = 0; l < W; ++l)
          idx[l] = e;
        for (unsigned int k = 0; k < 6; ++k)
          {
            tb[k] = Batch{} + t.access_raw_entry(k);
            Db[k] = Batch{} + D.access_raw_entry(k);
          }
        const Batch work =
          update(idx, good, tb, Db, dt, Batch{} + J_mid, Batch{} + V_mid);
        for (unsigned int k = 0; k < 6; ++k)
          t.access_raw_entry(k) = tb[k][0];
        return work[0];
      }

      LawResult
      finish(const unsigned int e,
             double            *t,
             const double       J,
             const double       six_V,
             const double       trD,
             const double       dt,
             double            *force_stress,
             double            &work,
             double            &eroded) const
      {
        unsigned int idx[W];
        bool         good[W] = {true};
        Batch        tb[6], fs[6];
        for (unsigned int l = 0; l < W; ++l)
          idx[l] = e;
        for (unsigned int k = 0; k < 6; ++k)
          tb[k] = Batch{} + t[k];
        Batch      w = Batch{} + work;
        const auto r = finish(idx,
                              good,
                              tb,
                              Batch{} + J,
                              Batch{} + six_V,
                              Batch{} + trD,
                              dt,
                              fs,
                              w,
                              eroded);
        for (unsigned int k = 0; k < 6; ++k)
          {
            t[k]            = tb[k][0];
            force_stress[k] = fs[k][0];
          }
        work = w[0];
        return {r.lambda[0], r.two_mu[0], r.rate_factor[0]};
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
        if (brittle && !cracking)
          {
            if (brit.spall_pressure > 0 && p < -brit.spall_pressure)
              return true;
            if (max_principal(sigma) >= st.strength[e])
              return true;
          }
        return false;
      }

      /** Largest eigenvalue of a symmetric 3x3 (unrolled order), closed form.
       */
      static double
      max_principal(const double *s)
      {
        const double m = (s[0] + s[1] + s[2]) / 3;
        const double a = s[0] - m, b = s[1] - m, c = s[2] - m;
        const double p2 = (a * a + b * b + c * c +
                           2 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])) /
                          6;
        if (p2 <= 1e-30 * (m * m + 1e-300))
          return m;
        const double p = std::sqrt(p2);
        // det((s - m I) / p) / 2 = cos(3 theta)
        const double det = a * (b * c - s[5] * s[5]) -
                           s[3] * (s[3] * c - s[5] * s[4]) +
                           s[4] * (s[3] * s[5] - b * s[4]);
        const double r = std::clamp(det / (2 * p * p * p), -1., 1.);
        return m + 2 * p * std::cos(std::acos(r) / 3);
      }

      /**
       * The smeared rotating-crack model at one element (doc/theory.md
       * 7.6): on entry @p sigma is the effective stress sigma_bar =
       * s_bar - p I and @p sdev the effective deviator s_bar; on exit
       * @p sigma is the stress the element carries, and @p sdev is
       * returned to the friction cone where the element is fully cracked.
       * Crack initiation (sigma_eq = sigma_1 - (sigma_t/f_c) min(sigma_3, 0)
       * reaching the element's strength) fixes the crack band width h
       * (the element's extent along the principal direction) and the
       * softening strain eps_f = 2 G_f / (h E kappa_0); the damage
       * follows linear softening of the history kappa of the equivalent
       * strain (from the tensile elastic energy), no faster than v_c / h.  The
       * carried stress is sigma = sigma_bar - d sum_i <lambda_i>_+ v_i v_i
       *           - d x (tau (x) n + n (x) tau),
       * tension removed along every principal direction, and the shear
       * traction tau of the compressive part on the crack plane (normal n,
       * fixed at initiation and moving with the material) beyond Coulomb
       * friction mu |sigma_nn| removed (x its fraction above).  Returns the
       * work of the carried stress over the step (trapezoidal) [J].
       */
      double
      crack_point(const unsigned int e,
                  const double       dt,
                  const double       V,
                  const double (&L)[3][3],
                  const double (&c)[3][3],
                  double (&sigma)[6],
                  double (&sdev)[6]) const
      {
        const double                  D[6] = {L[0][0],
                                              L[1][1],
                                              L[2][2],
                                              0.5 * (L[0][1] + L[1][0]),
                                              0.5 * (L[0][2] + L[2][0]),
                                              0.5 * (L[1][2] + L[2][1])};
        dealii::SymmetricTensor<2, 3> S;
        for (unsigned int k = 0; k < 6; ++k)
          S.access_raw_entry(k) = sigma[k];
        const auto ev =
          eigenvectors(S, dealii::SymmetricTensorEigenvectorMethod::hybrid);
        const double E_ = E;
        const double seq =
          ev[0].first - crack_ratio * std::min(ev[2].first, 0.);
        double &eps_f = st.crack_strain[e];
        // The equivalent strain of the softening law from the tensile
        // energy psi+ = sigma_bar+ : eps / 2 (eps = C^-1 : sigma_bar), so
        // that the dissipation Y dd, Y = E kappa^2 / 2, is that of the
        // carried stress whatever the lateral constraint (sigma_1 / E in
        // uniaxial stress, sigma_1 / sqrt(E E') in uniaxial strain); scaled
        // by sigma_eq / sigma_1 for the Mohr-Coulomb part.
        double kappa_now = seq / E_;
        {
          const double l0 = ev[0].first, l1 = ev[1].first, l2 = ev[2].first;
          const double tr  = l0 + l1 + l2;
          double       psi = 0;
          for (const double l : {l0, l1, l2})
            if (l > 0)
              psi += 0.5 * l * ((1 + nu) * l - nu * tr) / E_;
          if (l0 > 0 && psi > 0)
            kappa_now = seq / l0 * std::sqrt(2 * psi / E_);
        }
        if (eps_f == 0)
          {
            if (!(seq >= st.strength[e]))
              return 0;
            // Crack band width across the principal direction: the
            // element's extent along n.  The scaled gradients c_k = 6 V
            // grad N_k are the rows of 6 V E^-1, E the edge matrix, so the
            // edges' components y_k = n . e_k solve (c^T / 6V) y = n.
            const dealii::Tensor<1, 3> &n = ev[0].second;
            double                      G[3][3], Gi[3][3];
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int k = 0; k < 3; ++k)
                G[i][k] = c[k][i] / (6 * V);
            const double det =
              G[0][0] * (G[1][1] * G[2][2] - G[1][2] * G[2][1]) -
              G[0][1] * (G[1][0] * G[2][2] - G[1][2] * G[2][0]) +
              G[0][2] * (G[1][0] * G[2][1] - G[1][1] * G[2][0]);
            double h = std::cbrt(6 * V);
            if (std::abs(det) > 0 && std::isfinite(1 / det))
              {
                Gi[0][0]  = G[1][1] * G[2][2] - G[1][2] * G[2][1];
                Gi[0][1]  = G[0][2] * G[2][1] - G[0][1] * G[2][2];
                Gi[0][2]  = G[0][1] * G[1][2] - G[0][2] * G[1][1];
                Gi[1][0]  = G[1][2] * G[2][0] - G[1][0] * G[2][2];
                Gi[1][1]  = G[0][0] * G[2][2] - G[0][2] * G[2][0];
                Gi[1][2]  = G[0][2] * G[1][0] - G[0][0] * G[1][2];
                Gi[2][0]  = G[1][0] * G[2][1] - G[1][1] * G[2][0];
                Gi[2][1]  = G[0][1] * G[2][0] - G[0][0] * G[2][1];
                Gi[2][2]  = G[0][0] * G[1][1] - G[0][1] * G[1][0];
                double lo = 0, hi = 0;
                for (unsigned int k = 0; k < 3; ++k)
                  {
                    const double y =
                      (Gi[k][0] * n[0] + Gi[k][1] * n[1] + Gi[k][2] * n[2]) /
                      det;
                    lo = std::min(lo, y);
                    hi = std::max(hi, y);
                  }
                if (hi - lo > 0)
                  h = hi - lo;
              }
            // From here on the strength holds E kappa_0, the equivalent
            // strain at initiation in stress units.
            double f  = E_ * std::max(kappa_now, 1e-300);
            double ef = 2 * brit.fracture_energy / (h * f);
            if (ef < f / E_)
              {
                // Snap-back: an element wider than 2 E G_f / f^2 would
                // dissipate more than G_f per area at its strength; its
                // strength is lowered to sqrt(2 E G_f / h) (Bazant-Oh).
                f  = std::sqrt(2 * E_ * brit.fracture_energy / h);
                ef = f / E_;
              }
            st.strength[e]   = f;
            eps_f            = ef;
            st.crack_rate[e] = crack_speed > 0 ? crack_speed / h : 0.;
            for (unsigned int i = 0; i < 3; ++i)
              st.crack_normal[3 * e + i] = n[i];
          }
        else
          {
            // The crack plane moves with the material: a material plane's
            // normal follows n' = -L^T n + (n . L n) n.
            double *n = &st.crack_normal[3 * e];
            double  m[3];
            double  nLn = 0;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                nLn += n[i] * L[i][j] * n[j];
            double norm = 0;
            for (unsigned int i = 0; i < 3; ++i)
              {
                m[i] =
                  n[i] + dt * (nLn * n[i] - (L[0][i] * n[0] + L[1][i] * n[1] +
                                             L[2][i] * n[2]));
                norm += m[i] * m[i];
              }
            norm = 1 / std::sqrt(norm);
            for (unsigned int i = 0; i < 3; ++i)
              n[i] = m[i] * norm;
          }
        const double eps0   = st.strength[e] / E_;
        double      &kappa  = st.crack_kappa[e];
        kappa               = std::max(kappa, kappa_now);
        const double d_old  = st.crack_damage[e];
        double       target = 0;
        if (kappa >= eps_f)
          target = 1;
        else if (kappa > eps0)
          target = 1 - eps0 / kappa * (eps_f - kappa) / (eps_f - eps0);
        double d = target;
        if (st.crack_rate[e] > 0)
          d = std::min(target, d_old + dt * st.crack_rate[e]);
        d = std::max(d, d_old);
        if (d >= 1 - 1e-12)
          d = 1;
        // The crack's dissipation: that of the softening curve up to the
        // damage d (G_f / h per volume at d = 1); what a crack-speed
        // limited crack dissipates beyond it is in the internal energy.
        if (d > d_old)
          {
            const double f = st.strength[e];
            double       D = 0.5 * f * eps0 * d;
            if (eps_f > eps0 * (1 + 1e-9))
              {
                const double k =
                  eps0 * eps_f / ((1 - d) * (eps_f - eps0) + eps0);
                const double s_k = f * (eps_f - k) / (eps_f - eps0);
                D                = 0.5 * f * eps0 +
                    f / (eps_f - eps0) *
                      (eps_f * (k - eps0) - 0.5 * (k * k - eps0 * eps0)) -
                    0.5 * s_k * k;
              }
            st.crack_energy[e] = V * D;
          }
        st.crack_damage[e] = d;
        if (d == 1)
          st.cracked[e] = 1;

        double R[6] = {0, 0, 0, 0, 0, 0}, F[6] = {0, 0, 0, 0, 0, 0};
        auto   add =
          [](double(&T)[6], const double a, const dealii::Tensor<1, 3> &v) {
            T[0] += a * v[0] * v[0];
            T[1] += a * v[1] * v[1];
            T[2] += a * v[2] * v[2];
            T[3] += a * v[0] * v[1];
            T[4] += a * v[0] * v[2];
            T[5] += a * v[1] * v[2];
          };
        double m[3];
        for (unsigned int i = 0; i < 3; ++i)
          {
            const double lambda = ev[i].first;
            if (lambda > 0)
              add(R, d * lambda, ev[i].second);
            m[i] = std::min(lambda, 0.);
          }
        // Closed cracks: Coulomb friction on the crack plane.  The shear
        // traction tau of the compressive part on the plane of normal n is
        // at most mu |sigma_nn|; its excess is removed (compression along
        // and across the crack is carried in full).
        if (d > 0)
          {
            double Sm[6] = {0, 0, 0, 0, 0, 0};
            for (unsigned int i = 0; i < 3; ++i)
              add(Sm, m[i], ev[i].second);
            const double *n      = &st.crack_normal[3 * e];
            const double  t[3]   = {Sm[0] * n[0] + Sm[3] * n[1] + Sm[4] * n[2],
                                    Sm[3] * n[0] + Sm[1] * n[1] + Sm[5] * n[2],
                                    Sm[4] * n[0] + Sm[5] * n[1] + Sm[2] * n[2]};
            const double  snn    = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
            const double  tau[3] = {t[0] - snn * n[0],
                                    t[1] - snn * n[1],
                                    t[2] - snn * n[2]};
            const double  tau_n =
              std::sqrt(tau[0] * tau[0] + tau[1] * tau[1] + tau[2] * tau[2]);
            const double limit = brit.friction * std::max(-snn, 0.);
            if (tau_n > limit)
              {
                const double x = d * (1 - limit / tau_n);
                // Remove x (tau (x) n + n (x) tau).
                F[0] = 2 * x * tau[0] * n[0];
                F[1] = 2 * x * tau[1] * n[1];
                F[2] = 2 * x * tau[2] * n[2];
                F[3] = x * (tau[0] * n[1] + tau[1] * n[0]);
                F[4] = x * (tau[0] * n[2] + tau[2] * n[0]);
                F[5] = x * (tau[1] * n[2] + tau[2] * n[1]);
              }
          }
        // Kinematic erosion of a fully cracked element: a principal strain
        // of its effective (elastic-equivalent) strain reaches 'Erosion
        // strain' in magnitude (its crack has opened by that fraction of
        // its width, or the rubble is crushed by it).
        if (d == 1)
          {
            const double tr     = ev[0].first + ev[1].first + ev[2].first;
            double       strain = 0;
            for (unsigned int i = 0; i < 3; ++i)
              strain =
                std::max(strain,
                         std::abs((1 + nu) * ev[i].first - nu * tr) / E_);
            if (strain >= brit.erosion_strain)
              st.failed[e] = 1;
          }
        // The carried stress's work over the step, trapezoidal from the
        // last step's carried stress (State::Elements::stress).
        double W = 0;
        for (unsigned int k = 0; k < 6; ++k)
          {
            const double R_new = R[k] + F[k];
            sigma[k] -= R_new;
            const double w = (k < 3 ? 1. : 2.) * D[k];
            W += 0.5 * dt * V * (st.stress[6 * e + k] + sigma[k]) * w;
            // A fully cracked element slides: its effective deviator is
            // returned to the cone (friction dissipates); otherwise the
            // friction relief is secant like the rest.
            if (d == 1)
              sdev[k] -= F[k];
          }
        return W;
      }

      /** The element is cracked (its inversion erodes it). */
      DEAL_II_ALWAYS_INLINE bool
      cracked_element(const unsigned int e) const
      {
        if constexpr (cracking)
          return st.crack_damage[e] > 0;
        else
          {
            (void)e;
            return false;
          }
      }

      /** Fully cracked: eroded when its step falls below the limit. */
      DEAL_II_ALWAYS_INLINE bool
      fully_cracked(const unsigned int e) const
      {
        if constexpr (cracking)
          return st.cracked[e] != 0;
        else
          {
            (void)e;
            return false;
          }
      }

    private:
      /** Deviatoric part of a symmetric tensor in unrolled order. */
      static DEAL_II_ALWAYS_INLINE void
      deviator(const Batch (&a)[6], Batch (&d)[6])
      {
        const Batch m = (a[0] + a[1] + a[2]) * (1. / 3);
        for (unsigned int k = 0; k < 3; ++k)
          d[k] = a[k] - m;
        for (unsigned int k = 3; k < 6; ++k)
          d[k] = a[k];
      }

      /** a : b of symmetric tensors in unrolled order. */
      static DEAL_II_ALWAYS_INLINE Batch
      contract(const Batch (&a)[6], const Batch (&b)[6])
      {
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] +
               2 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5]);
      }

      HydroState                    st;
      double                        rho0, G, K, E, nu;
      JohnsonCookParameters         jc;
      ThermalParameters             th;
      MieGruneisenParameters        mg;
      ViscosityParameters           visc;
      LemaitreParameters            lem;
      JohnsonCookFractureParameters jcf;
      BrittleParameters             brit;
      /** T_s(mu) - e_s(mu) / c on the isentrope (EOS with temperature). */
      static constexpr double       isentrope_lo = -0.5, isentrope_hi = 3.0;
      static constexpr unsigned int isentrope_points = 3500;
      std::vector<double>           isentrope_e;
      bool thermal, viscous, lemaitre, jc_fracture, brittle;
      /** sigma_t / f_c and the crack speed v_c [m/s]. */
      double crack_ratio = 0, crack_speed = 0;
    };
  } // namespace Material
} // namespace shatter

#endif
