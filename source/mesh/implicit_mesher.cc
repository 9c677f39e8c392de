// CGAL's Mesh_3 is heavy to compile; it lives alone in this file.
#include <deal.II/cgal/triangulation.h>

#include <shatter/mesh/implicit_mesher.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_domain_with_polyline_features_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/refine_mesh_3.h>

#include <algorithm>
#include <functional>

using namespace dealii;

namespace shatter
{
  namespace Mesh
  {
    namespace
    {
      using K           = CGAL::Exact_predicates_inexact_constructions_kernel;
      using FT          = K::FT;
      using CPoint      = K::Point_3;
      using Mesh_domain = CGAL::Mesh_domain_with_polyline_features_3<
        CGAL::Labeled_mesh_domain_3<K>>;
      using Tr = CGAL::Mesh_triangulation_3<Mesh_domain,
                                            CGAL::Default,
                                            CGAL::Sequential_tag>::type;
      using C3t3 =
        CGAL::Mesh_complex_3_in_triangulation_3<Tr,
                                                Mesh_domain::Corner_index,
                                                Mesh_domain::Curve_index>;
      using Mesh_criteria = CGAL::Mesh_criteria_3<Tr>;

      /** The element size field in CGAL's signature. */
      struct SizeField
      {
        using FT      = K::FT;
        using Point_3 = CPoint;
        using Index   = Mesh_domain::Index;

        const ImplicitMeshData *data;
        double                  scale;

        FT
        operator()(const CPoint &p, const int, const Index &) const
        {
          if (data->size_field == nullptr)
            return scale * data->element_size;
          const double h = data->size_scale * data->size_field->value(
                                                Point<3>(p.x(), p.y(), p.z()));
          // A non-positive size would make CGAL refine forever.
          return scale * std::max(h, 1e-3 * data->element_size);
        }
      };
    } // namespace

    void
    mesh_implicit_function(const Function<3>      &f,
                           const Point<3>         &centre,
                           const double            radius,
                           const ImplicitMeshData &data,
                           Triangulation<3>       &tria)
    {
      std::function<FT(const CPoint &)> fn = [&f](const CPoint &p) {
        return FT(f.value(Point<3>(p.x(), p.y(), p.z())));
      };
      Mesh_domain domain = Mesh_domain::create_implicit_mesh_domain(
        fn,
        K::Sphere_3(CPoint(centre[0], centre[1], centre[2]), radius * radius),
        CGAL::parameters::relative_error_bound = 1e-6);

      // The curves to follow (none: the protection phase does nothing).
      if (!data.features.empty())
        {
          std::vector<std::vector<CPoint>> polylines;
          for (const auto &line : data.features)
            {
              polylines.emplace_back();
              for (const auto &q : line)
                polylines.back().emplace_back(q[0], q[1], q[2]);
            }
          domain.add_features(polylines.begin(), polylines.end());
        }

      const SizeField size{&data, 1.0};
      const SizeField distance{&data, data.facet_distance_ratio};
      // The protecting balls of the curves have the edge size for radius:
      // half the element size keeps them within a wall as thick as one
      // element (a revolution's), whose faces they would otherwise cut.
      const SizeField edge{&data, 0.5};
      Mesh_criteria   criteria(CGAL::parameters::edge_size      = edge,
                             CGAL::parameters::facet_angle    = 25,
                             CGAL::parameters::facet_size     = size,
                             CGAL::parameters::facet_distance = distance,
                             CGAL::parameters::cell_radius_edge_ratio = 2,
                             CGAL::parameters::cell_size              = size);
      C3t3            c3t3;
      if (!data.features.empty())
        {
          // The curves' protecting balls first, then the surface's initial
          // points as without curves: CGAL adds the latter only when the
          // balls leave no facet on the surface, and a long tube's wall far
          // from its rims was never found (an empty mesh).
          CGAL::Mesh_3::internal::init_c3t3_with_features(c3t3,
                                                          domain,
                                                          criteria);
          CGAL::Mesh_3::internal::init_c3t3(c3t3, domain, criteria, -1);
        }
      else
        CGAL::Mesh_3::internal::init_c3t3(c3t3, domain, criteria, -1);
      if (data.optimise)
        CGAL::refine_mesh_3(
          c3t3,
          domain,
          criteria,
          CGAL::parameters::odt(CGAL::parameters::time_limit           = 30,
                                CGAL::parameters::max_iteration_number = 20),
          CGAL::parameters::perturb(CGAL::parameters::time_limit   = 30,
                                    CGAL::parameters::sliver_bound = 15),
          CGAL::parameters::exude(CGAL::parameters::time_limit   = 30,
                                  CGAL::parameters::sliver_bound = 15),
          CGAL::parameters::no_reset_c3t3());
      else
        CGAL::refine_mesh_3(c3t3,
                            domain,
                            criteria,
                            CGAL::parameters::no_perturb(),
                            CGAL::parameters::no_exude(),
                            CGAL::parameters::no_reset_c3t3());
      tria.clear();
      CGALWrappers::cgal_triangulation_to_dealii_triangulation(c3t3, tria);
    }
  } // namespace Mesh
} // namespace shatter
