// The batched elementary functions of the element kernels
// (shatter/base/simd.h) against glibc's correctly rounded ones, on the
// ranges the constitutive laws use them on (2 000 000 arguments each,
// fixed seed): exp on [-700, 700], log on [1e-300, 1e300] and near 1,
// eps^n for eps in [1e-9, 10] and n in [0.1, 1] (Johnson-Cook hardening),
// cube root on [1e-30, 1e30] (element length of the viscosity).  Bound:
// 2 ulp for exp and log, 4 ulp for the cube root, 2 (1 + |n ln eps|) ulp
// for the power (the rounding of n ln eps).  The domain ends are documented:
// exp below -708 is 0, log of 0 is that of the smallest normal double.
#include <shatter/base/simd.h>

#include <random>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;
using namespace dealii;

namespace
{
  /** Distance of @p a from @p ref in units in the last place of ref. */
  double
  ulps(const double a, const double ref)
  {
    const double r = std::abs(ref);
    return std::abs(a - ref) / (std::nextafter(r, HUGE_VAL) - r);
  }

  template <class Draw, class Fast, class Reference>
  double
  max_ulps(std::mt19937_64 &g,
           const Draw      &draw,
           const Fast      &fast,
           const Reference &reference)
  {
    double worst = 0;
    for (unsigned int it = 0; it < 2000000 / Simd::width; ++it)
      {
        Simd::Batch x;
        for (unsigned int l = 0; l < Simd::width; ++l)
          x[l] = draw(g);
        const Simd::Batch y = fast(x);
        for (unsigned int l = 0; l < Simd::width; ++l)
          worst = std::max(worst, ulps(y[l], reference(x[l])));
      }
    return worst;
  }
} // namespace

int
main()
{
  initlog();
  std::mt19937_64 g(20261213);
  using B = Simd::Batch;
  std::uniform_real_distribution<> u(0, 1);

  const double e = max_ulps(
    g,
    [&](auto &g) { return -700 + 1400 * u(g); },
    [](B x) { return Simd::exp(x); },
    [](double x) { return std::exp(x); });
  check_below("exp on [-700, 700]: max error [ulp]", e, 2);

  const double l = max_ulps(
    g,
    [&](auto &g) { return std::pow(10., -300 + 600 * u(g)); },
    [](B x) { return Simd::log(x); },
    [](double x) { return std::log(x); });
  check_below("log on [1e-300, 1e300]: max error [ulp]", l, 2);

  const double l1 = max_ulps(
    g,
    [&](auto &g) { return 1 + 1e-3 * (2 * u(g) - 1); },
    [](B x) { return Simd::log(x); },
    [](double x) { return std::log(x); });
  check_below("log on [0.999, 1.001]: max error [ulp]", l1, 2);

  // exp(n ln x) carries the rounding of n ln x: its relative error is
  // about (1 + |n ln x|) 2^-53 (glibc's pow uses an extended log and is
  // correctly rounded); the bound is stated in those units.
  double p = 0;
  for (const double n : {0.1, 0.31, 0.5, 0.73, 1.0})
    for (unsigned int it = 0; it < 400000 / Simd::width; ++it)
      {
        B x;
        for (unsigned int l = 0; l < Simd::width; ++l)
          x[l] = std::pow(10., -9 + 10 * u(g));
        const B y = Simd::pow(x, n);
        for (unsigned int l = 0; l < Simd::width; ++l)
          p = std::max(p,
                       ulps(y[l], std::pow(x[l], n)) /
                         (1 + std::abs(n * std::log(x[l]))));
      }
  check_below(
    "eps^n, eps in [1e-9, 10], n in [0.1, 1]: max error [ulp / (1 + |n ln eps|)]",
    p,
    2);

  const double c = max_ulps(
    g,
    [&](auto &g) { return std::pow(10., -30 + 60 * u(g)); },
    [](B x) { return Simd::cbrt(x); },
    [](double x) { return std::cbrt(x); });
  check_below("cube root on [1e-30, 1e30]: max error [ulp]", c, 4);

  // The domain ends.
  B       x  = {-800., -708.5, 0., 1e-320, 709., 1., 2., 0.5};
  const B ex = Simd::exp(x), lx = Simd::log(x);
  check_below("exp(-800)", ex[0], 1e-300);
  check_below("exp(-708.5) (no subnormal results)", ex[1], 1e-300);
  check_relative("exp(709)", ex[4], std::exp(709.), 1e-15);
  check_relative("log(0) = log of the smallest normal double",
                 lx[2],
                 std::log(std::numeric_limits<double>::min()),
                 1e-15);
  check_relative("log(1e-320)",
                 lx[3],
                 std::log(std::numeric_limits<double>::min()),
                 1e-15);
  check_below("log(1)", lx[5], 1e-300);
  check_relative("log(2)", lx[6], std::log(2.), 1e-16);
  deallog << "OK" << std::endl;
}
