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
 * owner share them and every owner's surface is closed.  (The paper also
 * rotates the virtual tetrahedra with a base triangle, eqs. 12-14; here
 * they are translated.)
 */
#ifndef shatter_render_reconstruction_h
#define shatter_render_reconstruction_h

#include "renderer.h"

#include <unordered_map>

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
      /** Triangles from the split of failed elements (the rest are faces
       *  of unfailed elements). */
      std::size_t n_split_triangles = 0;
    };

    /**
     * What the reconstruction of a frame sequence remembers: the offset of
     * every split point of an (entity, owner) from the mean of the owner's
     * vertices on the entity, frozen when the entity was first split
     * between owners (the paper's local coordinates fixed at a particle's
     * creation, and the timestamps that keep shared split points
     * consistent).
     */
    struct ReconstructionHistory
    {
      struct KeyHash
      {
        std::size_t
        operator()(const std::array<unsigned int, 5> &k) const
        {
          std::size_t h = 1469598103934665603ULL;
          for (const auto v : k)
            h = (h ^ v) * 1099511628211ULL;
          return h;
        }
      };
      std::unordered_map<std::array<unsigned int, 5>, std::array<double, 3>, KeyHash>
        offset;
    };

    /**
     * Reconstruct the surfaces of the frame @p x (current positions),
     * @p failed, @p particle of @p mesh.  With @p history (frames in
     * order), a split point is continuous in time: where an entity is first
     * split between owners it sits at the current centroid, as before, and
     * from then on moves with the owner's vertices on it.  Without, it is
     * the reference point moved with them.
     */
    Reconstruction
    reconstruct(const RenderMesh &                mesh,
                const std::vector<double> &       x,
                const std::vector<std::uint8_t> & failed,
                const std::vector<std::uint8_t> & particle,
                ReconstructionHistory *           history = nullptr);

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
