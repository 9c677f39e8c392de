// The hydrodynamic material law at a single material point driven by a
// prescribed rate of deformation D (no mesh), against closed forms:
//  (1) uniaxial strain, Johnson-Cook hardening, rate-independent:
//      eps_p + (sigma_y(eps_p) - A)/(3G) = 2/3 (|eps| - A/(2G)),
//      sigma_xx = K ln J - 2/3 sigma_y(eps_p)   (compression), 0.5 %;
//  (2) uniaxial stress (lateral stress iterated to zero) at 1000 /s:
//      sigma = (A + B eps_p^n)(1 + C ln(eps_p_dot/eps0_dot)), 0.5 %;
//  (3) adiabatic heating with thermal softening against the ODE
//      dT/deps_p = eta sigma_y(eps_p, T) / (rho c) integrated by RK4, 1 %;
//  (4) Lemaitre damage, perfectly plastic, uniaxial stress (triaxiality
//      1/3): phi = (Y/S)^s (eps_p - eps_D), Y = sigma_y^2 R_nu / (2E), 0.5 %;
//  (5) the Mie-Grueneisen pressure p(rho, e) against eq. 8 by hand, 1e-12;
//  (6) the element kernel evaluates the law on 8 elements at once (SIMD
//      lanes): 7 different histories in one batch (tension, compression,
//      shear, rates 1e2-1e5 /s, all parts of the model on) equal each
//      element run alone to 1e-13, and the lane of a failed element is
//      left untouched (exactly).
#include <shatter/material/hydrodynamic.h>
#include <shatter/time/element_kernel.h>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;
using namespace dealii;

namespace
{
  /** One element's worth of state arrays. */
  struct PointState
  {
    double deviator[6] = {}, pressure = 0, energy = 0, eps = 0, yield = 0,
           plastic_rate = 0, temperature = 293, damage = 0, fracture = 0,
           strength = 1e300, stress[6] = {}, volume0 = 1, jacobian = 1,
           jacobian_eos = 1, viscous = 0;
    std::uint8_t failed = 0;

    Material::HydroState
    view()
    {
      Material::HydroState h{deviator,
                             &pressure,
                             &energy,
                             &eps,
                             &yield,
                             &plastic_rate,
                             &temperature,
                             &damage,
                             &fracture,
                             &strength,
                             &failed,
                             stress,
                             &volume0,
                             &jacobian,
                             &jacobian_eos,
                             nullptr,
                             nullptr};
      h.viscous_pressure = &viscous;
      return h;
    }
  };

  /** One step of the law under D (no spin), as the element kernel does. */
  template <class Law>
  void
  step(const Law &law, PointState &p, const double (&Dm)[3][3], const double dt)
  {
    using namespace Time::Kernel;
    double A1[3][3], A2[3][3], B[3][3];
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        {
          B[i][j]  = (i == j) - 0.5 * dt * Dm[i][j];
          A2[i][j] = (i == j) + 0.5 * dt * Dm[i][j];
        }
    const double det_B  = invert(B, A1);
    const double det_A2 = determinant(A2);
    const double J_mid  = p.jacobian / det_B;
    const double J      = J_mid * det_A2;
    double       t[6];
    for (unsigned int k = 0; k < 6; ++k)
      t[k] = p.deviator[k];
    push_forward(A1, det_B, t);
    SymmetricTensor<2, 3> ts, D;
    for (unsigned int k = 0; k < 6; ++k)
      ts.access_raw_entry(k) = t[k];
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = i; j < 3; ++j)
        D[i][j] = Dm[i][j];
    double work = law.update(0, ts, D, dt, J_mid, J_mid);
    for (unsigned int k = 0; k < 6; ++k)
      t[k] = ts.access_raw_entry(k);
    push_forward(A2, 1 / det_A2, t);
    double sf[6], eroded = 0;
    law.finish(0, t, J, 6 * J, trace(D), dt, sf, work, eroded);
    for (unsigned int k = 0; k < 6; ++k)
      p.deviator[k] = t[k];
    p.jacobian = J;
  }

  Material::MaterialParameters
  copper()
  {
    // OFHC copper, validation case 5 (Johnson & Cook 1983).
    Material::MaterialParameters m;
    m.density              = 8960;
    m.youngs_modulus       = 124e9;
    m.poissons_ratio       = 0.34;
    m.plasticity           = true;
    m.johnson_cook         = {90e6, 292e6, 0.31, 0.025, 1, 1.09};
    m.thermal_parameters   = {383, 0.9, 293, 1356};
    m.viscosity_parameters = {0, 0};
    return m;
  }

  double
  flow(const Material::MaterialParameters &m, const double eps)
  {
    return m.johnson_cook.A +
           m.johnson_cook.B * std::pow(eps, m.johnson_cook.n);
  }

  /**
   * Uniaxial stress: the lateral rate d is found by the secant method so
   * that sigma_yy = 0 after the step.
   */
  template <class Law>
  void
  uniaxial_stress_step(const Law   &law,
                       PointState  &p,
                       const double rate,
                       const double dt,
                       double      &d)
  {
    // The law writes into p: each try starts from the saved state.
    const PointState saved   = p;
    auto             lateral = [&](const double d_try) {
      p                    = saved;
      const double D[3][3] = {{rate, 0, 0}, {0, d_try, 0}, {0, 0, d_try}};
      step(law, p, D, dt);
      return p;
    };
    double d0 = d, d1 = d - 0.01 * rate - 1e-6;
    double f0 = lateral(d0).stress[1], f1 = lateral(d1).stress[1];
    for (unsigned int it = 0; it < 50 && std::abs(f1) > 1e-2 && f1 != f0; ++it)
      {
        const double d2 = d1 - f1 * (d1 - d0) / (f1 - f0);
        d0              = d1;
        f0              = f1;
        d1              = d2;
        f1              = lateral(d1).stress[1];
      }
    d = d1;
    lateral(d);
  }
} // namespace

int
main()
{
  initlog();
  // (1) uniaxial strain in compression to 20 %, rate-independent.
  {
    auto m           = copper();
    m.johnson_cook.C = 0;
    PointState p;
    p.yield = m.johnson_cook.A;
    const Material::Hydrodynamic<true, false> law(m, p.view());
    const double G = m.shear_modulus(), K = m.bulk_modulus();
    const double rate = -1000, dt = 1e-7;
    const double D[3][3] = {{rate, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    double       eps     = 0;
    while (eps > -0.2)
      {
        step(law, p, D, dt);
        eps += rate * dt;
      }
    // Closed form: bisection on eps_p.
    const double target = 2. / 3 * (std::abs(eps) - m.johnson_cook.A / (2 * G));
    double       lo = 0, hi = 1;
    for (unsigned int it = 0; it < 200; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        (mid + (flow(m, mid) - m.johnson_cook.A) / (3 * G) < target ? lo : hi) =
          mid;
      }
    const double sigma = K * std::log(p.jacobian) - 2. / 3 * flow(m, lo);
    check_relative("uniaxial strain: plastic strain at 20 % compression",
                   p.eps,
                   lo,
                   0.005);
    check_relative("uniaxial strain: sigma_xx [Pa]", p.stress[0], sigma, 0.005);
  }
  // (2) uniaxial stress in tension at 1000 /s to 30 %.
  {
    auto       m = copper();
    PointState p;
    p.yield = m.johnson_cook.A;
    const Material::Hydrodynamic<true, false> law(m, p.view());
    const double                              rate = 1000, dt = 2e-7;
    double                                    d = -0.5 * rate, eps = 0;
    while (eps < 0.3)
      {
        uniaxial_stress_step(law, p, rate, dt, d);
        eps += rate * dt;
      }
    // In steady plastic flow eps_p_dot = eps_dot - sigma_dot / E ~ eps_dot.
    const double sigma =
      flow(m, p.eps) * (1 + m.johnson_cook.C * std::log(rate));
    check_below("uniaxial stress: |sigma_yy| / sigma_xx",
                std::abs(p.stress[1]) / p.stress[0],
                1e-5);
    check_relative("uniaxial stress at 1000/s: sigma_xx [Pa]",
                   p.stress[0],
                   sigma,
                   0.005);
  }
  // (3) adiabatic heating with softening, uniaxial stress, rate-independent.
  {
    auto m           = copper();
    m.johnson_cook.C = 0;
    m.thermal        = true;
    PointState p;
    p.yield       = m.johnson_cook.A;
    p.temperature = m.thermal_parameters.initial_temperature;
    const Material::Hydrodynamic<true, false> law(m, p.view());
    const double                              rate = 1000, dt = 2e-7;
    double                                    d = -0.5 * rate, eps = 0;
    while (eps < 0.5)
      {
        uniaxial_stress_step(law, p, rate, dt, d);
        eps += rate * dt;
      }
    const auto &th = m.thermal_parameters;
    auto        sy = [&](const double e, const double T) {
      const double Ts = (T - th.initial_temperature) /
                        (th.melting_temperature - th.initial_temperature);
      return flow(m, e) * (1 - std::pow(std::max(Ts, 0.), m.johnson_cook.m));
    };
    const double       k  = th.taylor_quinney / (m.density * th.specific_heat);
    double             T  = th.initial_temperature;
    const unsigned int n  = 10000;
    const double       de = p.eps / n;
    for (unsigned int i = 0; i < n; ++i)
      {
        const double e  = i * de;
        const double k1 = k * sy(e, T),
                     k2 = k * sy(e + de / 2, T + de / 2 * k1),
                     k3 = k * sy(e + de / 2, T + de / 2 * k2),
                     k4 = k * sy(e + de, T + de * k3);
        T += de / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    check_relative("adiabatic temperature rise [K]",
                   p.temperature - th.initial_temperature,
                   T - th.initial_temperature,
                   0.01);
    check_relative("softened flow stress [Pa]",
                   p.stress[0],
                   sy(p.eps, p.temperature),
                   0.005);
  }
  // (4) Lemaitre damage, perfectly plastic, uniaxial stress.
  {
    auto m                = copper();
    m.johnson_cook.B      = 0;
    m.johnson_cook.C      = 0;
    m.lemaitre            = true;
    m.lemaitre_parameters = {0.05, 2e6, 1.0, 0.99};
    PointState p;
    p.yield = m.johnson_cook.A;
    const Material::Hydrodynamic<true, false> law(m, p.view());
    const double                              rate = 1000, dt = 2e-7;
    double                                    d = -0.5 * rate, eps = 0;
    while (eps < 0.3)
      {
        uniaxial_stress_step(law, p, rate, dt, d);
        eps += rate * dt;
      }
    const double nu = m.poissons_ratio, A = m.johnson_cook.A;
    const double R = 2. / 3 * (1 + nu) + 3 * (1 - 2 * nu) / 9;
    const double Y = A * A * R / (2 * m.youngs_modulus);
    const double phi =
      std::pow(Y / m.lemaitre_parameters.S, m.lemaitre_parameters.exponent) *
      (p.eps - m.lemaitre_parameters.threshold_plastic_strain);
    check_relative("Lemaitre damage at triaxiality 1/3", p.damage, phi, 0.005);
  }
  // (5) Mie-Grueneisen pressure by hand (copper of validation case 3).
  {
    Material::MaterialParameters m = copper();
    m.plasticity                   = false;
    m.eos                          = true;
    m.density                      = 8930;
    m.mie_gruneisen                = {3940, 1.489, 2.02};
    PointState p;
    p.energy = 2e4; // J/kg
    const Material::Hydrodynamic<false, true> law(m, p.view());
    for (const double J : {0.9, 1.1})
      {
        p.jacobian     = J;
        p.jacobian_eos = J;
        p.energy       = 2e4;
        p.pressure     = 0;
        double t[6] = {}, sf[6], work = 0, eroded = 0;
        law.finish(0, t, J, 6 * J, 0, 0, sf, work, eroded);
        const double mu = 1 / J - 1, r0 = 8930, c0 = 3940, s = 1.489, g = 2.02;
        const double pH = mu > 0 ? r0 * c0 * c0 * mu * (1 + mu) /
                                     std::pow(1 - (s - 1) * mu, 2) :
                                   r0 * c0 * c0 * mu;
        // Eq. 8 with the current density rho = rho_0 / J in the thermal term.
        const double ref = (1 - g * mu / 2) * pH + g * r0 / J * 2e4;
        check_relative("Mie-Gruneisen p at J = " + fmt(J) + " [Pa]",
                       p.pressure,
                       ref,
                       1e-12);
      }
  }
  // (6) lanes of a batch are independent.
  {
    using B                  = Simd::Batch;
    constexpr unsigned int W = Simd::width;
    auto                   m = copper();
    m.thermal                = true;
    m.eos                    = true;
    m.viscosity              = true;
    m.lemaitre               = true;
    m.jc_fracture            = true;
    m.mie_gruneisen          = {3940, 1.489, 2.02};
    m.viscosity_parameters   = {0.06, 1.5};
    m.lemaitre_parameters    = {0.05, 2e6, 1.0, 0.99};
    m.jc_fracture_parameters = {{0.54, 4.89, -3.03, 0.014, 1.12}};
    // Element arrays of W elements (the state layout of the kernel).
    struct Arrays
    {
      std::vector<double> deviator     = std::vector<double>(6 * W),
                          pressure     = std::vector<double>(W),
                          energy       = std::vector<double>(W),
                          eps          = std::vector<double>(W), yield,
                          rate         = std::vector<double>(W), temperature,
                          damage       = std::vector<double>(W),
                          fracture     = std::vector<double>(W),
                          strength     = std::vector<double>(W, 1e300),
                          stress       = std::vector<double>(6 * W),
                          volume0      = std::vector<double>(W, 1),
                          jacobian     = std::vector<double>(W, 1),
                          jacobian_eos = std::vector<double>(W, 1),
                          viscous      = std::vector<double>(W);
      std::vector<std::uint8_t> failed = std::vector<std::uint8_t>(W);
      Material::HydroState
      view()
      {
        Material::HydroState h{deviator.data(),
                               pressure.data(),
                               energy.data(),
                               eps.data(),
                               yield.data(),
                               rate.data(),
                               temperature.data(),
                               damage.data(),
                               fracture.data(),
                               strength.data(),
                               failed.data(),
                               stress.data(),
                               volume0.data(),
                               jacobian.data(),
                               jacobian_eos.data(),
                               nullptr,
                               nullptr,
                               nullptr};
        h.viscous_pressure = viscous.data();
        return h;
      }
    };
    auto fresh = [&]() {
      Arrays a;
      a.yield       = std::vector<double>(W, m.johnson_cook.A);
      a.temperature = std::vector<double>(W, 293);
      return a;
    };
    // Rate of deformation of lane l: volumetric and deviatoric mixes.
    auto rate_of = [](const unsigned int l, double(&Dm)[3][3]) {
      const double r = std::pow(10., 2 + 0.5 * l), c = std::cos(0.7 * l),
                   s       = std::sin(0.7 * l);
      const double D[3][3] = {{r * c, 0.3 * r * s, 0},
                              {0.3 * r * s, -0.4 * r, 0.1 * r},
                              {0, 0.1 * r, -0.2 * r * s}};
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          Dm[i][j] = D[i][j];
    };
    // One step of element set 'lanes' in one batch (as the kernel does).
    auto step_batch = [&](const Material::Hydrodynamic<true, true> &law,
                          Arrays                                   &a,
                          const bool(&good)[W],
                          const unsigned int(&idx)[W],
                          const double dt) {
      using namespace Time::Kernel;
      B      t[6], Db[6], J_mid, J, trD;
      double A2s[W][3][3], rA2[W];
      for (unsigned int l = 0; l < W; ++l)
        {
          double Dm[3][3], A1[3][3], A2[3][3], Bm[3][3];
          rate_of(idx[l], Dm);
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              {
                Bm[i][j]     = (i == j) - 0.5 * dt * Dm[i][j];
                A2[i][j]     = (i == j) + 0.5 * dt * Dm[i][j];
                A2s[l][i][j] = A2[i][j];
              }
          const double det_B = invert(Bm, A1);
          rA2[l]             = 1 / determinant(A2);
          J_mid[l]           = a.jacobian[idx[l]] / det_B;
          J[l]               = J_mid[l] / rA2[l];
          trD[l]             = Dm[0][0] + Dm[1][1] + Dm[2][2];
          double tl[6];
          for (unsigned int k = 0; k < 6; ++k)
            tl[k] = a.deviator[6 * idx[l] + k];
          push_forward(A1, det_B, tl);
          for (unsigned int k = 0; k < 6; ++k)
            t[k][l] = tl[k];
          const double Dr[6] = {
            Dm[0][0], Dm[1][1], Dm[2][2], Dm[0][1], Dm[0][2], Dm[1][2]};
          for (unsigned int k = 0; k < 6; ++k)
            Db[k][l] = Dr[k];
        }
      B work = law.update(idx, good, t, Db, dt, J_mid, J_mid);
      for (unsigned int l = 0; l < W; ++l)
        {
          double tl[6];
          for (unsigned int k = 0; k < 6; ++k)
            tl[k] = t[k][l];
          push_forward(A2s[l], rA2[l], tl);
          for (unsigned int k = 0; k < 6; ++k)
            t[k][l] = tl[k];
        }
      B      fs[6];
      double eroded = 0;
      law.finish(idx, good, t, J, 6 * J, trD, dt, fs, work, eroded);
      for (unsigned int l = 0; l < W; ++l)
        if (good[l])
          {
            for (unsigned int k = 0; k < 6; ++k)
              a.deviator[6 * idx[l] + k] = t[k][l];
            a.jacobian[idx[l]] = J[l];
          }
    };
    const double       dt = 2e-8;
    const unsigned int n  = 300;
    // All together, lane 5 failed (out of the continuum).
    Arrays together            = fresh();
    together.failed[5]         = 1;
    together.eps[5]            = 0.123;
    const Arrays before_failed = together;
    {
      const Material::Hydrodynamic<true, true> law(m, together.view());
      bool                                     good[W];
      unsigned int                             idx[W];
      for (unsigned int l = 0; l < W; ++l)
        {
          good[l] = law.active(l);
          idx[l]  = l;
        }
      for (unsigned int it = 0; it < n; ++it)
        step_batch(law, together, good, idx, dt);
    }
    // Each alone: lane 0 of a batch whose other lanes are not computed.
    double worst = 0, max_eps = 0;
    for (unsigned int e = 0; e < W; ++e)
      if (e != 5)
        {
          Arrays                                   alone = fresh();
          const Material::Hydrodynamic<true, true> law(m, alone.view());
          bool                                     good[W] = {true};
          unsigned int                             idx[W];
          for (unsigned int l = 0; l < W; ++l)
            idx[l] = e;
          for (unsigned int it = 0; it < n; ++it)
            step_batch(law, alone, good, idx, dt);
          auto diff = [&](const std::vector<double> &x,
                          const std::vector<double> &y,
                          const unsigned int         k) {
            return std::abs(x[k] - y[k]) / std::max(std::abs(y[k]), 1e-300);
          };
          using Field = std::vector<double> Arrays::*;
          for (const Field f : {&Arrays::pressure,
                                &Arrays::energy,
                                &Arrays::eps,
                                &Arrays::yield,
                                &Arrays::temperature,
                                &Arrays::damage,
                                &Arrays::fracture,
                                &Arrays::jacobian})
            if ((alone.*f)[e] != 0)
              worst = std::max(worst, diff(together.*f, alone.*f, e));
          for (unsigned int k = 0; k < 6; ++k)
            worst =
              std::max(worst, diff(together.stress, alone.stress, 6 * e + k));
          max_eps = std::max(max_eps, alone.eps[e]);
        }
    deallog << "batch of 7 histories: largest plastic strain " << fmt(max_eps)
            << std::endl;
    AssertThrow(max_eps > 0.01, ExcMessage("the histories must be plastic"));
    check_below("lanes together vs alone: largest relative difference",
                worst,
                1e-13);
    bool                              untouched = true;
    using Field                                 = std::vector<double> Arrays::*;
    for (const Field f : {&Arrays::pressure,
                          &Arrays::energy,
                          &Arrays::eps,
                          &Arrays::yield,
                          &Arrays::temperature,
                          &Arrays::damage,
                          &Arrays::fracture,
                          &Arrays::jacobian,
                          &Arrays::jacobian_eos,
                          &Arrays::rate})
      untouched = untouched && (together.*f)[5] == (before_failed.*f)[5];
    for (unsigned int k = 0; k < 6; ++k)
      untouched = untouched &&
                  together.stress[30 + k] == before_failed.stress[30 + k] &&
                  together.deviator[30 + k] == before_failed.deviator[30 + k];
    deallog << "failed lane untouched: " << (untouched ? "yes" : "NO")
            << std::endl;
    AssertThrow(untouched,
                ExcMessage("the law wrote to a failed element's lane"));
  }
  deallog << "OK" << std::endl;
}
