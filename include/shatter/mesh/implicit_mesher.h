/**
 * @file
 * Our own call of CGAL's Mesh_3 for implicit bodies: a graded element size
 * (a size field) and sliver removal (perturbation and exudation), which
 * deal.II's GridGenerator::implicit_function does not offer.
 */
#ifndef shatter_mesh_implicit_mesher_h
#define shatter_mesh_implicit_mesher_h

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>

#include <deal.II/grid/tria.h>

#include <vector>

namespace shatter
{

  namespace Mesh
  {
    struct ImplicitMeshData
    {
      /** Element size where no size field is given [m]. */
      double element_size = 0;
      /** Optional element size field h(x) [m] (may be null). */
      const dealii::Function<3> *size_field = nullptr;
      /** Factor on the size field (the scene resolution) [-]. */
      double size_scale = 1;
      /** Facet distance (surface approximation) as a fraction of h [-]. */
      double facet_distance_ratio = 0.1;
      /** Perturb and exude slivers after refinement. */
      bool optimise = true;
      /**
       * Curves on the surface the mesh must follow (closed polylines, the
       * first point repeated at the end): CGAL protects them with balls,
       * so the mesh has a chain of edges along each, spaced by the element
       * size (the rim of a revolution's lip, which otherwise zig-zags
       * between the inner and the outer wall).
       */
      std::vector<std::vector<dealii::Point<3>>> features;
    };

    /**
     * Mesh {f < 0} inside the ball (@p centre, @p radius) with tetrahedra.
     * The caller has checked f(centre) < 0 and f > 0 on the sphere.
     */
    void
    mesh_implicit_function(const dealii::Function<3> &f,
                           const dealii::Point<3>    &centre,
                           const double               radius,
                           const ImplicitMeshData    &data,
                           dealii::Triangulation<3>  &tria);
  } // namespace Mesh
} // namespace shatter

#endif
