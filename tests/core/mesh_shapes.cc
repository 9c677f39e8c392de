// Every mesh source makes a body of the right size and mass: the volume of
// the tetrahedra against the analytic volume of the shape (box exact; the
// gmsh Taylor bar of ../shared/reference/meshes against pi r^2 L within 1 %;
// the CGAL-meshed torus within 3 %), and the lumped masses against rho V to
// round-off.  The volumes are the tetrahedra's, computed by the test from
// the positions and the connectivity (not the set-up's own volumes, from
// which it made the masses).  Cylinder and sphere (deal.II hexahedra split into
// tetrahedra) are facetted: their volume error must converge at second order
// (error at element size h/2 at least three times smaller than at h, and
// below 1.5 %).
#include <shatter/state/setup.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const std::string prm = R"(
subsection Simulation
  set End time = 1
end
subsection Scene
  set Bodies = box, cylinder, sphere, bar, torus
  set Materials = steel
end
subsection Material steel
  set Model = hypoelastic
  set Density = 8000
  set Young's modulus = 200e9
  set Poisson's ratio = 0.3
end
subsection Body box
  set Material = steel
  subsection Mesh
    set Shape = box
    set Lower corner = -0.01, 0, 0
    set Upper corner = 0.02, 0.01, 0.005
    set Element size = 0.002
  end
end
subsection Body cylinder
  set Material = steel
  subsection Mesh
    set Shape = cylinder
    set Radius = 0.01
    set Length = 0.03
    set Element size = 0.002
  end
end
subsection Body sphere
  set Material = steel
  subsection Mesh
    set Shape = sphere
    set Radius = 0.01
    set Element size = 0.002
  end
end
subsection Body bar
  set Material = steel
  subsection Mesh
    set Shape = gmsh
    set File name = )" SOURCE_DIR R"(/../../prm/meshes/taylor_bar_5k_mm.msh
    set Scale = 1e-3
  end
end
subsection Body torus
  set Material = steel
  subsection Mesh
    set Shape = implicit
    set Function expression = (R - sqrt(x^2 + y^2))^2 + z^2 - r^2
    set Function constants = R=0.02, r=0.008
    set Interior point = 0.02, 0, 0
    set Bounding radius = 0.06
    set Element size = 0.002
  end
end
)";
  const AllParameters params = parameters(prm);
  State::State        state;
  State::Setup        setup;
  State::build(params.scene, "test.prm", state, setup);

  const double reference[5] = {0.03 * 0.01 * 0.005,
                               M_PI * 0.01 * 0.01 * 0.03,
                               4. / 3 * M_PI * std::pow(0.01, 3),
                               M_PI * std::pow(3.8e-3, 2) * 25.4e-3,
                               2 * M_PI * M_PI * 0.02 * 0.008 * 0.008};
  const double tolerance[5] = {1e-12, 0.05, 0.05, 0.01, 0.03};
  double       error_coarse[5];
  // The tetrahedra's volumes from the positions and the connectivity,
  // computed here (not the set-up's volume0, from which it made the mass).
  const auto V = reference_volumes(state);
  for (unsigned int b = 0; b < setup.bodies.size(); ++b)
    {
      const auto &body   = setup.bodies[b];
      double      volume = 0, mass = 0;
      for (unsigned int e = body.element_begin; e < body.element_end; ++e)
        volume += V[e];
      for (unsigned int i = body.node_begin; i < body.node_end; ++i)
        mass += state.nodes.mass[i];
      deallog << body.name << ": "
              << (body.element_end - body.element_begin > 100 ?
                    "more than 100" :
                    "few")
              << " tetrahedra" << std::endl;
      check_relative(body.name + " volume [m^3]",
                     volume,
                     reference[b],
                     tolerance[b]);
      error_coarse[b] = std::abs(volume - reference[b]) / reference[b];
      check_relative(body.name + " lumped mass against rho V [kg]",
                     mass,
                     8000 * volume,
                     1e-12);
    }
  // Cylinder and sphere at half the element size.
  {
    std::string fine = prm;
    for (const std::string body : {"cylinder", "sphere"})
      {
        const auto at =
          fine.find("Element size = 0.002", fine.find("Body " + body));
        fine.replace(at, 20, "Element size = 0.001");
      }
    const AllParameters params_fine = parameters(fine);
    State::State        state_fine;
    State::Setup        setup_fine;
    State::build(params_fine.scene, "test.prm", state_fine, setup_fine);
    for (const unsigned int b : {1u, 2u})
      {
        const auto &body   = setup_fine.bodies[b];
        const auto  V_fine = reference_volumes(state_fine);
        double      volume = 0;
        for (unsigned int e = body.element_begin; e < body.element_end; ++e)
          volume += V_fine[e];
        const double error = std::abs(volume - reference[b]) / reference[b];
        check_below(body.name + " volume error at h/2", error, 0.015);
        check_relative(body.name + " volume error ratio h to h/2 above 3",
                       std::min(error_coarse[b] / error, 4.0),
                       4.0,
                       0.25);
      }
  }
  deallog << "OK" << std::endl;
}
