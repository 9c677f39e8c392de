/**
 * @file
 * Subsection "Contact" (node-to-surface penalty contact between and within
 * bodies) and the subsections "Rigid plane NAME" of the planes listed in
 * Scene/Rigid planes.
 */
#ifndef shatter_contact_contact_parameters_h
#define shatter_contact_contact_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <shatter/base/parameters.h>

#include <string>

namespace shatter
{
  namespace Contact
  {
    struct ContactParameters
    {
      /** Node-to-surface contact of the meshes (between bodies). */
      bool mesh_contact;
      /** Also within one body (fragments of a body hitting each other). */
      bool self_contact;
      /**
       * How the meshes are kept apart. penalty: a spring on the
       * penetration (Penalty stiffness, scale).  kinematic: the impulse
       * that closes each slave's predicted penetration of the next step,
       * shared with the segment's nodes (momentum conserving, a perfectly
       * plastic collision of the contact nodes); what that collision
       * dissipates is put into the adjacent elements as heat (the shock's
       * entropy at the interface).
       */
      enum class Enforcement
      {
        penalty,
        kinematic
      } enforcement = Enforcement::penalty;
      /** Penalty stiffness: LS-DYNA SOFT = 0 (segment) or 1 (soft). */
      enum class Stiffness
      {
        segment,
        soft
      } stiffness;
      /** segment: k = scale K A^2 / V; soft: k = scale m / dt_e^2. */
      double penalty_scale;
      /** Normal viscous damping as a fraction of critical (LS-DYNA VDC). */
      double damping;
      /** Coulomb friction coefficient between meshes [-]. */
      double friction;
      /** Tangential (stick) stiffness over the normal stiffness [-]. */
      double tangential_ratio;
      /** Search skin as a fraction of the mean surface edge [-]. */
      double skin;
      /** Largest relative motion per step as a fraction of the thinnest
       *  surface element (no tunnelling) [-]. */
      double motion_limit;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input);
    };

    /**
     * A rigid half-space {(x - point(t)) . normal < 0} (ground, wall), fixed
     * or (kinematic walls) moving at a prescribed velocity.
     */
    struct RigidPlaneParameters
    {
      std::string name;
      /** A point of the plane at t = 0 [m]. */
      dealii::Tensor<1, 3> point;
      /** Unit normal pointing out of the rigid half-space. */
      dealii::Tensor<1, 3> normal;
      double               friction;
      /**
       * kinematic: a node that would cross the plane in a step is put on it
       * with its normal velocity (relative to the wall) removed and its
       * tangential velocity reduced by Coulomb friction on that impulse
       * (LS-DYNA *RIGIDWALL_PLANAR, OpenRadioss /RWALL); no stiffness, so
       * no limit on the time step.  penalty: a spring-dashpot
       * (Contact/Penalty stiffness and scale).
       */
      enum class Enforcement
      {
        penalty,
        kinematic
      } enforcement = Enforcement::kinematic;
      /** Velocity of a kinematic wall [m/s]. */
      dealii::Tensor<1, 3> velocity;
      /**
       * A kinematic wall gives a mesh node back the normal momentum it
       * took at impact as the unloading wave arrives (Time::NodeKick,
       * doc/theory.md section 8, wave release); false: the plain constraint, an
       * inelastic collision of every node it stops.
       */
      bool wave_release = true;
      /**
       * A kinematic plane with a ground material is the surface of an
       * elastic half-space of that material (one of Scene/Materials): the
       * normal traction of its impedance and a static stiffness, implicit
       * in the node pass (Time::NodeKick).  Empty: a rigid wall.
       */
      std::string ground_material;
      /** Thickness of the ground layer on a rigid base [m] (its static
       *  stiffness per area, rho c_p^2 / t). */
      double ground_thickness = 1;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input,
                       const std::string           &path);
    };
  } // namespace Contact
} // namespace shatter

#endif
