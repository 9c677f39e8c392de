// Dynamic fragmentation of a brittle bar against the strain rate
// (../shared/reference/validation-cases.md, case 8).  A thin bar (0.02 x
// 0.02 mm section, one hexahedron across, split into tetrahedra) of a
// porcelain-like material (E 70 GPa, rho 2400, sigma_c 40 MPa with Weibull
// scatter m = 20, G_c 20.6 J/m^2: s_0 = E G_c / sigma_c^2 = 0.90 mm,
// eps_dot_0 = c sigma_c^3 / (E^2 G_c) = 3429 /s) is given a uniform
// expansion v = eps_dot (z - L/2) (the scene's 'Initial velocity' field,
// checked at the nodes) at five rates over two decades
// (eps_dot / eps_dot_0 = 0.3 .. 30), with free ends.  The mean length s of
// the interior fragments (the two at the ends are shortened by the free
// ends: no crack within about s_0 of one) is compared with Zhou, Molinari &
// Ramesh's fit to cohesive-law simulations, s/s_0 = 4.5 / (1 + 4.5
// (eps_dot/eps_dot_0)^(2/3)) (Appl. Phys. Lett. 88, 261918, 2006), within
// 35 %, and must stay below Grady's energy bound s_G = (24 G_c / (rho
// eps_dot^2))^(1/3); at the middle rate the fragment counts with elements
// of 20 and 14 um agree within 25 %.
#include <shatter/state/setup.h>
#include <shatter/time/simulator.h>

#include <numeric>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  constexpr double E = 70e9, rho = 2400, sigma_c = 40e6, G_c = 20.6;

  /** Number of fragments and the length of the interior ones. */
  struct Count
  {
    unsigned int n               = 0;
    double       interior_length = 0;
  };

  Count
  fragments(const double rate, const double L, const double h)
  {
    const double c      = std::sqrt(E / rho);
    const double t_fail = sigma_c / (E * rate);
    // Fragmentation ends within several t_0 = s_0 / c after the strength
    // is reached.
    const double      end = 4 * t_fail + 10 * 0.9e-3 / c;
    const std::string prm =
      R"(
subsection Simulation
  set End time = )" +
      fmt(end, 17) + R"(
  set Output directory = out
end
subsection Output
  set Write frames = false
end
subsection Scene
  set Bodies = bar
  set Materials = ceramic
end
subsection Material ceramic
  set Model = visco-elasto-plastic
  set Density = 2400
  set Young's modulus = 70e9
  set Poisson's ratio = 0.17
  set Damage = brittle
  subsection Brittle
    set Tensile strength = 40e6
    set Weibull modulus = 20
    set Fracture energy = 20.6
  end
end
subsection Body bar
  set Material = ceramic
  set Initial velocity = 0; 0; )" +
      fmt(rate, 17) + " * (z - " + fmt(0.5 * L, 17) + R"()
  subsection Mesh
    set Shape = box
    set Lower corner = 0, 0, 0
    set Upper corner = )" +
      fmt(h, 17) + ", " + fmt(h, 17) + ", " + fmt(L, 17) + R"(
    set Subdivisions = 1, 1, )" +
      std::to_string(static_cast<unsigned int>(L / h + 0.5)) + R"(
  end
end
)";
    const AllParameters params = parameters(prm);
    Time::Simulator     sim(params, quiet_run());
    sim.setup();
    // The expansion comes from the scene's 'Initial velocity' field alone
    // (the .prm route a user has); it must be the field asked for.
    const auto &nodes = sim.state().nodes;
    double      worst = 0;
    for (unsigned int i = 0; i < nodes.n; ++i)
      worst =
        std::max(worst,
                 std::abs(nodes.v[3 * i + 2] -
                          rate * (nodes.x0[3 * i + 2] - 0.5 * L)) +
                   std::abs(nodes.v[3 * i]) + std::abs(nodes.v[3 * i + 1]));
    AssertThrow(worst <= 1e-12 * rate * L,
                ExcMessage(
                  "the Initial velocity field is not v = rate (z - L/2)"));
    sim.run();
    check_below("max |energy error| at " + fmt(rate) + " /s",
                sim.max_relative_energy_error(),
                0.02);
    // The fragments: elements joined through faces of unbroken elements.
    // The two end fragments are shortened by the free ends (no crack
    // within about s_0 of an end); the mean is taken over the others, as
    // in an infinite bar.
    const auto               &el = sim.state().elements;
    const auto                nb = State::face_neighbours(el);
    std::vector<unsigned int> parent(el.n);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](unsigned int a) {
      while (parent[a] != a)
        a = parent[a] = parent[parent[a]];
      return a;
    };
    for (unsigned int e = 0; e < el.n; ++e)
      for (unsigned int f = 0; f < 4 && !el.broken(e); ++f)
        if (nb[4 * e + f] >= 0 && !el.broken(nb[4 * e + f]))
          parent[find(e)] = find(nb[4 * e + f]);
    std::vector<double> lo(el.n, L), hi(el.n, 0.);
    for (unsigned int e = 0; e < el.n; ++e)
      if (!el.broken(e))
        for (const auto i : el.nodes[e])
          {
            const unsigned int r = find(e);
            lo[r]                = std::min(lo[r], nodes.x0[3 * i + 2]);
            hi[r]                = std::max(hi[r], nodes.x0[3 * i + 2]);
          }
    Count result;
    for (unsigned int e = 0; e < el.n; ++e)
      if (!el.broken(e) && find(e) == e)
        {
          ++result.n;
          if (lo[e] > 1e-3 * h && hi[e] < L - 1e-3 * h)
            result.interior_length += hi[e] - lo[e];
        }
    return result;
  }
} // namespace

int
main()
{
  initlog();
  const double c      = std::sqrt(E / rho);
  const double s0     = E * G_c / (sigma_c * sigma_c);
  const double rate0  = c * sigma_c * sigma_c * sigma_c / (E * E * G_c);
  const double h      = 20e-6;
  unsigned int middle = 0;
  for (const double x : {0.3, 1., 3., 10., 30.})
    {
      const double rate  = x * rate0;
      const double zmr   = s0 * 4.5 / (1 + 4.5 * std::pow(x, 2. / 3));
      const double grady = std::cbrt(24 * G_c / (rho * rate * rate));
      // About 25 mean fragments in the bar.
      const double L = std::max(25 * zmr, 200 * h);
      const Count  f = fragments(rate, L, h);
      const double s = f.interior_length / std::max(f.n - 2., 1.);
      deallog << "eps_dot/eps_dot_0 = " << x << ": " << f.n << " fragments in "
              << fmt(L * 1e3) << " mm, mean interior length " << fmt(s * 1e3)
              << " mm, ZMR " << fmt(zmr * 1e3) << " mm" << std::endl;
      check_relative("mean fragment length / ZMR fit at eps_dot/eps_dot_0 = " +
                       fmt(x),
                     s / zmr,
                     1.,
                     0.35);
      check_below(
        "mean fragment length / Grady's bound at eps_dot/eps_dot_0 = " + fmt(x),
        s / grady,
        1.);
      if (x == 3.)
        middle = f.n;
    }
  {
    const double       x = 3., rate = x * rate0;
    const double       zmr  = s0 * 4.5 / (1 + 4.5 * std::pow(x, 2. / 3));
    const double       L    = std::max(25 * zmr, 200 * h);
    const unsigned int fine = fragments(rate, L, h / 1.4).n;
    check_relative("fragment count with 14 um / with 20 um elements",
                   double(fine) / middle,
                   1.,
                   0.25);
  }
  deallog << "OK" << std::endl;
}
