// Self contact: a thin-walled hollow aluminium box (60 mm, walls 3 mm,
// Al 6061-T6 from the library) crushed between its bottom wall (fixed) and
// its top wall (driven down at 50 m/s, 45 mm in 0.9 ms): the side walls
// buckle and fold onto each other and onto the top and bottom walls.  At
// the end no surface node may lie inside an element of another part of the
// box (every barycentric coordinate > 0.05, i.e. deeper than 5 % of the
// element), checked for all surface nodes against all elements; and
// self-contact pairs must have been active.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const std::string prm = std::string(R"(
subsection Simulation
  set End time = 9e-4
  set Output directory = out
end
subsection Output
  set Write frames = false
  set History interval = 100
end
subsection Scene
  set Bodies = box
  set Materials = al
  set Boundary conditions = top, bottom
end
subsection Contact
  set Mesh contact = true
  set Friction coefficient = 0.2
end
subsection Boundary condition top
  set Body = box
  set Type = velocity
  set Selector = box
  set Box lower corner = -1, -1, 0.0269
  set Box upper corner = 1, 1, 1
  set Velocity = 0; 0; -50
end
subsection Boundary condition bottom
  set Body = box
  set Type = fixed
  set Selector = box
  set Box lower corner = -1, -1, -1
  set Box upper corner = 1, 1, -0.0269
end
subsection Material al
  set Library = )") + SHATTER_SOURCE_DIR +
                          R"(/prm/materials/al6061_t6.prm
end
subsection Body box
  set Material = al
  subsection Mesh
    set Shape = hollow box
    set Lower corner = -0.03, -0.03, -0.03
    set Upper corner = 0.03, 0.03, 0.03
    set Wall thickness = 0.003
    set Element size = 0.01
  end
end
)";
  const AllParameters params = parameters(prm);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  unsigned int max_pairs = 0;
  while (sim.time() < params.simulation.end_time * (1 - 1e-12))
    {
      sim.step();
      max_pairs = std::max(max_pairs, sim.contact_result().n_mesh_pairs);
    }
  const auto &nodes = sim.state().nodes;
  const auto &el    = sim.state().elements;
  // Surface nodes: vertices of faces that only one element has.
  std::map<std::array<unsigned int, 3>, unsigned int> faces;
  const unsigned int fv[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (unsigned int e = 0; e < el.n; ++e)
    for (const auto &f : fv)
      {
        std::array<unsigned int, 3> k = {el.nodes[e][f[0]],
                                         el.nodes[e][f[1]],
                                         el.nodes[e][f[2]]};
        std::sort(k.begin(), k.end());
        ++faces[k];
      }
  std::vector<bool> surface(nodes.n, false);
  for (const auto &f : faces)
    if (f.second == 1)
      for (const auto i : f.first)
        surface[i] = true;
  unsigned int n_inside = 0;
  double       worst    = 0;
  for (unsigned int e = 0; e < el.n; ++e)
    {
      const auto  &n = el.nodes[e];
      Tensor<2, 3> A;
      Point<3>     x0(nodes.x[3 * n[0]],
                  nodes.x[3 * n[0] + 1],
                  nodes.x[3 * n[0] + 2]);
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int d = 0; d < 3; ++d)
          A[d][a] = nodes.x[3 * n[a + 1] + d] - x0[d];
      const Tensor<2, 3> Ai = invert(A);
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          if (!surface[i] || i == n[0] || i == n[1] || i == n[2] || i == n[3])
            continue;
          Tensor<1, 3> r;
          for (unsigned int d = 0; d < 3; ++d)
            r[d] = nodes.x[3 * i + d] - x0[d];
          const Tensor<1, 3> l = Ai * r;
          const double m = std::min({1 - l[0] - l[1] - l[2], l[0], l[1], l[2]});
          worst          = std::max(worst, m);
          if (m > 0.05)
            ++n_inside;
        }
    }
  check_below("surface nodes inside another element (barycentric > 0.05)",
              n_inside,
              0.5);
  check_below("deepest surface node in another element (barycentric)",
              worst,
              0.05);
  deallog << "self-contact pairs were active: "
          << (max_pairs > 0 ? "yes" : "NO") << std::endl;
  AssertThrow(max_pairs > 0, ExcMessage("no self-contact pair was active"));
  deallog << "OK" << std::endl;
}
