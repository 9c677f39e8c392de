#include <deal.II/base/utilities.h>

#include <shatter/contact/contact_parameters.h>

#include <cmath>

using namespace dealii;

namespace shatter
{
  namespace Contact
  {
    void
    ContactParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Contact");
      prm.declare_entry("Mesh contact",
                        "false",
                        Patterns::Bool(),
                        "Node-to-surface penalty contact between the bodies "
                        "(every boundary node and particle is a slave, every "
                        "boundary triangle a master segment, renewed when "
                        "elements fail). Rigid planes work without it.");
      prm.declare_entry("Self contact",
                        "true",
                        Patterns::Bool(),
                        "With mesh contact: also between parts of one body "
                        "(a node's own faces and elements are excluded).");
      prm.declare_entry("Enforcement",
                        "penalty",
                        Patterns::Selection("penalty|kinematic"),
                        "How the meshes are kept apart. penalty: a spring on "
                        "the penetration (Penalty stiffness and scale), "
                        "elastic, for impacts of a few hundred m/s at most. "
                        "kinematic: the impulse that closes each slave node's "
                        "penetration predicted for the next step, shared with "
                        "the segment's nodes in proportion to their masses "
                        "(momentum conserved exactly, no stiffness and no "
                        "time-step limit; a perfectly plastic collision of "
                        "the contact nodes), its dissipation put into the "
                        "adjacent elements of visco-elasto-plastic bodies as "
                        "heat: the choice for hypervelocity impacts, where a "
                        "penalty lets the nodes through (an aluminium flyer "
                        "at 6.7 km/s passes the segment penalty).");
      prm.declare_entry("Penalty stiffness",
                        "segment",
                        Patterns::Selection("segment|soft"),
                        "segment: k = scale K A^2/V from the bulk modulus K, "
                        "area A and volume V of the segment's element (LS-DYNA "
                        "SOFT=0); soft: k = scale m*/dt_e^2 from the pair's "
                        "mass and the element time step (SOFT=1). Either "
                        "way the contact stiffness enters the stable time "
                        "step.");
      prm.declare_entry(
        "Penalty scale",
        "auto",
        Patterns::Anything(),
        "Scale of the penalty stiffness [-], > 0, or auto: 1 "
        "for Penalty stiffness = segment, 0.1 for soft (LS-DYNA's "
        "SOFSCL). Larger: less penetration, smaller time step. "
        "The Hertz study in doc/validation.md (segment): contact "
        "time +23 % at 0.1, +4 % at 0.5, -0.7 % at 1; soft at "
        "0.1: -2 %.");
      prm.declare_entry("Friction coefficient",
                        "0",
                        Patterns::Double(0),
                        "Coulomb friction coefficient between meshes [-].");
      prm.declare_entry("Normal damping",
                        "0",
                        Patterns::Double(0, 1),
                        "Viscous damping of the normal penalty force as a "
                        "fraction of critical damping of the pair [-] "
                        "(LS-DYNA VDC/100); it damps the rattling of bodies "
                        "resting on penalty springs. The force never pulls.");
      prm.declare_entry("Tangential stiffness ratio",
                        "1",
                        Patterns::Double(0),
                        "Stiffness of the elastic stick predictor over the "
                        "normal penalty stiffness [-].");
      prm.declare_entry("Search skin",
                        "0.3",
                        Patterns::Double(0),
                        "Verlet skin of the contact search as a fraction of "
                        "the mean surface edge [-]: the candidate pairs are "
                        "renewed when nodes have moved half of it.");
      prm.declare_entry("Motion limit",
                        "0.3",
                        Patterns::Double(0.01, 1),
                        "The time step keeps the relative motion of contact "
                        "nodes per step below this fraction of the thinnest "
                        "surface element [-], so that no node tunnels through "
                        "a wall.");
      prm.leave_subsection();
    }

    void
    ContactParameters::parse_parameters(ParameterHandler            &prm,
                                        const Parameters::InputFile &input)
    {
      prm.enter_subsection("Contact");
      mesh_contact = prm.get_bool("Mesh contact");
      self_contact = prm.get_bool("Self contact");
      enforcement  = prm.get("Enforcement") == "kinematic" ?
                       Enforcement::kinematic :
                       Enforcement::penalty;
      stiffness    = prm.get("Penalty stiffness") == "soft" ? Stiffness::soft :
                                                              Stiffness::segment;
      const std::string scale = Utilities::trim(prm.get("Penalty scale"));
      if (scale == "auto")
        penalty_scale = stiffness == Stiffness::soft ? 0.1 : 1.;
      else
        {
          penalty_scale = -1;
          try
            {
              penalty_scale = Utilities::string_to_double(scale);
            }
          catch (...)
            {
              Parameters::throw_entry_error(
                input,
                "Contact",
                "Penalty scale",
                "'" + scale +
                  "' is not a number; accepted: auto "
                  "(1 segment, 0.1 soft) or a scale > 0");
            }
        }
      if (!(penalty_scale > 0) || !std::isfinite(penalty_scale))
        Parameters::throw_entry_error(
          input,
          "Contact",
          "Penalty scale",
          "0 would switch off all contact, the rigid "
          "planes included; accepted: a scale > 0 (0.1 "
          "to 1), or auto");
      friction         = prm.get_double("Friction coefficient");
      damping          = prm.get_double("Normal damping");
      tangential_ratio = prm.get_double("Tangential stiffness ratio");
      skin             = prm.get_double("Search skin");
      motion_limit     = prm.get_double("Motion limit");
      prm.leave_subsection();
    }

    void
    RigidPlaneParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Point",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "A point of the plane [m].");
      prm.declare_entry("Normal",
                        "0, 0, 1",
                        Parameters::vector_pattern(),
                        "Normal pointing out of the rigid half-space, "
                        "towards the bodies (need not be unit).");
      prm.declare_entry("Friction coefficient",
                        "0",
                        Patterns::Double(0),
                        "Coulomb friction coefficient against this plane [-].");
      prm.declare_entry(
        "Enforcement",
        "kinematic",
        Patterns::Selection("penalty|kinematic"),
        "How the plane stops the nodes and particles. "
        "kinematic: a node that would cross the plane in a "
        "step is put on it, its normal velocity relative to "
        "the plane removed and its tangential velocity "
        "reduced by Coulomb friction on that impulse (LS-DYNA "
        "*RIGIDWALL_PLANAR, OpenRadioss /RWALL): no stiffness "
        "and no limit on the time step; the kinetic energy "
        "it takes is booked as external work; the default. "
        "penalty: a spring and dashpot (subsection Contact): a "
        "compliant ground, whose stiffness enters the time step.");
      prm.declare_entry("Velocity",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "Velocity of the plane [m/s] (kinematic only): its "
                        "point moves as Point + Velocity t.");
      prm.declare_entry(
        "Ground material",
        "",
        Patterns::Anything(),
        "Kinematic only. Empty: a rigid wall. A material of "
        "Scene/Materials (e.g. Library = concrete, wood, soil, "
        "steel): the plane is the surface of an elastic "
        "ground of it (its Density, Young's modulus and "
        "Poisson's ratio), a layer 'Ground thickness' thick on "
        "a rigid base: a node pressed into it with its contact "
        "area A feels the radiation traction rho_g c_p,g A u "
        "of the ground's impedance and the layer's static "
        "stiffness rho_g c_p,g^2 A / t, implicit in the node "
        "pass (no step limit), and Coulomb friction; a slab "
        "landing flat feels v Z Z_g / (Z + Z_g) until the "
        "layer's stiffness takes over (after about t / c_p,g). "
        "The energy it radiates is booked as the plane's work.");
      prm.declare_entry("Ground thickness",
                        "1",
                        Patterns::Double(0),
                        "Thickness t of the ground layer of 'Ground material' "
                        "on a rigid base [m] (a concrete floor slab: 0.2; the "
                        "waves reflected by the base are not modelled).");
      prm.declare_entry(
        "Wave release",
        "true",
        Patterns::Bool(),
        "Kinematic only. true: the wall gives a mesh node "
        "back the normal momentum it took when it stopped "
        "the node, as its holding force falls (the unloading "
        "wave arriving) and when the node leaves, never more "
        "energy than it took: an elastic body leaves the wall "
        "as elasticity says, at its impact speed and without "
        "ringing (doc/theory.md section 8, wave release). false: the plain "
        "constraint, which stops every node dead (an "
        "inelastic collision of the node's mass: a slab 3 "
        "elements thick loses a sixth of its energy to the "
        "wall). Particles always meet the plain constraint.");
    }

    void
    RigidPlaneParameters::parse_parameters(ParameterHandler            &prm,
                                           const Parameters::InputFile &input,
                                           const std::string           &path)
    {
      const auto p = Parameters::parse_point(prm.get("Point"), path + "/Point");
      const auto n =
        Parameters::parse_point(prm.get("Normal"), path + "/Normal");
      for (unsigned int d = 0; d < 3; ++d)
        {
          point[d]  = p[d];
          normal[d] = n[d];
        }
      if (!(normal.norm() > 0))
        Parameters::throw_entry_error(input,
                                      path,
                                      "Normal",
                                      "must be a non-zero vector");
      normal /= normal.norm();
      friction    = prm.get_double("Friction coefficient");
      enforcement = prm.get("Enforcement") == "kinematic" ?
                      Enforcement::kinematic :
                      Enforcement::penalty;
      const auto w =
        Parameters::parse_point(prm.get("Velocity"), path + "/Velocity");
      for (unsigned int d = 0; d < 3; ++d)
        velocity[d] = w[d];
      wave_release     = prm.get_bool("Wave release");
      ground_material  = prm.get("Ground material");
      ground_thickness = prm.get_double("Ground thickness");
      if (!(ground_thickness > 0))
        Parameters::throw_entry_error(input,
                                      path,
                                      "Ground thickness",
                                      "must be > 0 [m]");
      if (!ground_material.empty() && enforcement != Enforcement::kinematic)
        Parameters::throw_entry_error(
          input,
          path,
          "Ground material",
          "is only for 'Enforcement = kinematic' (the "
          "half-space acts in the node pass)");
      if (enforcement == Enforcement::penalty && velocity.norm() > 0)
        Parameters::throw_entry_error(
          input,
          path,
          "Velocity",
          "is only for 'Enforcement = kinematic' (a "
          "penalty plane is fixed)");
    }
  } // namespace Contact
} // namespace shatter
