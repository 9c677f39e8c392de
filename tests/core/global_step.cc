// The global stable time step (Simulation/Stable time step = global,
// time/global_step.h).
// (1) The operator: the assembled tangent K of an irregular tetrahedral
//     mesh is symmetric (u.Kv = v.Ku to 1e-12) and has the rigid-body modes
//     in its null space (translation and infinitesimal rotation, |K r| below
//     1e-9 of |K| |r|).
// (2) The estimate: Lanczos' omega_g^2 (Ritz value plus residual) against
//     the largest eigenvalue of the dense M^-1/2 K M^-1/2 (LAPACK): within
//     2 %, and not below it by more than 0.5 %; the global step is at least
//     the element bound (Irons' theorem: omega_g <= max_e omega_e).
// (3) Stability: the free vibration of the energy test (which runs on the
//     global step, the default) keeps its energy error below 1e-3 on the
//     element bound too; at safety 1.3 on the global step it blows up (the
//     estimate is close to the true limit, not a conservative guess).
// (4) The Taylor bar (validation case 4) on the global step meets its
//     references, agrees with the element bound's run within 1 % on every
//     figure, and takes at least 20 % fewer cycles.
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/vector.h>

#include <shatter/base/exceptions.h>
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{

  double
  dot(const std::vector<double> &a, const std::vector<double> &b)
  {
    double s = 0;
    for (unsigned int k = 0; k < a.size(); ++k)
      s += a[k] * b[k];
    return s;
  }
} // namespace

int
main()
{
  initlog();
  {
    const AllParameters params = test_scene("global_step_cylinder.prm");
    Time::Simulator     sim(params, quiet_run());
    sim.setup();
    const auto *g = sim.global_stable_step();
    AssertThrow(g != nullptr, ExcInternalError());
    const auto        &nodes = sim.state().nodes;
    const unsigned int n     = 3 * nodes.n;
    deallog << "mesh: " << sim.state().elements.n << " tetrahedra, " << nodes.n
            << " nodes" << std::endl;
    auto K = [&](const std::vector<double> &u) {
      std::vector<double> y(n);
      g->stiffness_product(u.data(), y.data());
      return y;
    };
    std::vector<double> u(n), v(n), t(n), r(n);
    std::uint64_t       seed   = 12345;
    auto                random = [&] {
      seed = seed * 6364136223846793005ull + 1442695040888963407ull;
      return double(seed >> 11) / double(1ull << 53) - 0.5;
    };
    for (unsigned int i = 0; i < nodes.n; ++i)
      for (unsigned int d = 0; d < 3; ++d)
        {
          u[3 * i + d] = random();
          v[3 * i + d] = random();
          t[3 * i + d] = d == 0 ? 1. : 0.;
        }
    // Infinitesimal rotation about an axis through the centroid.
    const double w[3] = {0.3, -0.5, 0.8};
    for (unsigned int i = 0; i < nodes.n; ++i)
      {
        const double *x = &nodes.x[3 * i];
        r[3 * i]        = w[1] * x[2] - w[2] * x[1];
        r[3 * i + 1]    = w[2] * x[0] - w[0] * x[2];
        r[3 * i + 2]    = w[0] * x[1] - w[1] * x[0];
      }
    const auto   Ku = K(u), Kv = K(v);
    const double norm_K =
      std::sqrt(dot(Ku, Ku) / dot(u, u)); // |K u| / |u|: a scale of |K|
    check_below("symmetry |u.Kv - v.Ku| / (|K| |u| |v|)",
                (dot(u, Kv) - dot(v, Ku)) /
                  (norm_K * std::sqrt(dot(u, u) * dot(v, v))),
                1e-12);
    const auto Kt = K(t), Kr = K(r);
    check_below("translation |K t| / (|K| |t|)",
                std::sqrt(dot(Kt, Kt) / dot(t, t)) / norm_K,
                1e-9);
    check_below("rotation |K r| / (|K| |r|)",
                std::sqrt(dot(Kr, Kr) / dot(r, r)) / norm_K,
                1e-9);

    // The dense M^-1/2 K M^-1/2 and its largest eigenvalue.
    LAPACKFullMatrix<double> A(n, n);
    std::vector<double>      e(n);
    for (unsigned int j = 0; j < n; ++j)
      {
        std::fill(e.begin(), e.end(), 0.);
        e[j]              = 1 / std::sqrt(nodes.mass[j / 3]);
        const auto column = K(e);
        for (unsigned int i = 0; i < n; ++i)
          A(i, j) = column[i] / std::sqrt(nodes.mass[i / 3]);
      }
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < i; ++j)
        A(i, j) = A(j, i) = 0.5 * (A(i, j) + A(j, i));
    Vector<double>     values;
    FullMatrix<double> vectors;
    A.compute_eigenvalues_symmetric(-1e300, 1e300, 0, values, vectors);
    double lambda_max = 0;
    for (unsigned int i = 0; i < values.size(); ++i)
      lambda_max = std::max(lambda_max, values[i]);
    const auto &est = g->last_estimate();
    deallog << "Lanczos: " << est.iterations << " steps, Ritz value "
            << fmt(est.ritz) << ", residual " << fmt(est.residual) << " 1/s^2"
            << std::endl;
    check_relative("omega_g^2 (Lanczos) against the dense eigenvalue [1/s^2]",
                   est.omega2(),
                   lambda_max,
                   0.02);
    AssertThrow(est.omega2() > 0.995 * lambda_max,
                ExcMessage("the estimate is below the largest eigenvalue"));
    const double dt_exact = 2 / std::sqrt(lambda_max);
    deallog << "global step 2/omega_g over the element bound: "
            << fmt(dt_exact / g->last_element_step()) << std::endl;
    AssertThrow(
      dt_exact >= g->last_element_step(),
      ExcMessage("Irons' bound violated: the element bound exceeds 2/omega_g"));
    check_relative("the run's global step against 2/omega_g [s]",
                   g->last_global_step(),
                   dt_exact,
                   0.01);
  }
  {
    // The default is the global step (the energy test runs on it); here
    // the element bound's run, and the global step past its limit.
    Verification::Settings s;
    s.stable_time_step = "element";
    s.directory        = "out_vibration";
    check(Verification::free_vibration(s));
    bool blew_up       = false;
    s.stable_time_step = "global";
    s.time_step_factor = 1.3;
    try
      {
        Verification::free_vibration(s);
      }
    catch (const ExcBlowUp &)
      {
        blew_up = true;
      }
    deallog << "safety 1.3 on the global step blows up: "
            << (blew_up ? "yes" : "NO") << std::endl;
    AssertThrow(blew_up,
                ExcMessage("safety 1.3 on the global step ran stably"));
  }
  {
    // The Taylor bar on both steps: the same deformation in fewer cycles.
    Verification::Settings s;
    s.directory        = "out_taylor_element";
    s.stable_time_step = "element";
    const auto element = Verification::taylor_bar(s);
    s.directory        = "out_taylor_global";
    s.stable_time_step = "global";
    const auto global  = Verification::taylor_bar(s);
    check(global);
    for (unsigned int k = 0; k < global.quantities.size(); ++k)
      if (global.quantities[k].relative)
        check_relative(global.quantities[k].name +
                         " (global) against the element bound's",
                       global.quantities[k].value,
                       element.quantities[k].value,
                       0.01);
    deallog << "cycles: " << global.steps << " on the global step, "
            << element.steps << " on the element bound" << std::endl;
    AssertThrow(global.steps < 0.8 * element.steps,
                ExcMessage(
                  "the global step saves less than 20 % of the cycles"));
  }
  deallog << "OK" << std::endl;
}
