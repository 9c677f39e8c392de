/**
 * @file
 * A thin-walled solid of revolution (vase, bowl, bottle, cup): the points
 * within half the wall thickness of a profile curve in the meridian plane,
 * revolved about the z axis.
 */
#ifndef shatter_mesh_revolution_h
#define shatter_mesh_revolution_h

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>

#include <array>
#include <vector>

namespace shatter
{

  namespace Mesh
  {
    /**
     * Signed distance of the wall of a solid of revolution, negative inside:
     * f(x) = d((r, z), C) - t/2, r = sqrt(x^2 + y^2), with C the centripetal
     * Catmull-Rom spline through the profile points (r_k, z_k) (the wall's
     * mid-surface) and t the wall thickness.  The wall's ends are rounded
     * (half-circles of radius t/2 in the meridian plane), so the solid has
     * no sharp edges for CGAL to resolve; a profile that starts on the axis
     * (r_0 = 0) closes the bottom.  d is the exact distance to the sampled
     * curve, tabulated on a grid of spacing t/10 and interpolated bilinearly
     * (error below 1e-3 t where the curve's radius of curvature exceeds t).
     */
    class RevolutionShell : public dealii::Function<3>
    {
    public:
      /** @p profile: (r, z) pairs [m], r >= 0, at least two. */
      RevolutionShell(const std::vector<std::array<double, 2>> &profile,
                      const double                              thickness);

      double
      value(const dealii::Point<3> &p,
            const unsigned int      component = 0) const override;

      /** A point inside the wall (on the mid-surface, at y = 0). */
      dealii::Point<3>
      interior_point() const;

      /** Radius of a ball around interior_point() containing the solid. */
      double
      bounding_radius() const;

      /** The sampled mid-surface curve (r, z). */
      const std::vector<std::array<double, 2>> &
      curve() const
      {
        return samples;
      }

      /**
       * The rims of the wall's free ends (a lip): per end of the profile
       * away from the axis, the circle through the apex of its rounded end
       * (the end point moved by t/2 along the curve), as a closed polyline
       * of points spaced at most @p spacing [m] (at least 12).  A profile
       * end on the axis closes the wall and has no rim.
       */
      std::vector<std::vector<dealii::Point<3>>>
      rims(const double spacing) const;

      /** Exact distance of (r, z) to the sampled curve [m]. */
      double
      curve_distance(const double r, const double z) const;

    private:
      double                             thickness;
      std::vector<std::array<double, 2>> samples;
      double                             r0, z0, spacing;
      unsigned int                       nr, nz;
      std::vector<float>                 table;
    };
  } // namespace Mesh
} // namespace shatter

#endif
