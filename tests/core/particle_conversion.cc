// Element -> particle conversion (paper section 3.2): elements are failed
// by hand (the slab of centroids 0.2 L < x < 0.8 L of a box, leaving two
// end layers); exactly the nodes all
// of whose elements failed become particles (checked against a brute-force
// count over all elements), no new vertices appear, the mass stays the
// cube's rho L^3 (exact for the box mesh) to 1e-12, the particles carry
// their failed elements' masses (rho V / 4 per element and node, volumes
// computed by the test), and momentum is conserved to round-off over the
// following steps (no external force).  With every element mass-scaled,
// the particles still have their nodes' reference volume (not mass / rho).
// Eroding contact: the master segments are then exactly the faces of
// unfailed elements without an unfailed neighbour (brute force over all
// faces), and the slaves their vertices plus the particles.
#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const AllParameters params = test_scene("particle_conversion.prm");
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  auto              &state   = sim.state();
  auto              &el      = state.elements;
  const auto        &nodes   = state.nodes;
  const unsigned int n_nodes = nodes.n;
  for (unsigned int e = 0; e < el.n; ++e)
    {
      double cx = 0;
      for (const auto i : el.nodes[e])
        cx += 0.25 * nodes.x0[3 * i];
      if (cx > 0.002 && cx < 0.008)
        el.failed[e] = 1;
    }
  // Brute force: a node is a particle iff every element holding it failed.
  std::vector<bool> expected(nodes.n, true);
  for (unsigned int e = 0; e < el.n; ++e)
    if (!el.failed[e])
      for (const auto i : el.nodes[e])
        expected[i] = false;
  unsigned int n_expected = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    n_expected += expected[i];

  // The mass of the 1 cm glass cube: rho L^3, exact for the box mesh.
  const double m0    = 2500 * 1e-6;
  const auto   m_ref = reference_lumped_masses(state, 2500);
  double       m_sum = 0, p0[3] = {0, 0, 0};
  for (unsigned int i = 0; i < nodes.n; ++i)
    {
      m_sum += nodes.mass[i];
      for (unsigned int d = 0; d < 3; ++d)
        p0[d] += nodes.mass[i] * nodes.v[3 * i + d];
    }
  check_relative("lumped mass of the cube against rho L^3 [kg]",
                 m_sum,
                 m0,
                 1e-12);
  sim.run();
  const auto *ps = sim.particle_system();
  AssertThrow(ps != nullptr, ExcMessage("no particle system"));
  unsigned int mismatches = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    mismatches += (ps->is_particle()[i] != 0) != expected[i];
  deallog << "particles: " << ps->n_particles() << " of " << nodes.n
          << " nodes, expected " << n_expected << std::endl;
  AssertThrow(n_expected > 10 && ps->n_particles() == n_expected,
              ExcMessage("wrong number of particles"));
  check_below("nodes whose particle state differs from the rule",
              mismatches,
              0.5);
  check_below("new vertices", double(nodes.n) - n_nodes, 0.5);
  const auto &E = sim.energy();
  check_below("relative mass change against rho L^3",
              (E.mass - m0) / m0,
              1e-12);
  double m_particles = 0, m_particles_ref = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    if (ps->is_particle()[i])
      {
        m_particles += nodes.mass[i];
        m_particles_ref += m_ref[i];
      }
  check_relative(
    "particles' mass against their failed elements' rho V / 4 [kg]",
    m_particles,
    m_particles_ref,
    1e-12);
  const double pn = std::sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]);
  double       dp = 0;
  for (unsigned int d = 0; d < 3; ++d)
    dp += (E.momentum[d] - p0[d]) * (E.momentum[d] - p0[d]);
  check_below("relative momentum change after 200 steps",
              std::sqrt(dp) / pn,
              1e-12);
  // Brute-force surface of the remaining mesh.
  std::map<std::array<unsigned int, 3>, unsigned int> faces;
  const unsigned int fv[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (unsigned int e = 0; e < el.n; ++e)
    if (!el.failed[e])
      for (const auto &f : fv)
        {
          std::array<unsigned int, 3> k = {el.nodes[e][f[0]],
                                           el.nodes[e][f[1]],
                                           el.nodes[e][f[2]]};
          std::sort(k.begin(), k.end());
          ++faces[k];
        }
  unsigned int      n_surface = 0;
  std::vector<bool> slave(nodes.n, false);
  for (const auto &f : faces)
    if (f.second == 1)
      {
        ++n_surface;
        for (const auto i : f.first)
          slave[i] = true;
      }
  unsigned int n_slaves = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    n_slaves += slave[i] || expected[i];
  const auto *c = sim.contact_solver();
  AssertThrow(c != nullptr, ExcMessage("no contact"));
  check_below("master segments - faces of the remaining surface",
              double(c->n_segments()) - n_surface,
              0.5);
  check_below("slave nodes - (surface vertices + particles)",
              double(c->n_slaves()) - n_slaves,
              0.5);
  // Fragments: the two end layers and the particles; the end layers hold
  // the nodes with x <= 0.2 L and x >= 0.8 L.
  const auto &fs     = sim.fragment_statistics();
  double      m_left = 0, m_right = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    {
      if (nodes.x0[3 * i] < 0.0021)
        m_left += m_ref[i];
      if (nodes.x0[3 * i] > 0.0079)
        m_right += m_ref[i];
    }
  deallog << "fragments: " << fs.n_fragments << " (" << fs.n_mesh_fragments
          << " mesh pieces and " << fs.n_particles << " particles)"
          << std::endl;
  AssertThrow(fs.n_mesh_fragments == 2 && fs.n_particles == n_expected &&
                fs.n_fragments == 2 + n_expected,
              ExcMessage("wrong fragments"));
  double sum = 0;
  for (const auto m : fs.masses)
    sum += m;
  check_below("fragment masses: relative difference of the sum to rho L^3",
              (sum - m0) / m0,
              1e-12);
  check_relative("largest fragment's mass fraction",
                 fs.largest_fraction,
                 std::max(m_left, m_right) / m0,
                 1e-12);

  // Mass scaling adds mass, not volume: the same conversion with every
  // element's mass scaled up gives particles of their nodes' reference
  // volume (a quarter of each failed element's V, from the test's own
  // volumes), not of mass / rho.
  {
    const AllParameters params_scaled =
      test_scene("particle_conversion.prm",
                 {"Simulation/Mass scaling time step=1e-6"});
    Time::Simulator scaled(params_scaled, quiet_run());
    scaled.setup();
    auto &s_el = scaled.state().elements;
    for (unsigned int e = 0; e < s_el.n; ++e)
      s_el.failed[e] = el.failed[e];
    const auto V_ref = reference_volumes(scaled.state());
    scaled.run();
    const auto *sp = scaled.particle_system();
    AssertThrow(sp != nullptr && sp->n_particles() == n_expected,
                ExcMessage("wrong number of particles with mass scaling"));
    std::vector<double> V_node(nodes.n, 0.);
    for (unsigned int e = 0; e < s_el.n; ++e)
      for (const auto i : s_el.nodes[e])
        V_node[i] += 0.25 * V_ref[e];
    double V_particles = 0, V_expected = 0, m_scaled = 0;
    for (unsigned int k = 0; k < sp->n_particles(); ++k)
      {
        const double r = sp->radii()[k];
        V_particles += 4 * M_PI / 3 * r * r * r;
        V_expected += V_node[sp->nodes()[k]];
        m_scaled += scaled.state().nodes.mass[sp->nodes()[k]];
      }
    const bool scaled_up = m_scaled > 2 * 2500 * V_expected;
    deallog << "mass scaling made the particles' mass more than 2 rho V: "
            << (scaled_up ? "yes" : "NO") << std::endl;
    AssertThrow(scaled_up, ExcMessage("the mass scaling did not act"));
    check_relative(
      "particles' volume with mass scaling against their nodes' V/4 [m^3]",
      V_particles,
      V_expected,
      1e-12);
  }
  deallog << "OK" << std::endl;
}
