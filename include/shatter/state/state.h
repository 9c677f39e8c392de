/**
 * @file
 * The flat arrays the time step runs on (structure of arrays).  Only this
 * module owns them; the kernels get them by reference.  Built once from the
 * deal.II meshes (see state/setup.h).
 */
#ifndef shatter_state_state_h
#define shatter_state_state_h

#include <shatter/state/tetrahedron.h>

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace shatter
{
  namespace State
  {
    /**
     * Node arrays, 3 doubles per node for vectors (x0, y0, z0, x1, ...).
     */
    struct Nodes
    {
      unsigned int n = 0;
      /** Reference (placed, t = 0) positions [m]. */
      std::vector<double> x0;
      /** Current positions x_n [m]. */
      std::vector<double> x;
      /** Velocities v_{n-1/2} before, v_{n+1/2} after the node pass [m/s]. */
      std::vector<double> v;
      /** Lumped (row-sum) mass [kg]. */
      std::vector<double> mass;
      /**
       * Reference nodal volume sum_e V_0/4 over all the node's elements
       * [m^3], fixed at set-up: the one nodal volume (a particle's volume
       * and radius, the contact penalty's), independent of mass scaling.
       */
      std::vector<double> lumped_volume;
      /**
       * Averaged nodal pressure elements (empty unless a body uses them):
       * nodal reference volume sum_e V_0/4 and current volume ratio [-].
       */
      std::vector<double> volume0;
      std::vector<double> volume_ratio;
      /**
       * Averaged nodal pressure: 1 where the set of unfailed elements
       * around the node changed in the last step (its volume0 is the sum
       * over the unfailed ones), so that its ratio jumped.
       */
      std::vector<std::uint8_t> average_changed;
      /** Index into the boundary-condition records, -1: free. */
      std::vector<int> constraint;
      /** Body of each node. */
      std::vector<unsigned int> body;
      /**
       * Internal nodal forces, accumulated by the element pass (element
       * blocks of one colour share no node, so the accumulation is free of
       * races and its order is fixed) and consumed by the node pass [N].
       */
      std::vector<double> force;
      /**
       * Kinematic walls (empty without them): the wall a node is on (k + 1,
       * 0: none), the normal momentum the wall took from it at impact and
       * still owes it [kg m/s], and the energy the wall took in this
       * contact, the most it may give back [J] (Time::NodeKick).
       */
      std::vector<std::uint8_t> wall_contact;
      std::vector<double>       wall_impulse;
      std::vector<double>       wall_energy;
      /** The largest holding force of this contact and its envelope,
       *  decaying over four wave times [N]. */
      std::vector<double> wall_force_peak;
      std::vector<double> wall_force_envelope;
      /**
       * Element slots of each node (CSR): slots[slot_offset[i] ..
       * slot_offset[i+1]) are 4 * element + local vertex.
       */
      std::vector<unsigned int> slot_offset;
      std::vector<unsigned int> slots;

      /** Checkpoints (shatter/base/archive.h). */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &n &x0 &x &v &mass &lumped_volume &volume0 &volume_ratio
          &average_changed &constraint &body &force &wall_contact &wall_impulse
            &wall_energy &wall_force_peak &wall_force_envelope &slot_offset
              &slots;
      }
    };

    /**
     * Element arrays of the linear tetrahedra.
     */
    struct Elements
    {
      unsigned int n = 0;
      /** The four node indices. */
      std::vector<std::array<unsigned int, 4>> nodes;
      /** Selective mass scaling: factor on the element's density in the
       *  lumped mass and the stable step (empty: none). */
      std::vector<double> inertia_scale;
      /** When not empty, the element pass writes each element's
       *  (omega/2)^2 bound here [1/s^2] (mass scaling at the start). */
      std::vector<double> rate2;
      /** When not empty, the element pass writes each element's tangent
       *  for the global stable-step estimate (time/global_step.h), 2 per
       *  element: lambda/rho and 2 mu/rho times the viscosity's factor on
       *  the squared frequency [m^2/s^2]; 0 for failed elements. */
      std::vector<double> tangent;
      /** Elements whose (omega/2)^2 exceeds this fail (erosion by time
       *  step) [1/s^2]; infinite: off. */
      double erosion_rate2 = std::numeric_limits<double>::infinity();
      /** Elements compressed to a volume ratio J below this fail [-]; 0:
       *  only inverted elements (which stop the run without erosion). */
      double erosion_min_ratio = 0;
      /** Reference shape gradients dN_a/dX, 12 per element [1/m]. */
      std::vector<double> grad0;
      /** Reference volume V_0 [m^3]. */
      std::vector<double> volume0;
      /** 1 / (6 V_0), for the volume ratio in the element kernel [1/m^3]. */
      std::vector<double> inverse_six_volume0;
      /**
       * Cauchy stress, 6 per element in deal.II's unrolled order of a
       * SymmetricTensor<2,3>: xx, yy, zz, xy, xz, yz [Pa].
       */
      std::vector<double> stress;
      /** Volume ratio J = det F = V / V_0 at the current step [-]. */
      std::vector<double> jacobian;
      /** Body of each element. */
      std::vector<unsigned int> body;

      /**
       * State of the hydrodynamic model (material/hydrodynamic.h), empty
       * unless some material uses it.
       */
      std::vector<double> deviator;       ///< s_bar, 6 per element [Pa]
      std::vector<double> pressure;       ///< p [Pa]
      std::vector<double> energy;         ///< e [J/kg]
      std::vector<double> plastic_strain; ///< eps_p [-]
      /** Static flow stress sigma_y(eps_p, T) at the reference rate [Pa]. */
      std::vector<double> yield_stress;
      /** Plastic strain rate of the last plastic step: the first guess of
       *  the next return [1/s]. */
      std::vector<double> plastic_rate;
      /** The share of the plastic work per mass that is not heat, (1 -
       *  eta) W_p (EOS with temperature: T follows from the internal
       *  energy less this) [J/kg]. */
      std::vector<double>       stored_energy;
      std::vector<double>       temperature; ///< T [K]
      std::vector<double>       damage;      ///< phi [-]
      std::vector<double>       fracture;    ///< Johnson-Cook sum [-]
      std::vector<double>       strength;    ///< brittle strength [Pa]
      std::vector<std::uint8_t> failed;      ///< 1: removed
      /** Volume ratio the EOS used at the last step (nodal average or J) [-].
       */
      std::vector<double> jacobian_eos;
      /** Artificial viscosity q of the last step (in the forces of t_n,
       *  for the trapezoidal q dV of the energy) [Pa]; empty unless some
       *  material has a viscosity. */
      std::vector<double> viscous_pressure;

      /**
       * State of the smeared-crack brittle model (material/hydrodynamic.h,
       * doc/theory.md 7.6), empty unless some material uses it.
       */
      std::vector<double> crack_damage; ///< d in [0, 1] [-]
      /** Largest equivalent strain sigma_eq / E reached (history) [-]. */
      std::vector<double> crack_kappa;
      /** Strain at the end of softening, 2 G_f / (h sigma_e); 0: no crack [-].
       */
      std::vector<double> crack_strain;
      /** Largest damage rate v_c / h [1/s]. */
      std::vector<double> crack_rate;
      /** Energy dissipated by the crack [J]. */
      std::vector<double> crack_energy;
      /** Unit normal of the crack plane, 3 per element (current frame). */
      std::vector<double> crack_normal;
      /** 1 once fully cracked (d = 1): a fragment boundary. */
      std::vector<std::uint8_t> cracked;
      /** Fully cracked elements whose (omega/2)^2 exceeds this are eroded
       *  [1/s^2]; infinite: off. */
      double crack_erosion_rate2 = std::numeric_limits<double>::infinity();

      /** Broken: failed (removed) or fully cracked (a fragment boundary). */
      bool
      broken(const unsigned int e) const
      {
        return (!failed.empty() && failed[e]) ||
               (!cracked.empty() && cracked[e]);
      }

      /** Checkpoints (shatter/base/archive.h). */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &n &nodes &inertia_scale &rate2 &erosion_rate2 &erosion_min_ratio
          &grad0 &volume0 &inverse_six_volume0 &stress &jacobian &body &deviator
            &pressure &energy &plastic_strain &yield_stress &plastic_rate
              &temperature &damage &fracture &strength &failed &jacobian_eos
                &viscous_pressure &crack_damage &crack_kappa &crack_strain
                  &crack_rate &crack_energy &crack_normal &cracked
                    &crack_erosion_rate2 &stored_energy;
      }
    };

    /**
     * A kinematic constraint record shared by the nodes it applies to: the
     * combination of all boundary conditions that select a node.
     */
    struct Constraint
    {
      enum class Type : std::uint8_t
      {
        fixed,    ///< v = 0
        velocity, ///< v prescribed by a function
        slide     ///< the components along up to two normals removed
      } type;
      /** Slide: number of orthonormal directions with zero velocity. */
      unsigned int                         n_normals = 0;
      std::array<std::array<double, 3>, 2> normals;
      /** Index of the velocity function (Type::velocity). */
      unsigned int function = 0;
    };

    /** Everything the step loop works on. */
    struct State
    {
      Nodes                   nodes;
      Elements                elements;
      std::vector<Constraint> constraints;

      /** Checkpoints (shatter/base/archive.h). */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &nodes &elements &constraints;
      }
    };
  } // namespace State
} // namespace shatter

#endif
