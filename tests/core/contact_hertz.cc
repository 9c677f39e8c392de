// Hertz impact of a glass sphere (validation case 2, Chung & Ooi 2011:
// R = 10 mm, E = 48 GPa, nu = 0.2, rho = 2800, v = 10 m/s), meshed by CGAL
// with elements graded towards the contact point:
//  (a) on a rigid plane: contact time within 5 % and peak force within
//      10 % of Hertz with E* = E/(1 - nu^2);
//  (a') the same with the soft penalty (LS-DYNA SOFT=1, scale 0.1);
//  (b) on a thick free block of the same glass: Hertz with the combined
//      modulus E* = E/(2 (1 - nu^2)) and the reduced mass of the two bodies.
// Both: the total energy error (contact energy included) below 1 %, and in
// (b) the contact forces on the two bodies cancel (momentum exact).
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;

namespace
{
  const double R = 0.01, E = 48e9, nu = 0.2, rho = 2800, v0 = 10;

  const std::string sphere = R"(
subsection Material glass
  set Model = hypoelastic
  set Density = 2800
  set Young's modulus = 48e9
  set Poisson's ratio = 0.2
end
subsection Body ball
  set Material = glass
  set Initial velocity = 0, 0, -10
  subsection Mesh
    set Shape = implicit
    set Function expression = sqrt(x^2 + y^2 + (z - 0.010001)^2) - 0.01
    set Size function = min(0.0002 + 0.2 * sqrt(x^2 + y^2 + z^2), 0.003)
    set Interior point = 0, 0, 0.01
    set Bounding radius = 0.0105
    set Element size = 0.003
  end
end
subsection Contact
  set Penalty scale = 1
end
)";

  struct Impact
  {
    double contact_time = 0, peak_force = 0, max_energy_error = 0;
    double max_force_sum = 0;
    double masses[2]     = {0, 0};
  };

  Impact
  run(const std::string &prm, const bool block)
  {
    const AllParameters params = parameters(prm);
    Time::Simulator     sim(params, quiet_run());
    sim.setup();
    const auto &nodes = sim.state().nodes;
    Impact      r;
    for (unsigned int i = 0; i < nodes.n; ++i)
      r.masses[nodes.body[i]] += nodes.mass[i];
    double t_first = -1, t_last = -1;
    while (sim.time() < params.simulation.end_time * (1 - 1e-12))
      {
        sim.step();
        const auto & c = sim.contact_result();
        const double f = block ? c.body_force[0][2] : c.plane_force[0][2];
        if (f > 0)
          {
            if (t_first < 0)
              t_first = sim.time();
            t_last = sim.time();
          }
        r.peak_force = std::max(r.peak_force, f);
        if (block)
          r.max_force_sum = std::max(r.max_force_sum,
                                     (c.body_force[0] + c.body_force[1]).norm() /
                                       std::max(std::abs(f), 1.));
        r.max_energy_error =
          std::max(r.max_energy_error, std::abs(sim.energy().error()));
      }
    r.contact_time = t_last - t_first;
    return r;
  }

  void
  compare(const std::string &what, const Impact &r, const double Estar, const double m)
  {
    const double delta = std::pow(15 * m * v0 * v0 / (16 * Estar * std::sqrt(R)), 0.4);
    const double F     = 4. / 3 * Estar * std::sqrt(R) * std::pow(delta, 1.5);
    const double tc    = 2.9433 * delta / v0;
    deallog << what << ": Hertz delta_max = " << fmt(delta) << " m" << std::endl;
    check_relative(what + ": contact time [s]", r.contact_time, tc, 0.05);
    check_relative(what + ": peak force [N]", r.peak_force, F, 0.10);
    check_below(what + ": max relative energy error", r.max_energy_error, 0.01);
  }
} // namespace

int
main()
{
  initlog();
  const double m = rho * 4. / 3 * M_PI * R * R * R;
  // The sphere on the rigid plane z = 0, with extra entries.
  auto on_plane = [&](const std::string &directory, const std::string &extra) {
    return run(R"(
subsection Simulation
  set End time = 6e-5
  set Output directory = )" + directory + R"(
end
subsection Output
  set Write frames = false
end
subsection Scene
  set Bodies = ball
  set Materials = glass
  set Rigid planes = ground
end
subsection Rigid plane ground
  set Point = 0, 0, 0
  set Normal = 0, 0, 1
end
)" + sphere + extra,
               false);
  };
  compare("rigid plane", on_plane("out_plane", ""), E / (1 - nu * nu), m);
  compare("rigid plane, soft penalty",
          on_plane("out_soft", R"(
subsection Contact
  set Penalty stiffness = soft
  set Penalty scale = 0.1
end
)"),
          E / (1 - nu * nu),
          m);
  {
    const Impact r = run(R"(
subsection Simulation
  set End time = 7e-5
  set Output directory = out_block
end
subsection Output
  set Write frames = false
end
subsection Scene
  set Bodies = ball, block
  set Materials = glass
end
subsection Contact
  set Mesh contact = true
end
subsection Body block
  set Material = glass
  subsection Mesh
    set Shape = implicit
    set Function expression = max(max(abs(x) - 0.02, abs(y) - 0.02), max(-z - 0.02, z))
    set Size function = min(0.0002 + 0.2 * sqrt(x^2 + y^2 + z^2), 0.004)
    set Interior point = 0, 0, -0.01
    set Bounding radius = 0.035
    set Element size = 0.004
  end
end
)" + sphere,
                         true);
    const double m_star = r.masses[0] * r.masses[1] / (r.masses[0] + r.masses[1]);
    compare("deformable block", r, E / (2 * (1 - nu * nu)), m_star);
    check_below("block: |sum of the contact forces on the bodies| / force",
                r.max_force_sum,
                1e-10);
  }
  deallog << "OK" << std::endl;
}
