// Symmetric flyer-plate impact, copper at 1000 m/s (validation case 3,
// ../shared/reference/validation-cases.md): by symmetry, a strength-free
// copper bar in uniaxial strain moving at v/2 = 500 m/s onto a fixed wall.
// The linear U_s-u_p Hugoniot gives u_p = 500 m/s, U_s = c0 + s u_p =
// 4684.5 m/s (relative to the unshocked material, i.e. in the reference
// coordinate), P = rho0 U_s u_p = 20.92 GPa.  Checks within 2 %: the
// plateau pressure behind the shock and the shock speed between two
// stations (arrival of half the plateau pressure).
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const double rho0 = 8930, c0 = 3940, s = 1.489, up = 500;
  const double Us = c0 + s * up, P = rho0 * Us * up;
  const double L  = 0.02;
  const std::string prm = R"(
subsection Simulation
  set End time = 3.2e-6
  set Output directory = out
end
subsection Output
  set Write frames = false
  set Probe points = 0.0005, 0.0005, 0.005; 0.0005, 0.0005, 0.012
end
subsection Scene
  set Bodies = bar
  set Materials = copper
  set Boundary conditions = wall, sides_x, sides_y
end
subsection Material copper
  set Model = hypoelastic
  set Density = 8930
  # strength-free: a shear modulus of 0.4 MPa against 21 GPa of pressure
  set Young's modulus = 1e6
  set Poisson's ratio = 0.3
  set Equation of state = mie-gruneisen
  set Artificial viscosity = true
  subsection Mie-Gruneisen
    set Bulk sound speed = 3940
    set Hugoniot slope = 1.489
    set Gruneisen parameter = 2.02
  end
end
subsection Body bar
  set Material = copper
  set Initial velocity = 0, 0, -500
  subsection Mesh
    set Shape = box
    set Upper corner = 0.001, 0.001, 0.02
    set Element size = 0.00025
  end
end
)" + confined_bar_on_wall("bar");
  const AllParameters params = parameters(prm);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  const auto &state = sim.state();
  const auto &probes = sim.writer().probes();
  double      Z[2], t_arrival[2] = {-1, -1}, p_old[2] = {0, 0}, t_old = 0;
  for (unsigned int k = 0; k < 2; ++k)
    {
      Z[k] = 0;
      for (const auto n : state.elements.nodes[probes[k].element])
        Z[k] += 0.25 * state.nodes.x0[3 * n + 2];
    }
  double plateau = 0, plateau_time = 0;
  while (sim.time() < params.simulation.end_time * (1 - 1e-12))
    {
      sim.step();
      const double t = sim.time();
      for (unsigned int k = 0; k < 2; ++k)
        {
          const double p = state.elements.pressure[probes[k].element];
          if (t_arrival[k] < 0 && p >= 0.5 * P)
            t_arrival[k] = t_old + (t - t_old) * (0.5 * P - p_old[k]) / (p - p_old[k]);
          p_old[k] = p;
        }
      // Behind the shock at the first station, before any release.
      if (t_arrival[0] > 0 && t > t_arrival[0] + 0.4e-6)
        {
          plateau += p_old[0] * (t - t_old);
          plateau_time += t - t_old;
        }
      t_old = t;
    }
  AssertThrow(t_arrival[0] > 0 && t_arrival[1] > 0, ExcMessage("no shock arrival"));
  deallog << "Hugoniot: U_s = " << fmt(Us, 5) << " m/s, P = " << fmt(P, 4) << " Pa"
          << std::endl;
  check_relative("plateau pressure behind the shock [Pa]", plateau / plateau_time, P, 0.02);
  check_relative("shock speed between the stations [m/s]",
                 (Z[1] - Z[0]) / (t_arrival[1] - t_arrival[0]),
                 Us,
                 0.02);
  check_below("relative energy error", sim.energy().error(), 0.01);
  (void)L;
  (void)rho0;
  deallog << "OK" << std::endl;
}
