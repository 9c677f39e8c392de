// Elastic wave in a laterally confined bar (validation case 1,
// ../shared/reference/validation-cases.md): a steel bar of length L moving at
// v0 onto a fixed end carries the stress rho c_p v0 behind a front that runs
// at c_p = sqrt((lambda + 2G)/rho); the front stops the material at z when
// it passes at t = z/c_p, and reaches the free end at t = L/c_p, where the
// end velocity reverses from -v0 to +v0.  Checks (2 %): the mean plateau
// stress at mid-length, the time at which the nodes of the mid-length plane
// have lost half their velocity (L/2c_p), and the time at which the free end
// velocity crosses zero (L/c_p).  The mesh (0.5 mm) is fine enough that the
// dispersive smearing of the undamped front (an Airy-type front of width
// (h^2 z)^{1/3}) shifts these times by less than 2 %.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const double E = 210e9, nu = 0.3, rho = 7850, v0 = 10, L = 0.1;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  const double c      = std::sqrt((lambda + 2 * G) / rho);
  const double sigma  = rho * c * v0;
  const std::string prm = R"(
subsection Simulation
  set End time = )" + std::to_string(1.4 * L / c) + R"(
  set Output directory = out
end
subsection Output
  set Write frames = false
  set Probe points = 0.0005, 0.0005, 0.05
end
subsection Scene
  set Bodies = bar
  set Materials = steel
  set Boundary conditions = wall, sides_x, sides_y
end
subsection Material steel
  set Model = hypoelastic
  set Density = 7850
  set Young's modulus = 210e9
  set Poisson's ratio = 0.3
end
subsection Body bar
  set Material = steel
  set Initial velocity = 0, 0, -10
  subsection Mesh
    set Shape = box
    set Upper corner = 0.001, 0.001, 0.1
    set Element size = 0.0005
  end
end
)" + confined_bar_on_wall("bar");
  const AllParameters params = parameters(prm);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();

  const auto &       state = sim.state();
  const unsigned int probe = sim.writer().probes()[0].element;
  std::vector<unsigned int> free_end, mid;
  for (unsigned int i = 0; i < state.nodes.n; ++i)
    {
      if (std::abs(state.nodes.x0[3 * i + 2] - L) < 1e-9)
        free_end.push_back(i);
      if (std::abs(state.nodes.x0[3 * i + 2] - L / 2) < 1e-9)
        mid.push_back(i);
    }
  AssertThrow(!free_end.empty() && !mid.empty(), ExcInternalError());
  auto mean_vz = [&](const std::vector<unsigned int> &set) {
    double v = 0;
    for (const auto i : set)
      v += state.nodes.v[3 * i + 2] / set.size();
    return v;
  };

  double plateau = 0, plateau_time = 0, t_old = 0, t_mid = -1, t_end = -1;
  double v_mid_old = -v0, v_end_old = -v0;
  while (sim.time() < params.simulation.end_time * (1 - 1e-12))
    {
      sim.step();
      // v is v_{n+1/2}: crossings are interpolated at half steps.
      const double t     = sim.time();
      const double dt    = t - t_old;
      const double th    = t_old + dt / 2;
      const double v_mid = mean_vz(mid), v_end = mean_vz(free_end);
      if (t_mid < 0 && v_mid >= -v0 / 2)
        t_mid = th - dt + dt * (-v0 / 2 - v_mid_old) / (v_mid - v_mid_old);
      if (t_end < 0 && v_end >= 0)
        t_end = th - dt + dt * (0 - v_end_old) / (v_end - v_end_old);
      if (t > 0.7 * L / c && t < 1.3 * L / c)
        {
          plateau += -state.elements.stress[6 * probe + 2] * dt;
          plateau_time += dt;
        }
      v_mid_old = v_mid;
      v_end_old = v_end;
      t_old     = t;
    }
  deallog << "c_p = " << fmt(c, 5) << " m/s, rho c_p v0 = " << fmt(sigma)
          << " Pa" << std::endl;
  check_relative("mean stress at mid-length over 0.7..1.3 L/c [Pa]",
                 plateau / plateau_time,
                 sigma,
                 0.02);
  check_relative("mid-length plane at half velocity [s]", t_mid, L / (2 * c), 0.02);
  check_relative("free-end velocity reversal [s]", t_end, L / c, 0.02);
  deallog << "OK" << std::endl;
}
