/**
 * @file
 * Fragment and particle surfaces by tetrahedral splitting (paper section
 * 4): every failed tetrahedron is split in the 1-1-1-1 configuration
 * (mid-edge, mid-face and mid-tetrahedron points) into four corner regions,
 * one per vertex; a corner belongs to its vertex's owner -- the particle,
 * or the fragment (connected piece of the remaining mesh) of a mesh node.
 * Corners of one owner merge (the split cases 1-1-1-1, 2-1-1, 2-2, 3-1 and
 * 4 follow from the owners of the four vertices), and a failed tetrahedron
 * whose vertices all belong to one fragment is given back to it whole.
 * The surface of every owner is the set of region faces between different
 * owners plus the outer boundary.
 *
 * The split points of a virtual tetrahedron per owner: a point of an edge,
 * face or tetrahedron is placed with the owner's vertices on that entity
 * -- at the current positions where all of the entity's vertices are the
 * owner's, otherwise the reference-configuration point moved with the mean
 * displacement of the owner's vertices on the entity.  A particle's pieces
 * thus keep their shape relative to it (the paper's fixed local
 * coordinates), and the pieces of a fragment follow its nodes; the points
 * depend only on the entity and the owner, so neighbouring pieces of one
 * owner share them and every owner's surface is closed.  A fragment's
 * virtual tetrahedron rotates and stretches with a base triangle on its
 * boundary (eqs. 12-14); split points can be placed from the nodal damage
 * (ReconstructionOptions).
 */
#ifndef shatter_render_reconstruction_h
#define shatter_render_reconstruction_h

#include <unordered_map>

#include "render_mesh.h"

namespace shatter
{
  namespace Render
  {
    /** The reconstructed surfaces of a frame. */
    struct Reconstruction
    {
      /** Triangles, three vertices each (x, y, z), outward. */
      std::vector<double> position;
      /** Owner of each triangle: fragment f (0..), or n_fragments + node
       *  for a particle. */
      std::vector<unsigned int> owner;
      /** The element each triangle comes from. */
      std::vector<unsigned int> element;
      unsigned int              n_fragments = 0;
      /** Body of each fragment. */
      std::vector<unsigned int> fragment_body;
      /** A name of each fragment that lasts between frames while the
       *  fragment does: its lowest element. */
      std::vector<unsigned int> fragment_root;
      /** Triangles from the split of failed elements (the rest are faces
       *  of unfailed elements). */
      std::size_t n_split_triangles = 0;
    };

    /** How the split points are placed and moved (subsection Render). */
    struct ReconstructionOptions
    {
      /**
       * Split points from the nodal damage against this threshold (paper
       * section 4.2): on an edge whose two nodal damages lie on either side
       * of it, the point where the damage interpolated along the edge
       * equals it; on other edges the mid-edge point.  A face point is the
       * mean of its three edge points and the tetrahedron point the mean of
       * its six, in barycentric coordinates of the reference tetrahedron
       * (so they are the mid-face and mid-tetrahedron points when the edge
       * points are midpoints).  Negative: midpoints throughout.
       */
      double damage_threshold = 0.5;
      /** The least fraction of an edge a split point leaves to either
       *  end, against sliver pieces. */
      double min_edge_fraction = 0.15;
      /**
       * Virtual tetrahedra of fragments rotate and stretch with a base
       * triangle on the fragment's boundary (paper eqs. 12-14): a point
       * of an entity split between owners is, for a fragment, the centroid
       * of the base triangle plus its differential vector turned with the
       * triangle's local frame and scaled by the ratio of its perimeters.
       * false: the point translates with the mean of the fragment's
       * vertices on the entity.  Particles translate in either case (no
       * rotational momentum, paper section 4.2).
       */
      bool rotate = true;
      /**
       * An entity whose vertices are further apart than this times their
       * reference distance when it is first split between owners has its
       * points placed from the reference shape (eqs. 12-14) instead of
       * where they are: no piece is stretched into a needle [-].
       */
      double stretch_limit = 2.0;
    };

    /**
     * What the reconstruction of a frame sequence remembers (the paper's
     * local coordinates fixed at a particle's creation, and the timestamps
     * that keep shared split points consistent): the barycentric weights
     * of every split point of a failed element, computed once from the
     * damage of the frame in which the element is first seen failed; and
     * for every (entity, owner) whose entity is split between owners, the
     * point's differential vector, frozen in the frame where the split
     * first appears -- in the local frame of its base triangle (scaled by
     * the perimeter) for a fragment, as an offset from its vertex for a
     * particle.
     */
    struct ReconstructionHistory
    {
      struct KeyHash
      {
        template <std::size_t N>
        std::size_t
        operator()(const std::array<unsigned int, N> &k) const
        {
          std::size_t h = 1469598103934665603ULL;
          for (const auto v : k)
            h = (h ^ v) * 1099511628211ULL;
          return h;
        }
      };
      /** A frozen differential vector. */
      struct Frozen
      {
        /** Base triangle (nodes), or ~0u: translation only. */
        std::array<unsigned int, 3> base;
        /** The differential vector in the base triangle's frame, divided
         *  by its perimeter [-]. */
        std::array<double, 3> local;
        /** The offset from the mean of the owner's vertices on the
         *  entity [m] (particles, and fragments without a base). */
        std::array<double, 3> world;
      };
      /** Split-point weights per entity (sorted vertices, ~0u padded). */
      std::unordered_map<std::array<unsigned int, 4>,
                         std::array<double, 4>,
                         KeyHash>
        weights;
      /** Per (entity, stable owner name). */
      std::unordered_map<std::array<unsigned int, 5>, Frozen, KeyHash> offset;
    };

    /**
     * Reconstruct the surfaces of the frame @p x (current positions),
     * @p failed, @p particle of @p mesh, with the split points placed from
     * the nodal @p damage (nullptr: midpoints) as @p options says.  With
     * @p history (frames in order), a split point is continuous in time:
     * where an entity is first split between owners it sits where it is
     * (the weighted point of the current positions), and from then on
     * moves with its owner.  Without, the paper's eqs. 12-14 from the
     * reference configuration: the reference point carried by the owner.
     * The corners of the particles flagged in @p skip are left out (their
     * surfaces are taken from a CleanupCache: with the history, a
     * particle's pieces only translate with it once it exists).
     */
    Reconstruction
    reconstruct(const RenderMesh                &mesh,
                const std::vector<double>       &x,
                const std::vector<std::uint8_t> &failed,
                const std::vector<std::uint8_t> &particle,
                ReconstructionHistory           *history = nullptr,
                const std::vector<double>       *damage  = nullptr,
                const ReconstructionOptions &options  = ReconstructionOptions(),
                const std::vector<std::uint8_t> *skip = nullptr);

    /** Signed volume enclosed by the triangles of @p owner (divergence
     *  theorem) [m^3]. */
    double
    enclosed_volume(const Reconstruction &r, const unsigned int owner);

    /** Every edge of @p owner's triangles is used as often in one
     *  direction as in the other: a closed, consistently oriented surface
     *  (pieces of one owner that touch along an edge make it non-manifold
     *  there, not open). */
    bool
    is_closed(const Reconstruction &r, const unsigned int owner);
  } // namespace Render
} // namespace shatter

#endif
