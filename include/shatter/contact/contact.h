/**
 * @file
 * Node-to-surface penalty contact with Coulomb friction (paper §3.1,
 * §3.4.1): every boundary node and every particle (a node whose elements
 * have all failed) is a slave, every boundary triangle of the remaining
 * mesh a master segment (renewed when elements fail: eroding contact), and
 * fixed rigid planes are analytic half-spaces.  See doc/theory.md §8.
 */
#ifndef shatter_contact_contact_h
#define shatter_contact_contact_h

#include <deal.II/base/tensor.h>

#include <shatter/base/neighbours.h>
#include <shatter/contact/contact_parameters.h>
#include <shatter/state/state.h>

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace shatter
{
  namespace Contact
  {
    /** What a contact pass reports. */
    struct ContactResult
    {
      /** Work of the contact forces on the nodes over the step [J]. */
      double work = 0;
      /** Frictional dissipation over the step [J] (>= 0). */
      double friction = 0;
      /** Bound of the contact part of omega^2 (Weyl) [1/s^2]. */
      double omega2 = 0;
      /** Time step that keeps contact motion below the motion limit [s]. */
      double dt_motion = std::numeric_limits<double>::max();
      /** Slave nodes in contact with a mesh segment or a plane. */
      unsigned int n_active = 0;
      /** Slave nodes in contact with a mesh segment. */
      unsigned int n_mesh_pairs = 0;
      /** Force of each rigid plane on the bodies [N]. */
      std::vector<dealii::Tensor<1, 3>> plane_force;
      /** Contact force on each body (planes and meshes) [N]. */
      std::vector<dealii::Tensor<1, 3>> body_force;
      /**
       * Force of each contact interface on its first side [N], three
       * components per interface in the order of
       * ContactSolver::interface_names() (contact_forces.csv).
       */
      std::vector<double> interface_force;
      /** Kinematic enforcement: the dissipation of this step's impulses put
       *  into the elements as heat [J] (moved from the contact's account to
       *  the internal energy), and its share per body [J]. Not kept by a
       *  checkpoint (a step's figures). */
      double              heat = 0;
      std::vector<double> body_heat;

      /** Checkpoints (shatter/base/archive.h). */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &work &friction &omega2 &dt_motion &n_active &n_mesh_pairs
          &plane_force &body_force &interface_force;
      }
    };

    class ContactSolver
    {
    public:
      /**
       * @p bulk_modulus per body (for the penalty stiffness; the nodal
       * volume is State::Nodes::lumped_volume).
       */
      ContactSolver(const ContactParameters                 &params,
                    const std::vector<RigidPlaneParameters> &planes,
                    const State::State                      &state,
                    const std::vector<double>               &bulk_modulus);

      /**
       * The contact interfaces, each named "FIRST / SECOND": a rigid plane
       * against a body's mesh nodes ("plane ground / vase") or its
       * particles ("plane ground / vase particles"), then, with mesh
       * contact, a body's mesh nodes or particles (the slaves) against a
       * body's surface ("vase particles / vase"; the same body twice:
       * fragments of one body against each other).  The force is the one
       * on the first side's nodes... for planes the plane's force on the
       * body, for mesh pairs the force on the slaves.
       */
      static std::vector<std::string>
      interface_names(const std::vector<std::string> &bodies,
                      const std::vector<std::string> &planes,
                      const bool                      mesh_contact);

      /** Any contact at all in this scene? */
      bool
      enabled() const
      {
        return params.mesh_contact || !planes.empty();
      }

      /**
       * Renew the master segments and slave nodes from the failed flags
       * (all elements active when there are none).
       */
      void
      update_surfaces(const State::State &state);

      /**
       * Contact forces at x_{n+1}, with v_{n+1/2} for friction and the work
       * over the step @p dt just taken (0 at the start); they are added to
       * the nodal forces (internal-force sign).  @p dt_element is the
       * element time-step bound (for the soft penalty).
       */
      ContactResult
      compute(State::State &state, const double dt, const double dt_element);

      /**
       * Upper bound of the step the soft penalty scales with [s]: with no
       * element left the element step is unbounded, and a penalty scaled
       * by it would vanish (debris of the vase fell through the ground).
       */
      /**
       * The bodies that hold heat (kinematic enforcement): per body its
       * reference density [kg/m^3] (0: the body's elements keep no internal
       * energy, e.g. hypoelastic) and specific heat [J/(kg K)] (0: no
       * temperature).
       */
      void
      set_heat_capacity(std::vector<double> density,
                        std::vector<double> specific_heat)
      {
        heat_density       = std::move(density);
        heat_specific_heat = std::move(specific_heat);
      }

      void
      set_soft_reference_step(const double dt)
      {
        soft_reference_step = dt;
      }

      unsigned int
      n_segments() const
      {
        return segments.size();
      }
      unsigned int
      n_slaves() const
      {
        return slaves.size();
      }
      /** How often the candidate pairs were searched. */
      unsigned int
      n_searches() const
      {
        return searches;
      }
      /** Candidate updates after erosion without a full search. */
      unsigned int
      n_incremental_updates() const
      {
        return incremental_updates;
      }
      /** Wall time spent in the searches [s]. */
      double
      search_seconds() const
      {
        return search_time;
      }
      /** Thinnest surface element (height over its boundary face) [m]. */
      double
      min_height() const
      {
        return h_min;
      }

    private:
      double soft_reference_step = std::numeric_limits<double>::max();
      struct Segment
      {
        std::array<unsigned int, 3> nodes; ///< outward orientation
        unsigned int                element;
        unsigned int                face; ///< local face of the element
        unsigned int                body;
        double                      stiffness; ///< segment penalty [N/m]
        double                      height;    ///< 3 V / A [m]
      };

      /** A contact of a slave with a segment in one step. */
      struct Pair
      {
        unsigned int slave;   ///< node
        unsigned int segment; ///< index into segments
        double       bary[3];
        double       force[3]; ///< on the slave [N]
      };

      /** The sums of compute() over a range of slaves (contact.cc). */
      struct Partial;
      /** What compute() hands to its per-slave parts. */
      struct StepContext
      {
        const double *x, *v, *mass;
        /** Kinematic: the velocities the next kick gives without contact
         *  (nullptr: penalty). */
        const double *v_pred = nullptr;
        /** The nodal forces the planes' forces go into (per slave: no
         *  race). */
        double *force;
        /** Soft penalty (k = soft_factor m), or the segment penalty. */
        bool   soft;
        double soft_factor;
        /** Gap within which a pair can close in the next step [m]. */
        double reach;
        double dt;
      };
      /** Power of the last step's contact forces at the velocities @p v
       *  [W]: the first half of the trapezoidal work over the step. */
      double
      previous_power(const double *v) const;
      /** Segment and slave normals at the current positions, and the
       *  candidate search when it is due. */
      void
      update_geometry(const State::State &state);
      /** The penalty planes' forces on slave @p k; whether it touches
       *  one. */
      bool
      plane_contacts(const StepContext &c, const unsigned int k, Partial &r);
      /** The candidate segment slave @p k penetrates least deeply (-1:
       *  none), with its penetration, unit normal and barycentric
       *  coordinates; the pair stiffness bound into @p r. */
      int
      nearest_segment(const StepContext &c,
                      const unsigned int k,
                      double            &g,
                      double            *n,
                      double            *l,
                      Partial           &r,
                      double            *g_now = nullptr) const;
      /** Kinematic enforcement: the impulses of the pairs found (serial,
       *  in slave order), as forces for the next kick. */
      void
      kinematic_impulses(const StepContext &c, Partial &r);
      /** Kinematic enforcement: put @p heat [J] into the elements around
       *  the slave and the segment of pair @p k; returns what found a home. */
      double
      deposit_heat(State::State      &state,
                   const unsigned int k,
                   const double       heat,
                   ContactResult     &result);
      /** Slave @p k's pair with its nearest segment, and the pair force;
       *  whether it touches. */
      bool
      mesh_contact(const StepContext &c, const unsigned int k, Partial &r);
      /** The pairs' and plane contacts' forces into the nodal forces, the
       *  body and interface sums, in slave order (deterministic). */
      void
      scatter(State::State &state, ContactResult &result);
      void
      search(const State::State &state);
      /** After erosion: the last search's candidates, remapped, plus the
       *  new segments' and new slaves' (or leave a full search due). */
      void
      update_candidates(const State::State              &state,
                        const std::vector<unsigned int> &old_keys,
                        const std::vector<unsigned int> &old_slaves,
                        const std::vector<unsigned int> &old_offset,
                        const std::vector<unsigned int> &old_candidates);
      /** Unit normal and doubled area of segment q at positions x. */
      void
      update_segment_geometry(const unsigned int q, const double *x);
      /** Area-weighted unit normal of slave k from its segments. */
      void
      update_slave_normal(const unsigned int k);
      /** Can slave k touch segment s before the next search? */
      bool
      is_candidate(const State::State &state,
                   const unsigned int  k,
                   const unsigned int  s) const;
      /** The slaves and segments whose geometry the candidates need. */
      void
      collect_needed();
      /** Per element face: its segment while updating (else -1). */
      std::vector<int> face_segment;
      unsigned int     incremental_updates = 0;

      const ContactParameters           params;
      std::vector<RigidPlaneParameters> planes;

      /** Per element face (4 e + f): the element across it, or -1. */
      std::vector<int> face_neighbour;
      /** Per node: bulk modulus of its body. */
      std::vector<double> node_bulk;
      unsigned int        n_bodies = 0;

      std::vector<Segment>      segments;
      std::vector<unsigned int> slaves;
      /** Per slave: 1 if it is a particle (all its elements failed). */
      std::vector<std::uint8_t> slave_particle;
      /** Per slave: penalty stiffness against a plane (segment mode). */
      std::vector<double> slave_stiffness;
      /** Per segment: current unit normal and doubled area. */
      std::vector<double> segment_geometry;
      /** Between searches: the segments whose geometry and the slaves
       *  whose normal the candidate pairs need. */
      std::vector<unsigned int> geometry_segments, normal_slaves;
      /** Segments of each slave (CSR), for its normal. */
      std::vector<unsigned int> slave_segment_offset, slave_segments;
      /** Per node: outward unit normal of a surface node (0: particle). */
      std::vector<double> normal;
      /** Per node (and plane): tangential force of the stick predictor. */
      std::vector<double> friction_mesh, friction_plane;
      /** Per node (and plane): penetration offset of a contact that began
       *  penetrated (<= 0) [m]. */
      std::vector<double> offset_mesh, offset_plane;
      /** Per node (and plane): the penetration g_eff of the last step. */
      std::vector<double> last_mesh, last_plane;
      /**
       * Per node: the penalty stiffness of its mesh contact, latched when
       * the contact begins and never raised while it lasts (0: open).  A
       * slave moving over segments of different stiffness (graded meshes,
       * soft penalty from different masses) would otherwise change
       * 1/2 k g^2 while penetrated; raising k creates energy.
       */
      std::vector<double> stiffness_mesh;
      /**
       * Per node and plane: 0 if its friction force, offset and last
       * penetration are all zero (a slave clear of the plane then reads
       * one byte instead of five values).  Derived from them (not in
       * checkpoints).
       */
      std::vector<std::uint8_t> state_plane;

      /** Candidate segments of each slave (CSR over the slaves). */
      std::vector<unsigned int> candidate_offset, candidates;
      bool                      search_needed = true;
      double                    travel        = 0;
      /** The candidate lists' skin [m]. */
      Neighbours::Skin skin;
      /** Scratch of search(): the occupied cells of the segments' boxes. */
      Neighbours::CellTable cells;
      /** Relative speed bound of contact nodes in the last step [m/s]. */
      double       last_span   = std::numeric_limits<double>::max();
      double       h_min       = 0;
      unsigned int searches    = 0;
      double       search_time = 0;

      std::vector<Pair>                        previous_pairs;
      std::vector<std::array<unsigned int, 3>> previous_segment_nodes;
      /** Plane contacts of the last step: slave, plane, force. */
      struct PlaneContact
      {
        unsigned int node, plane;
        double       force[3];
      };
      std::vector<PlaneContact> previous_plane_contacts;

      /** Work arrays of compute() (per slave), kept to avoid allocation. */
      std::vector<int>                   best;
      std::vector<Pair>                  found;
      std::vector<std::uint8_t>          on_plane;
      std::vector<std::array<double, 3>> plane_f;
      /** Kinematic enforcement (work arrays of compute()): per slave the
       *  pair's unit normal, gap now and predicted gap [m], its
       *  dissipation [J]; per node the predicted velocity and the number
       *  of pairs it is in. */
      struct KinematicPair
      {
        double n[3];
        double g_now, g_pred, heat;
      };
      std::vector<KinematicPair> kinematic_found;
      std::vector<double>        v_pred;
      std::vector<unsigned int>  active_pairs;
      std::vector<double>        impulse, friction_impulse;
      std::vector<double>        heat_density, heat_specific_heat;

    public:
      /** Checkpoints (shatter/base/archive.h): everything but the settings. */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &face_segment &incremental_updates &face_neighbour &node_bulk
          &n_bodies &segments &slaves &slave_particle &slave_stiffness
            &segment_geometry &geometry_segments &normal_slaves
              &slave_segment_offset &slave_segments &normal &friction_mesh
                &friction_plane &offset_mesh &offset_plane &last_mesh
                  &last_plane &stiffness_mesh &candidate_offset &candidates
                    &search_needed &travel &skin &last_span &h_min &searches
                      &search_time &previous_pairs &previous_segment_nodes &
                        previous_plane_contacts &best &found &on_plane &plane_f;
        // Derived from the plane arrays: anew after a checkpoint is
        // written or read (a restart reads into a solver that setup() has
        // already used).
        state_plane.clear();
      }
    };
  } // namespace Contact
} // namespace shatter

#endif
