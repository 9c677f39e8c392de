/**
 * @file
 * The volume of an implicit body {f < 0} by stratified sampling, against
 * which the mesher reports the meshed volume (a CGAL mesh of a curved
 * body lies inside it by about the facet distance, so it is light).
 */
#ifndef shatter_mesh_volume_check_h
#define shatter_mesh_volume_check_h

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>

namespace shatter
{
  namespace Mesh
  {
    struct SampledVolume
    {
      double       volume         = 0; ///< [m^3]
      double       standard_error = 0; ///< [m^3]
      unsigned int cells_per_axis = 0;
    };

    /**
     * Volume of {f < 0} within the box [@p lower, @p upper]: two jittered
     * samples in each of n^3 cells (fixed seeds: reproducible), the
     * standard error from their differences; n doubles from 64 until the
     * standard error is below @p relative_tolerance of the volume (at most
     * 256).
     */
    SampledVolume
    sampled_volume(const dealii::Function<3> &f,
                   const dealii::Point<3>    &lower,
                   const dealii::Point<3>    &upper,
                   const double               relative_tolerance = 1e-3);
  } // namespace Mesh
} // namespace shatter

#endif
