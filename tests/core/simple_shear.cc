// Simple shear to gamma = 1 with the Truesdell rate (paper eq. 5): the
// hypoelastic law sigma^{nabla T} = C:D under F = I + gamma e_x (x) e_y has the
// closed-form solution sigma_xy = G gamma, sigma_xx = G gamma^2,
// sigma_yy = sigma_zz = 0.  A Jaumann rate would give instead
// sigma_xy = G sin(gamma), sigma_xx = G (1 - cos gamma): the test also checks
// that the result is far from that.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const double      G = 80e9, nu = 0.3, E = 2 * G * (1 + nu);
  const double      T   = 1e-4; // s, so that gamma_dot = 1e4 1/s
  const std::string prm = R"(
subsection Simulation
  set End time = )" + std::to_string(T) +
                          R"(
  set Output directory = out
end
subsection Output
  set Write frames = false
  set History interval = 1000
end
subsection Scene
  set Bodies = cube
  set Materials = steel
  set Boundary conditions = shear
end
subsection Material steel
  set Model = hypoelastic
  set Density = 7850
  set Young's modulus = )" +
                          std::to_string(E) + R"(
  set Poisson's ratio = 0.3
end
subsection Body cube
  set Material = steel
  subsection Mesh
    set Shape = box
    set Upper corner = 0.01, 0.01, 0.01
    set Subdivisions = 2, 2, 2
  end
end
subsection Boundary condition shear
  set Body = cube
  set Type = velocity
  set Selector = all
  set Velocity = 1e4 * y; 0; 0
end
)";
  const AllParameters params = parameters(prm);
  Time::RunOptions    options;
  options.overwrite = true;
  options.verbose   = false;
  Time::Simulator sim(params, options);
  sim.setup();
  sim.run();

  const double gamma = 1e4 * sim.time();
  deallog << "gamma = " << fmt(gamma) << std::endl;
  AssertThrow(std::abs(gamma - 1) < 1e-12, ExcInternalError());

  const auto &el       = sim.state().elements;
  double      worst_xy = 0, worst_xx = 0, worst_yy = 0, worst_zz = 0;
  for (unsigned int e = 0; e < el.n; ++e)
    {
      const double *s = &el.stress[6 * e];
      worst_xy = std::max(worst_xy, std::abs(s[3] - G * gamma) / (G * gamma));
      worst_xx =
        std::max(worst_xx,
                 std::abs(s[0] - G * gamma * gamma) / (G * gamma * gamma));
      worst_yy = std::max(worst_yy, std::abs(s[1]) / (G * gamma));
      worst_zz = std::max(worst_zz, std::abs(s[2]) / (G * gamma));
    }
  check_below("max relative error of sigma_xy against G gamma", worst_xy, 1e-3);
  check_below("max relative error of sigma_xx against G gamma^2",
              worst_xx,
              1e-3);
  check_below("max |sigma_yy| / (G gamma)", worst_yy, 1e-3);
  check_below("max |sigma_zz| / (G gamma)", worst_zz, 1e-3);

  const double *s          = &el.stress[0];
  const double  jaumann_xy = G * std::sin(gamma);
  deallog << "sigma_xy / G = " << fmt(s[3] / G, 4) << " (Truesdell 1, Jaumann "
          << fmt(jaumann_xy / G, 4) << ")" << std::endl;
  AssertThrow(std::abs(s[3] - jaumann_xy) > 0.1 * G, ExcInternalError());
  deallog << "OK" << std::endl;
}
