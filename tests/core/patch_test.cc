// Patch test: nodal velocities from a linear field v = A X (X the reference
// position) on an irregular tetrahedral mesh (a sphere) give the same D and
// the same stress in every element, and that stress is the solution of the
// Truesdell-rate ODE  dsigma/dt = l sigma + sigma l^T - tr(l) sigma + C:d
// with l = A (I + t A)^{-1}, integrated independently here by RK4.
#include <deal.II/base/tensor.h>

#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;
using dealii::Tensor;

int
main()
{
  initlog();
  const double E = 200e9, nu = 0.3, rho = 7800;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)),
               G      = E / (2 * (1 + nu));
  // A velocity gradient with stretch, shear and spin [1/s].
  const double       A[3][3] = {{20, 35, -10}, {-5, -15, 25}, {12, 8, 30}};
  const double       T       = 2e-3; // s: strains of several per cent
  std::ostringstream v;
  for (unsigned int i = 0; i < 3; ++i)
    v << (i ? "; " : "") << A[i][0] << "*x + " << A[i][1] << "*y + " << A[i][2]
      << "*z";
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
  set Bodies = ball
  set Materials = steel
  set Boundary conditions = motion
end
subsection Material steel
  set Model = hypoelastic
  set Density = 7800
  set Young's modulus = 200e9
  set Poisson's ratio = 0.3
end
subsection Body ball
  set Material = steel
  subsection Mesh
    set Shape = sphere
    set Radius = 0.01
    set Element size = 0.004
  end
end
subsection Boundary condition motion
  set Body = ball
  set Type = velocity
  set Selector = all
  set Velocity = )" + v.str() +
                          R"(
end
)";
  const AllParameters params = parameters(prm);
  Time::RunOptions    options;
  options.overwrite = true;
  options.verbose   = false;
  Time::Simulator sim(params, options);
  sim.setup();
  sim.run();
  const auto &el = sim.state().elements;
  deallog << "elements: " << el.n << std::endl;

  // Uniformity over the elements.
  double spread = 0, norm = 0;
  for (unsigned int k = 0; k < 6; ++k)
    norm = std::max(norm, std::abs(el.stress[k]));
  for (unsigned int e = 0; e < el.n; ++e)
    for (unsigned int k = 0; k < 6; ++k)
      spread = std::max(spread, std::abs(el.stress[6 * e + k] - el.stress[k]));
  check_below("max stress difference between elements / max |stress|",
              spread / norm,
              1e-10);

  // Reference: RK4 on the ODE with 20000 steps.
  Tensor<2, 3> Am;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      Am[i][j] = A[i][j];
  const Tensor<2, 3> I   = dealii::unit_symmetric_tensor<3>();
  auto               rhs = [&](const double t, const Tensor<2, 3> &s) {
    const Tensor<2, 3> l = Am * dealii::invert(I + t * Am);
    const Tensor<2, 3> d = 0.5 * (l + dealii::transpose(l));
    return Tensor<2, 3>(l * s + s * dealii::transpose(l) -
                        dealii::trace(l) * s + lambda * dealii::trace(d) * I +
                        2 * G * d);
  };
  Tensor<2, 3>       s;
  const unsigned int n  = 20000;
  const double       dt = sim.time() / n;
  for (unsigned int k = 0; k < n; ++k)
    {
      const double       t  = k * dt;
      const Tensor<2, 3> k1 = rhs(t, s);
      const Tensor<2, 3> k2 = rhs(t + dt / 2, s + dt / 2 * k1);
      const Tensor<2, 3> k3 = rhs(t + dt / 2, s + dt / 2 * k2);
      const Tensor<2, 3> k4 = rhs(t + dt, s + dt * k3);
      s += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  const unsigned int ii[6] = {0, 1, 2, 0, 0, 1}, jj[6] = {0, 1, 2, 1, 2, 2};
  double             err = 0;
  for (unsigned int k = 0; k < 6; ++k)
    err = std::max(err, std::abs(el.stress[k] - s[ii[k]][jj[k]]));
  deallog << "reference sigma_xx = " << fmt(s[0][0])
          << " Pa, sigma_xy = " << fmt(s[0][1]) << " Pa" << std::endl;
  check_below("max |sigma - sigma_ref| / max |sigma_ref|",
              err / s.norm(),
              1e-4);
  (void)rho;
  deallog << "OK" << std::endl;
}
