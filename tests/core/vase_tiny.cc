// A tiny porcelain vase (a few hundred tetrahedra, Shape = revolution)
// dropped at 25 m/s onto a rigid ground: the whole chain of the method --
// brittle failure, erosion, nodes turned into particles, eroding contact,
// fragments.  Asserted against conservation laws and an independent mass:
// every node's lumped mass is a quarter of its elements' rho V (volumes
// computed by the test from the positions, times the mass scaling's factor)
// to 1e-12 at the start and at the end (the particles keep the masses of
// their failed elements), the fragments' and the particles' masses add up
// to those references to 1e-12,
// the energy balance closes within 2 %, and the drop produces particles and
// more than one fragment (a 25 m/s impact puts about rho c v = 340 MPa into
// a material with a 40 MPa strength).

#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const std::string   prm    = R"(
subsection Simulation
  set End time = 1.5e-3
  set Output directory = out
  set Mass scaling time step = 3e-7
end
subsection Output
  set Write frames = false
  set Frame interval = 5e-4
end
subsection Scene
  set Bodies = vase
  set Materials = porcelain
  set Rigid planes = ground
  set Gravity = 0, 0, -9.81
end
subsection Material porcelain
  set Model = visco-elasto-plastic
  set Density = 2400
  set Young's modulus = 70e9
  set Poisson's ratio = 0.17
  set Damage = brittle
  set Artificial viscosity = true
  subsection Brittle
    set Tensile strength = 40e6
    set Fracture toughness = 2e6
    set Weibull modulus = 10
    set Seed = 1
  end
end
)" + tiny_vase_drop(25);
  const AllParameters params = parameters(prm);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  const auto &nodes = sim.state().nodes;
  // The reference: the elements' own masses from the geometry.
  const auto m_ref = reference_lumped_masses(sim.state(), 2400);
  double     m0    = 0;
  for (const double m : m_ref)
    m0 += m;
  check_below("start: largest |nodal mass - reference| / reference",
              largest_relative_difference(nodes.mass, m_ref),
              1e-12);
  const unsigned int n_cells = sim.state().elements.n;
  // A test-sized mesh (the lip's rim, followed by a chain of edges since
  // session 16, adds about 400 cells to this 6 mm wall).
  deallog << "a test-sized mesh (100 to 2000 tetrahedra): "
          << (n_cells >= 100 && n_cells <= 2000 ? "yes" : "NO") << std::endl;
  AssertThrow(n_cells >= 100 && n_cells <= 2000,
              ExcMessage("the tiny vase has " + std::to_string(n_cells) +
                         " cells"));
  sim.run(); // writes the last frame: the fragments at the end
  const double max_error   = sim.max_relative_energy_error();
  const auto  &f           = sim.fragment_statistics();
  double       m_particles = 0, m_particles_ref = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    if (sim.particle_system()->is_particle()[i])
      {
        m_particles += nodes.mass[i];
        m_particles_ref += m_ref[i];
      }
  deallog << "particles were created: " << (f.n_particles > 0 ? "yes" : "NO")
          << std::endl;
  AssertThrow(f.n_particles > 0, ExcMessage("no particle"));
  deallog << "more than one fragment: " << (f.n_fragments > 1 ? "yes" : "NO")
          << std::endl;
  AssertThrow(f.n_fragments > 1, ExcMessage("one fragment"));
  check_below("|fragment masses - initial mass| / initial mass",
              std::abs(f.total_mass - m0) / m0,
              1e-12);
  check_below("end: largest |nodal mass - reference| / reference",
              largest_relative_difference(nodes.mass, m_ref),
              1e-12);
  check_below("|particles' mass - their failed elements' masses| / that",
              std::abs(m_particles - m_particles_ref) / m_particles_ref,
              1e-12);
  check_below("max |energy error|", max_error, 0.02);
  deallog << "OK" << std::endl;
}
