// The debris cloud's measurements (Output/Debris cloud, issue 34 item 3)
// against a cloud whose answers are known: an elastic steel ball (R = 3
// mm) flies rigidly at V = 1000 m/s along -z behind a bumper, an elastic
// plate 2 mm thick with a hole of 8 mm diameter (at rest, no contact, no
// gravity).  Exact: the cloud is the whole ball (its mass, its kinetic
// energy m V^2 / 2); its axial velocity quantile V and its radial one 0;
// its leading edge moves at V; the hole is 8 mm across (its boundary
// nodes lie on the cylinder, within 1 %); the 99 % mass quantile of the
// ball's axial positions lies 0.118 R behind its front (the cap of 1 % of
// a sphere's volume), within one element size.

#include <shatter/time/simulator.h>

#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const double        R = 0.003, V = 1000, h = 0.0008;
  const std::string   prm    = R"(
subsection Simulation
  set End time = 1e-5
  set Output directory = out
end
subsection Output
  set Frame interval = 1e-6
  set Write frames = false
  subsection Debris cloud
    set Bumper = bumper
    set Axis point = 0, 0, 0.002
    set Axis direction = 0, 0, -1
  end
end
subsection Scene
  set Bodies = ball, bumper
  set Materials = steel
  set Gravity = 0, 0, 0
end
subsection Material steel
  set Model = hypoelastic
  set Density = 7850
  set Young's modulus = 2e11
  set Poisson's ratio = 0.3
end
subsection Body ball
  set Material = steel
  set Initial velocity = 0, 0, -1000
  subsection Mesh
    set Shape = implicit
    set Function expression = sqrt(x^2 + y^2 + (z + 0.01)^2) - 0.003
    set Interior point = 0, 0, -0.01
    set Bounding radius = 0.0035
    set Element size = 0.0008
    set Facet distance ratio = 0.025
  end
end
subsection Body bumper
  set Material = steel
  subsection Mesh
    set Shape = implicit
    set Function expression = max(max(max(abs(x) - 0.01, abs(y) - 0.01), abs(z - 0.001) - 0.001), 0.004 - sqrt(x^2 + y^2))
    set Interior point = 0.007, 0, 0.001
    set Bounding radius = 0.022
    set Element size = 0.0008
    set Facet distance ratio = 0.025
  end
end
)";
  const AllParameters params = parameters(prm);
  double              mass = 0, z_front = 1;
  {
    Time::Simulator sim(params, quiet_run());
    sim.setup();
    const auto &nodes = sim.state().nodes;
    for (unsigned int i = 0; i < nodes.n; ++i)
      if (nodes.body[i] == 0)
        {
          mass += nodes.mass[i];
          z_front = std::min(z_front, nodes.x[3 * i + 2]);
        }
    sim.run();
  }
  // The rows of cloud.csv.
  std::ifstream                    in("out/cloud.csv");
  std::string                      line;
  std::vector<std::vector<double>> rows;
  std::getline(in, line);
  while (std::getline(in, line))
    {
      std::vector<double> row;
      std::stringstream   s(line);
      std::string         cell;
      while (std::getline(s, cell, ','))
        row.push_back(std::stod(cell));
      rows.push_back(row);
    }
  AssertThrow(rows.size() >= 10, ExcMessage("cloud.csv has too few rows"));
  const auto &first = rows[1], &last = rows.back();
  // Columns: time, step, hole, edge, axial, radial, mass, kinetic, particles,
  // molten.
  check_relative("hole diameter [m]", last[2], 0.008, 0.01);
  check_relative("cloud mass = the ball's [kg]", last[6], mass, 1e-10);
  check_relative("cloud kinetic energy m V^2 / 2 [J]",
                 last[7],
                 0.5 * mass * V * V,
                 1e-6);
  check_relative("axial velocity quantile [m/s]", last[4], V, 1e-6);
  check_below("radial velocity quantile / V", last[5] / V, 1e-6);
  check_below("mass faster than 1.1 V (none: all at V or at rest)",
              last[10],
              1e-12);
  check_relative("leading-edge speed between the frames [m/s]",
                 (last[3] - first[3]) / (last[0] - first[0]),
                 V,
                 1e-6);
  // s of the front at t: (0.002 - z_front) + V t, the rear face at s = 0.002.
  const double edge = -z_front + V * last[0] - 0.118 * R;
  check_relative("leading edge behind the rear face (99 % mass quantile) [m]",
                 last[3],
                 edge,
                 h / edge);
}
