/**
 * @file
 * Debris particles (paper sections 3.2, 3.3 and 3.4.3): a node becomes a
 * particle exactly when all elements connected to it have failed; it keeps
 * its index, lumped mass, position and velocity (so the conversion conserves
 * mass and momentum exactly), and the node pass integrates it with the mesh.
 * Particles interact by the soft-sphere potential (eq. 9) and the pressure
 * potential (eqs. 10-11), symmetrised so that Newton's third law holds
 * exactly, through Verlet neighbour lists on a cell grid (O(N)).  They are
 * slaves of the contact (contact/contact.h).  See doc/theory.md section 9.
 */
#ifndef shatter_particles_particles_h
#define shatter_particles_particles_h

#include <deal.II/base/parameter_handler.h>

#include <shatter/base/neighbours.h>
#include <shatter/base/simd.h>
#include <shatter/particles/particle_parameters.h>
#include <shatter/state/state.h>

#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace shatter
{

  namespace Particles
  {
    /** What a particle force pass reports. */
    struct ParticleResult
    {
      /** Potential energy of the pair potentials at x_{n+1} [J]. */
      double potential = 0;
      /** Energy dissipated by the pair damping over the step [J]. */
      double dissipation = 0;
      /** Potential energy of the pairs of particles created now [J]. */
      double created = 0;
      /** Largest omega^2 of a pair [1/s^2]. */
      double omega2 = 0;
      /** Time step in which no pair of the neighbour lists moves by more
       *  than 1/20 of its length sigma_ij along its line [s]. */
      double dt_motion = std::numeric_limits<double>::max();
    };

    /** The moves since the last list build (base/neighbours.h). */
    using Moves = Neighbours::Moves;

    class ParticleSystem : public Neighbours::RecordedNodes
    {
    public:
      /** @p bulk_modulus per body (a particle's volume is its node's
       *  State::Nodes::lumped_volume). */
      ParticleSystem(const ParticleParameters  &params,
                     const State::State        &state,
                     const std::vector<double> &bulk_modulus);

      /**
       * Convert the nodes all of whose elements have failed into particles
       * (after a change of the failed flags).  Returns the number of new
       * particles.  With @p relax_births the new particles get interaction
       * radii and pair lengths that store no energy (theory section 9);
       * without (bodies that start as particles) they keep their radii.
       */
      unsigned int
      update(const State::State &state, const bool relax_births = true);

      /** Pair forces at x_{n+1} (with v_{n+1/2} for the damping, after a
       *  step @p dt), added to the nodal forces. */
      ParticleResult
      compute(State::State &state, const double dt);

      /**
       * Whether the node pass gathers the particles' records for the next
       * pair loop (node_records()): between a pass and the next
       * conversion, while the slots hold every particle and the records
       * are where the last gather put them.
       */
      bool
      owns_node_update() const override
      {
        const unsigned int n = node.size();
        return !build_needed && n > 0 && order.size() == n &&
               x_build.size() == 3 * n &&
               xv_storage.size() == 8 * (n + Simd::width) + 8 &&
               xv_shift == aligned_shift();
      }

      /**
       * What the node pass writes for the particles (Neighbours::
       * NodeRecords): per node its slot (~0u: no particle), the slot's
       * packed position and velocity, the position at the last list build.
       */
      Neighbours::NodeRecords
      node_records(const unsigned int n_nodes) override;

      /** The node pass wrote the records: the moves since the last build. */
      void
      nodes_recorded(const Moves &moves) override;

      unsigned int
      n_particles() const
      {
        return node.size();
      }
      /** Node index, radius [m], pressure [Pa] and damage of particle k. */
      const std::vector<unsigned int> &
      nodes() const
      {
        return node;
      }
      const std::vector<double> &
      radii() const
      {
        return radius;
      }
      /** Interaction radii [m] (the potentials' length). */
      const std::vector<double> &
      interaction_radii() const
      {
        return reach;
      }
      const std::vector<double> &
      pressures() const
      {
        return pressure;
      }
      const std::vector<double> &
      damages() const
      {
        return damage;
      }
      /** Specific internal energy [J/kg] and temperature [K] of each
       *  particle (handed over by its failed elements). */
      const std::vector<double> &
      specific_energies() const
      {
        return heat;
      }
      const std::vector<double> &
      temperatures() const
      {
        return temperature;
      }
      /** Per node: 1 if it is a particle. */
      const std::vector<std::uint8_t> &
      is_particle() const
      {
        return particle;
      }
      unsigned int
      n_neighbour_builds() const
      {
        return builds;
      }
      /** Wall time spent in the list builds [s]. */
      double
      neighbour_build_seconds() const
      {
        return build_seconds;
      }
      /** Mean neighbours within the cutoff per particle at the last pass. */
      double
      mean_neighbours() const
      {
        return neighbours_in_cutoff;
      }

    private:
      void
      build_lists(const State::State &state);
      /** build_lists(): the slots sorted by the Morton key of their cell
       *  on @p grid, their packed records, the occupied cells. */
      void
      sort_slots(const State::State &state, const Neighbours::Grid &grid);
      /** build_lists(): each chunk's rows (the pairs of the 27 cells
       *  around each slot's cell within cutoff + skin); returns the
       *  number of chunks. */
      unsigned int
      list_rows(const Neighbours::Grid &grid);
      /** build_lists(): the chunks' rows into the CSR lists. */
      void
      assemble_lists(const unsigned int n_chunks);
      /** build_lists(): each listed pair's length (relaxed births). */
      void
      pair_lengths();

      /** The pair loop over the chunks, exponent gamma = 2 Half (0: any). */
      template <unsigned int Half>
      ParticleResult
      pair_forces(State::State &state, const double dt);

      const ParticleParameters params;
      /** Per node: bulk modulus of its body. */
      std::vector<double>       node_bulk;
      std::vector<std::uint8_t> particle;

      /** Per particle (structure of arrays). */
      std::vector<unsigned int> node;
      std::vector<double>       radius, volume, pressure, damage, bulk, mass;
      /** What a particle received from its failed elements: the specific
       *  internal energy [J/kg] (the volume-weighted mean of theirs at
       *  failure, the eroded_internal of the balance) and the temperature
       *  [K] (0: no temperature in the model). */
      std::vector<double> heat, temperature;
      std::vector<double> inv_mass;
      /**
       * Interaction radius r~_k = min(r_k, d_k / cutoff ratio), d_k the
       * distance to the nearest node of its elements at its creation: the
       * length of both potentials (doc/theory.md, section 9).
       */
      std::vector<double> reach;
      /** Created in the last update (for the creation energy). */
      std::vector<std::uint8_t> fresh;
      /** Whether the fresh particles' pairs get their birth lengths. */
      bool relax_fresh = true;

      /**
       * The pair loop works in the order of the last list build: particles
       * sorted by the Morton key of their search cell ("slots"), so that
       * the fixed chunks of consecutive slots are compact in space.
       * order[slot] is the particle, slot_of[particle] its slot.
       */
      std::vector<unsigned int> order, slot_of, slot_node;
      /** Per slot: reach, bulk modulus, 1/mass, mass, compressive
       *  pressure, volume, fresh flag (copied at the build). */
      std::vector<double> s_reach, s_bulk, s_inv_mass, s_mass, s_pressure,
        s_volume;
      std::vector<std::uint8_t> s_fresh;
      /** Slots per chunk of the pair loop (a function of the count only:
       *  the forces are bitwise the same for any number of threads). */
      unsigned int pair_chunk = 1;
      /** Positions at the last list build, per slot. */
      std::vector<double> x_build;
      /**
       * Per slot, one 64-byte cache line: position, velocity, bulk modulus
       * and interaction radius (what the pair loop reads of a neighbour),
       * gathered every step; xv points into the storage at a 64-byte
       * boundary.
       */
      std::vector<double> xv_storage;
      double             *xv = nullptr;
      /** Gather the packed slot data (aligned), and max_move2. */
      void
      pack(const State::State &state);
      /** Point xv into xv_storage at a 64-byte boundary (sized for the
       * slots and a padding batch). */
      void
      align_xv();
      /** The records' offset in xv_storage for its 64-byte alignment. */
      std::size_t
      aligned_shift() const
      {
        const auto misalignment =
          reinterpret_cast<std::uintptr_t>(xv_storage.data()) % 64;
        return misalignment == 0 ? 0 : (64 - misalignment) / 8;
      }
      /** aligned_shift() at the last pack() (a copy of the system may
       * have moved the storage: its records are then out of place). */
      std::size_t xv_shift = ~std::size_t(0);
      /** The node pass gathered the records after the nodes' update
       * (pack() has nothing to do). */
      bool xv_current = false;
      /** Per node: its slot, and its position at the last build (derived
       * from slot_node and x_build by node_records()). */
      std::vector<unsigned int> slot_of_node;
      std::vector<double>       x_build_node;
      /** Bound on max_i |u_i - c|^2 for the moves u_i since the last
       *  build and some common vector c (c = 0 or the centre of the moves'
       *  box) [m^2]: the lists hold while twice its root is below the
       *  skin. */
      double max_move2 = 0;
      /** Damping force on each particle in the last pass (per particle). */
      std::vector<double> damping_force;
      /**
       * Verlet lists per slot k (CSR over slots), in two parts: the pairs
       * within the cutoff at the build, then those in the skin.  In each
       * part first the pairs with a later slot of the same chunk, each
       * pair once (Newton's third law: both forces from one evaluation),
       * then the pairs with slots of other chunks, which both chunks list
       * (each side takes its own force, so no chunk writes another's).
       * list_split[3 k + i] (i = 0, 1, 2) are the ends of the first three
       * of the four ranges; every range in ascending slots.
       */
      std::vector<unsigned int> list_offset, list_split, list;
      /** Scratch of the list build, kept between builds (no allocation
       *  and no page faults per build: the paper's scenes rebuild every
       *  few steps): cell keys of the slots, the occupied cells (each a
       *  range of slots), the chunks' rows. */
      std::vector<std::pair<std::uint64_t, unsigned int>> keyed;
      Neighbours::CellTable                               cells;
      std::vector<std::vector<unsigned int>>              chunk_entries;
      std::vector<unsigned int> row_half, row_cross, row_half_skin,
        row_cross_skin;
      /** Per list entry: the pair's length sigma_ij [m]. */
      std::vector<double> list_sigma;
      /** Per chunk: accumulators of its slots (pair force, damping force,
       *  sums of the pair stiffnesses and dashpot coefficients). */
      std::vector<double> chunk_force, chunk_damping, chunk_stiffness,
        chunk_viscosity;
      /** Pairs born within their cutoff: their own length d_0 / r_c [m]. */
      std::unordered_map<std::uint64_t, double> pair_sigma;
      /** Whether a slot has a compressive pressure: -1 not known (since
       * the last build), 0 or 1. */
      int pressure_in_slots = -1;
      /** Whether fresh or s_fresh may hold a flag (cleared by the pair
       * loop; true after a restart). */
      bool fresh_in_slots = true;
      bool build_needed   = true;
      /** The lists' skin (pairs within cutoff + skin are listed) [m]. */
      Neighbours::Skin skin;
      unsigned int     builds               = 0;
      double           build_seconds        = 0;
      double           neighbours_in_cutoff = 0;

    public:
      /** Checkpoints (shatter/base/archive.h): everything but the settings. */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &node_bulk &particle &node &radius &volume &pressure &damage &heat
          &temperature &bulk &mass &inv_mass &reach &fresh &relax_fresh &order
            &slot_of &slot_node &s_reach &s_bulk &s_inv_mass &s_mass &s_pressure
              &s_volume &s_fresh &pair_chunk &x_build &damping_force
                &list_offset &list_split &list &list_sigma &pair_sigma
                  &build_needed &skin &builds &neighbours_in_cutoff;
        // What is derived from the above, anew after a checkpoint is
        // written or read (a restart reads it into a system that setup()
        // has already run once, whose derived data would be stale): the
        // records are gathered again, the node pass's map rebuilt, the
        // slots' flags scanned again.  The results are the same.
        xv_current        = false;
        xv_shift          = ~std::size_t(0);
        pressure_in_slots = -1;
        fresh_in_slots    = true;
        slot_of_node.clear();
        x_build_node.clear();
      }
    };
  } // namespace Particles
} // namespace shatter

#endif
