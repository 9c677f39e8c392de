/**
 * @file
 * The reconstructed surfaces as CGAL Surface_mesh objects, one per
 * fragment and per particle, and their clean-up (paper section 4):
 * edge-collapse simplification and feature-preserving smoothing with
 * CGAL's Polygon Mesh Processing, each switchable in subsection Render.
 */
#ifndef shatter_render_cleanup_h
#define shatter_render_cleanup_h

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "reconstruction.h"

namespace shatter
{
  namespace Render
  {
    using Kernel      = CGAL::Exact_predicates_inexact_constructions_kernel;
    using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

    /** What the clean-up does (subsection Render). */
    struct CleanupOptions
    {
      /** none | edge-collapse */
      std::string simplification = "none";
      /** Fraction of the edges a surface keeps [-]. */
      double simplification_ratio = 0.5;
      /** none | tangential | shape */
      std::string  smoothing            = "none";
      unsigned int smoothing_iterations = 3;
      /** Edges with a larger dihedral angle are kept by the smoothing
       *  [degrees]. */
      double feature_angle = 40;
    };

    /** The surface of one owner of a Reconstruction. */
    struct OwnerSurface
    {
      /** Fragment f (0..), or n_fragments + node for a particle. */
      unsigned int owner = 0;
      /** The closed, cleaned-up surface, at mesh point + translation. */
      std::shared_ptr<const SurfaceMesh> mesh;
      std::array<double, 3>              translation{{0, 0, 0}};
      /** Triangles before the clean-up. */
      std::size_t n_triangles_reconstructed = 0;
      /** Built in this call (not taken from the cache). */
      bool built = false;
      /** Why a surface built in this call is not closed (empty: it is). */
      std::string open_cause;
    };

    /**
     * Cleaned-up particle surfaces between frames.  A particle's pieces
     * only translate with it once it exists (its elements have all
     * failed, its split points are frozen offsets from it), so its surface
     * is built and cleaned up once and then moved; the reconstructed
     * triangles relative to the particle are compared every frame, and a
     * surface that changed is built again.
     */
    struct CleanupCache
    {
      struct Entry
      {
        /** The reconstructed triangles relative to the particle [m]. */
        std::vector<double>                relative;
        std::shared_ptr<const SurfaceMesh> mesh;
      };
      std::unordered_map<unsigned int, Entry> particle;
      /** Particle surfaces built in the last call / taken from the cache. */
      std::size_t n_built = 0, n_reused = 0;

      /**
       * Cleaned fragment surfaces by the fragment's name (its lowest
       * element).  A fragment's reconstructed triangles that are those it
       * had when its surface was built, moved rigidly to within
       * @p fragment_tolerance of its size (the best rigid fit, Kabsch), get
       * that surface turned and moved the same way instead of a new
       * clean-up: a fragment of a brittle body moves nearly rigidly between
       * the frames, and its simplification is the renderer's largest cost.
       * 0: every fragment is built in every frame.
       */
      struct FragmentEntry
      {
        std::vector<double>                soup;
        std::shared_ptr<const SurfaceMesh> mesh;
        std::string                        open_cause;
      };
      std::unordered_map<unsigned int, FragmentEntry> fragment;
      double                                          fragment_tolerance = 1e-3;
      /** Fragment surfaces built in the last call / moved from the cache. */
      std::size_t n_fragments_built = 0, n_fragments_reused = 0;
    };

    /**
     * The surface of every owner of @p r as a Surface_mesh: vertices welded
     * by their coordinates (shared split points are equal to the bit),
     * degenerate triangles dropped, and where pieces of one owner touch
     * only along an edge or at a vertex, the vertices duplicated there
     * (CGAL's orient_polygon_soup) so that every mesh is a closed
     * 2-manifold; then cleaned up as @p options says.  Owners in parallel.
     * With @p cache (frames in order; @p x the frame's node positions),
     * particle surfaces are reused between frames: those of the particles
     * flagged in @p skip (left out of the reconstruction) as they are,
     * the others after a comparison of their triangles.
     */
    std::vector<OwnerSurface>
    surface_meshes(const Reconstruction            &r,
                   const CleanupOptions            &options = CleanupOptions(),
                   CleanupCache                    *cache   = nullptr,
                   const std::vector<double>       *x       = nullptr,
                   const std::vector<std::uint8_t> *skip    = nullptr);

    /** Clean up one closed triangle mesh. */
    void
    clean_up(SurfaceMesh &mesh, const CleanupOptions &options);
  } // namespace Render
} // namespace shatter

#endif
