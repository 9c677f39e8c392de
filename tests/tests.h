// Helpers of the shatter test suite (deal.II style): the test writes its
// figures to deallog, attached to the file "output" that numdiff compares
// with NAME.output, and asserts its tolerances itself with AssertThrow.
#ifndef shatter_tests_tests_h
#define shatter_tests_tests_h

#include <deal.II/base/logstream.h>

#include <shatter/base/exceptions.h>
#include <shatter/base/parameters.h>
#include <shatter/scene/all_parameters.h>
#include <shatter/time/simulator.h>
#include <shatter/verification/cases.h>

#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace shatter_tests
{
  inline std::ofstream logfile;

  inline void
  initlog()
  {
    logfile.open("output");
    dealii::deallog.attach(logfile, false);
    dealii::deallog.depth_console(0);
  }

  /** A number with three significant digits (robust in the .output). */
  inline std::string
  fmt(const double x, const int digits = 3)
  {
    std::ostringstream s;
    s << std::setprecision(digits) << x;
    return s.str();
  }


  /**
   * A rigid ground z = 0 with Coulomb friction @p mu and the soft penalty
   * of the paper's scenes (LS-DYNA SOFT=1, scale 0.1): subsections Rigid
   * plane ground and Contact (mesh contact on or off).
   */
  inline std::string
  soft_ground(const double mu, const bool mesh_contact)
  {
    return R"(
subsection Rigid plane ground
  set Normal = 0, 0, 1
  set Enforcement = penalty
  set Friction coefficient = )" +
           fmt(mu, 17) + R"(
end
subsection Contact
  set Mesh contact = )" +
           std::string(mesh_contact ? "true" : "false") + R"(
  set Penalty stiffness = soft
  set Penalty scale = 0.1
end
)";
  }

  /**
   * The scene blocks of the small porcelain vase of vase_tiny (a few
   * hundred tetrahedra) dropped at @p speed [m/s] with a tilt onto a rigid
   * ground with friction, soft penalty contact and, with @p mesh_contact,
   * contact between its fragments: subsections Body vase, Rigid plane
   * ground and Contact.
   */
  inline std::string
  tiny_vase_drop(const double speed, const bool mesh_contact = true)
  {
    return R"(
subsection Body vase
  set Material = porcelain
  set Rotation axis = 1, 0, 0
  set Rotation angle = 8
  set Translation = 0, 0, 0.004
  set Initial velocity = 0, 0, -)" +
           fmt(speed, 17) + R"(
  subsection Mesh
    set Shape = revolution
    set Profile = 0,0.003; 0.014,0.003; 0.02,0.008; 0.026,0.025; 0.02,0.045; 0.016,0.06
    set Wall thickness = 0.006
    set Element size = 0.008
  end
end
)" + soft_ground(0.3, mesh_contact);
  }

  /**
   * Log "what: computed X, reference Y, relative error < tol" and fail
   * the test if it is not.
   */
  inline void
  check_relative(const std::string &what,
                 const double       value,
                 const double       reference,
                 const double       tolerance)
  {
    const double error = std::abs(value - reference) / std::abs(reference);
    dealii::deallog << what << ": computed " << fmt(value) << ", reference "
                    << fmt(reference) << ", relative error < " << tolerance
                    << ": " << (error < tolerance ? "yes" : "NO") << std::endl;
    AssertThrow(error < tolerance,
                dealii::ExcMessage(what + ": relative error " +
                                   std::to_string(error) + " exceeds " +
                                   std::to_string(tolerance)));
  }

  /** Log "what < bound" for a small quantity and fail if it is not. */
  inline void
  check_below(const std::string &what, const double value, const double bound)
  {
    dealii::deallog << what << " < " << bound << ": "
                    << (std::abs(value) < bound ? "yes" : "NO") << std::endl;
    AssertThrow(std::abs(value) < bound,
                dealii::ExcMessage(what + " = " + std::to_string(value) +
                                   " is not below " + std::to_string(bound)));
  }

  /**
   * Log the notes of a verification case (shatter/verification/cases.h) and
   * assert each of its quantities against its reference and tolerance.
   */
  inline void
  check(const shatter::Verification::Result &r)
  {
    for (const auto &note : r.notes)
      dealii::deallog << note << std::endl;
    for (const auto &q : r.quantities)
      if (q.relative)
        check_relative(q.name, q.value, q.reference, q.tolerance);
      else
        check_below(q.name, q.value, q.tolerance);
  }

  /**
   * A roller boundary condition NAME on body @p body: the nodes within 1 nm
   * of the plane through @p point with normal @p normal keep no velocity
   * along it (the sides of a uniaxial-strain column).
   */
  inline std::string
  roller_condition(const std::string &name,
                   const std::string &body,
                   const std::string &point,
                   const std::string &normal)
  {
    return "subsection Boundary condition " + name + "\n  set Body = " + body +
           "\n  set Type = roller\n  set Selector = plane\n  set Plane point = " +
           point + "\n  set Normal = " + normal +
           "\n  set Tolerance = 1e-9\nend\n";
  }

  /**
   * A uniaxial-strain column of the library granite without damage (body
   * 'slab', 20 mm tall, @p width square, rollers on its four sides), 0.1
   * mm above z = 0 with the initial velocity @p velocity, no gravity, run
   * to @p end_time: the column tests' scene.  @p materials lists the
   * scene's materials (granite first), @p planes its rigid planes, and
   * @p extra is appended (the planes' and the other materials'
   * subsections).
   */
  inline std::string
  granite_column(const double       width,
                 const double       element_size,
                 const double       end_time,
                 const std::string &velocity,
                 const std::string &materials,
                 const std::string &planes,
                 const std::string &extra)
  {
    const std::string a = fmt(width, 17);
    return "subsection Simulation\n  set End time = " + fmt(end_time, 17) +
           "\n  set Output directory = out\nend\n"
           "subsection Output\n  set Write frames = false\n  set History interval = 1000\nend\n"
           "subsection Scene\n  set Bodies = slab\n  set Materials = " +
           materials + "\n  set Rigid planes = " + planes +
           "\n  set Boundary conditions = xlo, xhi, ylo, yhi\n  set Gravity = 0, 0, 0\nend\n"
           "subsection Material granite\n  set Library = granite\n  set Damage =\nend\n"
           "subsection Body slab\n  set Material = granite\n  set Translation = 0, 0, 1e-4\n"
           "  set Initial velocity = " +
           velocity +
           "\n  subsection Mesh\n    set Shape = box\n    set Lower corner = 0, 0, 0\n"
           "    set Upper corner = " +
           a + ", " + a +
           ", 0.02\n    set Element size = " + fmt(element_size, 17) +
           "\n  end\nend\n" +
           roller_condition("xlo", "slab", "0, 0, 0", "1, 0, 0") +
           roller_condition("xhi", "slab", a + ", 0, 0", "1, 0, 0") +
           roller_condition("ylo", "slab", "0, 0, 0", "0, 1, 0") +
           roller_condition("yhi", "slab", "0, " + a + ", 0", "0, 1, 0") +
           extra;
  }

  /**
   * The aluminium flyer of the hypervelocity tests: the library Al 6061-T6
   * without damage, a flyer 4 mm long landing at @p velocity [m/s] (along
   * -z, 10 um above) on a target 8 mm long, both 1 x 1 mm with rollers on
   * their sides (uniaxial strain), 0.25 mm elements of @p formulation,
   * through the kinematic mesh contact, run to @p end_time.
   */
  inline std::string
  aluminium_flyer(const double       velocity,
                  const std::string &formulation,
                  const double       end_time)
  {
    std::string text =
      "subsection Simulation\n  set End time = " + fmt(end_time, 17) +
      "\n  set Output directory = out\nend\n"
      "subsection Output\n  set Write frames = false\nend\n"
      "subsection Scene\n  set Bodies = flyer, target\n  set Materials = al\n"
      "  set Boundary conditions = fx, fy, tx, ty\n  set Gravity = 0, 0, 0\nend\n"
      "subsection Material al\n  set Library = al6061_t6\n  set Damage =\nend\n"
      "subsection Body flyer\n  set Material = al\n  set Element formulation = " +
      formulation + "\n  set Initial velocity = 0, 0, " + fmt(-velocity, 17) +
      "\n  subsection Mesh\n    set Shape = box\n    set Lower corner = 0, 0, 0.00001\n"
      "    set Upper corner = 0.001, 0.001, 0.00401\n    set Element size = 0.00025\n  end\nend\n"
      "subsection Body target\n  set Material = al\n  set Element formulation = " +
      formulation +
      "\n  subsection Mesh\n    set Shape = box\n    set Lower corner = 0, 0, -0.008\n"
      "    set Upper corner = 0.001, 0.001, 0\n    set Element size = 0.00025\n  end\nend\n"
      "subsection Contact\n  set Mesh contact = true\n  set Enforcement = kinematic\nend\n";
    // Rollers on both faces of x (boundary ids 0, 1) and of y (2, 3).
    for (const std::string body : {"flyer", "target"})
      for (const unsigned int d : {0u, 1u})
        text += "subsection Boundary condition " + std::string(1, body[0]) +
                (d == 0 ? "x" : "y") + "\n  set Body = " + body +
                "\n  set Type = roller\n  set Boundary ids = " +
                std::to_string(2 * d) + ", " + std::to_string(2 * d + 1) +
                "\n  set Normal = " + (d == 0 ? "1, 0, 0" : "0, 1, 0") +
                "\nend\n";
    return text;
  }

  /** Run options of the tests: overwrite the output, print nothing. */
  inline shatter::Time::RunOptions
  quiet_run()
  {
    shatter::Time::RunOptions options;
    options.overwrite = true;
    options.verbose   = false;
    return options;
  }

  /**
   * A cloud of 11^3 particles in free space: a body that starts as
   * particles (the nodes of a 1 cm box of 10^3 bricks, 1.6 mean radii
   * apart; rock: 2600 kg/m^3, E = 1e8 Pa, nu = 0.25), no gravity, no
   * planes.  The lattice starts with its pairs inside the cutoff (@p cutoff
   * mean radii) and expands.  @p velocity is the initial velocity ("vx,
   * vy, vz" [m/s]), @p damping the pair damping [-], @p steps the number
   * of steps.
   */
  inline std::string
  particle_cloud_prm(const std::string &velocity,
                     const double       damping,
                     const unsigned int steps,
                     const double       cutoff = 2.4)
  {
    std::ostringstream s;
    s << "subsection Simulation\n  set End time = 1\n  set Maximum number of steps = "
      << steps << "\n  set Output directory = out\nend\n"
      << "subsection Output\n  set Write frames = false\n  set History interval = 100\nend\n"
      << "subsection Scene\n  set Bodies = cloud\n  set Materials = rock\nend\n"
      << "subsection Particles\n  set Cutoff ratio = " << cutoff
      << "\n  set Pair damping = " << damping << "\nend\n"
      << "subsection Material rock\n  set Model = hypoelastic\n  set Density = 2600\n"
      << "  set Young's modulus = 1e8\n  set Poisson's ratio = 0.25\nend\n"
      << "subsection Body cloud\n  set Material = rock\n  set Start as particles = true\n"
      << "  set Initial velocity = " << velocity << "\n  subsection Mesh\n"
      << "    set Shape = box\n    set Lower corner = 0, 0, 0\n"
      << "    set Upper corner = 0.01, 0.01, 0.01\n    set Subdivisions = 10, 10, 10\n"
      << "  end\nend\n";
    return s.str();
  }

  /** Total linear momentum sum_i m_i v_i of the nodes [kg m/s]. */
  inline std::array<double, 3>
  total_momentum(const shatter::State::Nodes &nodes)
  {
    std::array<double, 3> p{};
    for (unsigned int i = 0; i < nodes.n; ++i)
      for (unsigned int d = 0; d < 3; ++d)
        p[d] += nodes.mass[i] * nodes.v[3 * i + d];
    return p;
  }

  /** |p1 - p0| / |p0|. */
  inline double
  relative_change(const std::array<double, 3> &p0,
                  const std::array<double, 3> &p1)
  {
    double err = 0, ref = 0;
    for (unsigned int d = 0; d < 3; ++d)
      {
        err += (p1[d] - p0[d]) * (p1[d] - p0[d]);
        ref += p0[d] * p0[d];
      }
    return std::sqrt(err / ref);
  }

  /**
   * The nodal pair forces of a particle system built afresh on the state
   * of @p sim, whose one body starts as particles (every node a particle,
   * its radius kept); @p params are the simulator's parameters.
   */
  inline std::vector<double>
  fresh_pair_forces(shatter::Time::Simulator     &sim,
                    const shatter::AllParameters &params)
  {
    const auto           &material = params.scene.materials[0];
    shatter::State::State state    = sim.state();
    std::fill(state.elements.failed.begin(), state.elements.failed.end(), 1);
    shatter::Particles::ParticleSystem system(params.particles,
                                              state,
                                              {material.bulk_modulus()});
    system.update(state, false);
    std::fill(state.nodes.force.begin(), state.nodes.force.end(), 0.);
    system.compute(state, 1e-7);
    return state.nodes.force;
  }

  /**
   * The volume of every tetrahedron from the reference positions and the
   * connectivity (|e_1 . (e_2 x e_3)| / 6), computed here and not taken
   * from the set-up's arrays: the independent reference of the mass tests.
   */
  inline std::vector<double>
  reference_volumes(const shatter::State::State &state)
  {
    const auto         &x0 = state.nodes.x0;
    std::vector<double> V(state.elements.n);
    for (unsigned int e = 0; e < state.elements.n; ++e)
      {
        const auto &n = state.elements.nodes[e];
        double      a[3][3];
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int d = 0; d < 3; ++d)
            a[k][d] = x0[3 * n[k + 1] + d] - x0[3 * n[0] + d];
        V[e] = std::abs(a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                        a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                        a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])) /
               6;
      }
    return V;
  }

  /**
   * Lumped nodal masses of a body of density @p rho from reference_volumes:
   * a quarter of each element's rho V to each of its nodes, times the
   * element's mass-scaling factor where the run scaled it.
   */
  inline std::vector<double>
  reference_lumped_masses(const shatter::State::State &state, const double rho)
  {
    const auto          V = reference_volumes(state);
    std::vector<double> m(state.nodes.n, 0.);
    for (unsigned int e = 0; e < state.elements.n; ++e)
      {
        const double s = state.elements.inertia_scale.empty() ?
                           1. :
                           state.elements.inertia_scale[e];
        for (const auto i : state.elements.nodes[e])
          m[i] += 0.25 * rho * V[e] * s;
      }
    return m;
  }

  /** The largest |a_i - b_i| / b_i. */
  inline double
  largest_relative_difference(const std::vector<double> &a,
                              const std::vector<double> &b)
  {
    double r = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      r = std::max(r, std::abs(a[i] - b[i]) / std::abs(b[i]));
    return r;
  }

  /** Parameters from a parameter text (kept alive by the caller). */
  inline shatter::AllParameters
  parameters(const std::string &text, const std::string &name = "test.prm")
  {
    return shatter::AllParameters::read(
      shatter::Parameters::InputFile::from_string(text, name));
  }

  /** The path of the scene @p name of the test suite (tests/core/scenes/):
   *  a .prm a user can run with shatter itself. */
  inline std::string
  scene_file(const std::string &name)
  {
    return std::string(SHATTER_SOURCE_DIR) + "/tests/core/scenes/" + name;
  }

  /** The text of the scene @p name (for tests that write variants of it). */
  inline std::string
  scene_text(const std::string &name)
  {
    std::ifstream in(scene_file(name));
    AssertThrow(in, dealii::ExcMessage("cannot read " + scene_file(name)));
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /** The parameters of the scene @p name with the overrides @p set
   *  ("Subsection/Entry=value", as shatter's --set). */
  inline shatter::AllParameters
  test_scene(const std::string &name, const std::vector<std::string> &set = {})
  {
    return shatter::AllParameters::read(
      shatter::Parameters::InputFile(scene_file(name), set));
  }
} // namespace shatter_tests

#endif
