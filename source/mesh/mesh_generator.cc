#include <deal.II/base/function_parser.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <shatter/base/exceptions.h>
#include <shatter/mesh/implicit_mesher.h>
#include <shatter/mesh/mesh_generator.h>
#include <shatter/mesh/revolution.h>
#include <shatter/mesh/volume_check.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>
#include <unordered_map>

using namespace dealii;

namespace shatter
{
  namespace Mesh
  {
    void
    MeshParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Mesh");
      prm.declare_entry(
        "Shape",
        "",
        Patterns::Anything(),
        "Shape of the body. box and plate: a rectangular block between "
        "'Lower corner' and 'Upper corner' (plate: at least two layers of "
        "cells through its thinnest side). cylinder: axis along z, centred "
        "at the origin, 'Radius' and 'Length'. sphere: centred at the "
        "origin, 'Radius'. hollow box: the walls, 'Wall thickness' thick, "
        "of the box between the corners (a closed thin-walled shell). "
        "gmsh: tetrahedra read from 'File name' (gmsh "
        "2.2 format). implicit: the region where 'Function expression' is "
        "negative, meshed by CGAL. revolution: a thin-walled solid of "
        "revolution about z (vase, bowl, bottle), the points within half of "
        "'Wall thickness' of the 'Profile' curve, meshed by CGAL. Required, "
        "no default.");
      prm.declare_entry("Element size",
                        "0.001",
                        Patterns::Double(0),
                        "Target edge length of the tetrahedra [m] (times the "
                        "Scene/Resolutions factor). Not used for gmsh meshes. "
                        "revolution: at most the 'Wall thickness' (a larger "
                        "size leaves the wall less than one element thick and "
                        "its surface notched).");
      prm.declare_entry("Lower corner",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "box/plate: lower corner [m].");
      prm.declare_entry("Upper corner",
                        "0.01, 0.01, 0.01",
                        Parameters::vector_pattern(),
                        "box/plate: upper corner [m].");
      prm.declare_entry("Subdivisions",
                        "",
                        Patterns::List(Patterns::Integer(1), 0, 3, ","),
                        "box/plate: number of brick cells along x, y, z "
                        "(each split into tetrahedra); empty: from 'Element "
                        "size'.");
      prm.declare_entry("Radius",
                        "0.005",
                        Patterns::Double(0),
                        "cylinder/sphere radius [m].");
      prm.declare_entry("Length",
                        "0.02",
                        Patterns::Double(0),
                        "cylinder length along z [m].");
      prm.declare_entry("File name",
                        "",
                        Patterns::FileName(),
                        "gmsh: mesh file, relative to the parameter file.");
      prm.declare_entry("Scale",
                        "1",
                        Patterns::Double(0),
                        "gmsh: factor from file coordinates to metres (1e-3 "
                        "for a file in millimetres).");
      prm.declare_entry("Function expression",
                        "",
                        Patterns::Anything(),
                        "implicit: function of x, y, z [m], negative inside "
                        "the body (muparser syntax).");
      prm.declare_entry("Function constants",
                        "",
                        Patterns::Anything(),
                        "implicit: constants of the expression, \"a=1, b=2\".");
      prm.declare_entry("Wall thickness",
                        "0",
                        Patterns::Double(0),
                        "hollow box and revolution: thickness of the walls "
                        "[m].");
      prm.declare_entry("Profile",
                        "",
                        Patterns::Anything(),
                        "revolution: points \"r,z; r,z; ...\" [m] of the "
                        "wall's mid-surface in the meridian plane (r >= 0, "
                        "the distance from the z axis), joined by a "
                        "Catmull-Rom spline; the wall's ends are rounded. "
                        "Start at r = 0 for a closed bottom.");
      prm.declare_entry("Size function",
                        "",
                        Patterns::Anything(),
                        "implicit: element size field h(x, y, z) [m] for a "
                        "graded mesh (muparser, with 'Function constants'); "
                        "empty: the constant 'Element size'.");
      prm.declare_entry("Optimise",
                        "true",
                        Patterns::Bool(),
                        "implicit: remove slivers after meshing (CGAL "
                        "perturbation and exudation).");
      prm.declare_entry(
        "Facet distance ratio",
        "0.1",
        Patterns::Double(0),
        "implicit and revolution: how far a boundary facet "
        "may lie from the true surface, over the element size "
        "(CGAL's facet_distance) [-]; smaller: a finer boundary "
        "and a mesh volume closer to the body's (the log "
        "reports both).");
      prm.declare_entry("Interior point",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "implicit: a point inside the body [m].");
      prm.declare_entry("Bounding radius",
                        "1",
                        Patterns::Double(0),
                        "implicit: radius of a ball around 'Interior point' "
                        "that contains the body [m].");
      prm.leave_subsection();
    }

    void
    MeshParameters::parse_parameters(ParameterHandler            &prm,
                                     const Parameters::InputFile &input,
                                     const std::string           &path)
    {
      prm.enter_subsection("Mesh");
      const std::string mpath = path + "/Mesh";
      shape                   = Parameters::get_required_selection(
        prm,
        input,
        mpath,
        "Shape",
        "box|plate|hollow box|cylinder|sphere|gmsh|implicit|revolution");
      element_size = prm.get_double("Element size");
      lower_corner = Parameters::parse_point(prm.get("Lower corner"),
                                             mpath + "/Lower corner");
      upper_corner = Parameters::parse_point(prm.get("Upper corner"),
                                             mpath + "/Upper corner");
      subdivisions.clear();
      for (const auto &s :
           Utilities::split_string_list(prm.get("Subdivisions"), ','))
        subdivisions.push_back(Utilities::string_to_int(s));
      radius    = prm.get_double("Radius");
      length    = prm.get_double("Length");
      file_name = prm.get("File name");
      if (!file_name.empty())
        file_name = Parameters::resolve_path(file_name, input.directory());
      scale = prm.get_double("Scale");
      if (!(scale > 0))
        Parameters::throw_entry_error(
          input,
          mpath,
          "Scale",
          "a scale of 0 collapses the mesh to a point; accepted: "
          "the factor from the file's units to metres, > 0 (1e-3 "
          "for millimetres)");
      expression     = prm.get("Function expression");
      constants      = prm.get("Function constants");
      wall_thickness = prm.get_double("Wall thickness");
      profile.clear();
      for (const auto &pt :
           Utilities::split_string_list(prm.get("Profile"), ';'))
        {
          const auto rz = Utilities::split_string_list(pt, ',');
          double     r = 0, z = 0;
          bool       ok = rz.size() == 2;
          try
            {
              if (ok)
                {
                  r = Utilities::string_to_double(rz[0]);
                  z = Utilities::string_to_double(rz[1]);
                }
            }
          catch (...)
            {
              ok = false;
            }
          if (!ok || r < 0)
            {
              prm.leave_subsection();
              Parameters::throw_entry_error(
                input,
                mpath,
                "Profile",
                "expected points \"r,z; r,z; ...\" with r >= 0 [m], got '" +
                  pt + "'");
            }
          profile.push_back({{r, z}});
        }
      size_function        = prm.get("Size function");
      optimise             = prm.get_bool("Optimise");
      facet_distance_ratio = prm.get_double("Facet distance ratio");
      if (!(facet_distance_ratio > 0))
        Parameters::throw_entry_error(input,
                                      path,
                                      "Facet distance ratio",
                                      "must be > 0 (0.01 to 0.2) [-]");
      interior_point  = Parameters::parse_point(prm.get("Interior point"),
                                               mpath + "/Interior point");
      bounding_radius = prm.get_double("Bounding radius");
      prm.leave_subsection();

      if (element_size <= 0 && shape != "gmsh" &&
          !(shape == "box" && subdivisions.size() == 3))
        Parameters::throw_entry_error(input,
                                      mpath,
                                      "Element size",
                                      "must be positive [m]");
      if (shape == "box" || shape == "plate")
        {
          for (unsigned int d = 0; d < 3; ++d)
            if (!(upper_corner[d] > lower_corner[d]))
              Parameters::throw_entry_error(
                input,
                mpath,
                "Upper corner",
                "must exceed 'Lower corner' in every coordinate");
          if (!subdivisions.empty() && subdivisions.size() != 3)
            Parameters::throw_entry_error(input,
                                          mpath,
                                          "Subdivisions",
                                          "give three integers or none");
        }
      if (shape == "hollow box")
        for (unsigned int d = 0; d < 3; ++d)
          if (!(wall_thickness > 0) ||
              !(upper_corner[d] - lower_corner[d] > 2 * wall_thickness))
            Parameters::throw_entry_error(
              input,
              mpath,
              "Wall thickness",
              "must be positive and less than half of every side of the box");
      if ((shape == "cylinder" || shape == "sphere") && !(radius > 0))
        Parameters::throw_entry_error(input, mpath, "Radius", "must be > 0");
      if (shape == "cylinder" && !(length > 0))
        Parameters::throw_entry_error(input, mpath, "Length", "must be > 0");
      if (shape == "gmsh")
        {
          if (file_name.empty())
            Parameters::throw_entry_error(input,
                                          mpath,
                                          "File name",
                                          "required for Shape = gmsh");
          // A device or a fifo would hang or be read without end.
          std::error_code ec;
          if (std::filesystem::exists(file_name, ec) &&
              !std::filesystem::is_regular_file(file_name, ec))
            Parameters::throw_entry_error(
              input,
              mpath,
              "File name",
              "'" + file_name +
                "' is not a regular file; accepted: a "
                "gmsh .msh file");
          std::ifstream f(file_name);
          if (!f)
            Parameters::throw_entry_error(input,
                                          mpath,
                                          "File name",
                                          "cannot open mesh file '" +
                                            file_name + "'");
        }
      if (shape == "revolution")
        {
          if (profile.size() < 2)
            Parameters::throw_entry_error(input,
                                          mpath,
                                          "Profile",
                                          "a revolution needs at least two "
                                          "profile points");
          if (!(wall_thickness > 0))
            Parameters::throw_entry_error(input,
                                          mpath,
                                          "Wall thickness",
                                          "must be positive for Shape = "
                                          "revolution [m]");
        }
      if (shape == "implicit" && expression.empty())
        Parameters::throw_entry_error(input,
                                      mpath,
                                      "Function expression",
                                      "required for Shape = implicit");
    }

    namespace
    {
      /** Number of cells of size about @p h along @p l. */
      unsigned int
      cells_along(const double l, const double h)
      {
        return std::max(1u, static_cast<unsigned int>(std::round(l / h)));
      }

      /**
       * Convert a refined hex mesh to tets: flatten it (only coarse meshes
       * can be converted), put the curved boundary back on @p manifold
       * (flattening drops manifold ids) so that the face centres the
       * conversion adds lie on the curved surface, and split.
       */
      void
      to_simplices(const Triangulation<3>  &hex,
                   const Manifold<3>       &manifold,
                   const types::boundary_id curved_boundary,
                   Triangulation<3>        &tria)
      {
        Triangulation<3> flat;
        GridGenerator::flatten_triangulation(hex, flat);
        for (const auto &cell : flat.active_cell_iterators())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == curved_boundary)
              cell->face(f)->set_manifold_id(1);
        flat.set_manifold(1, manifold);
        GridGenerator::convert_hypercube_to_simplex_mesh(flat, tria);
      }
    } // namespace

    void
    check_gmsh_counts(const std::string &file_name)
    {
      std::error_code ec;
      const auto      size = std::filesystem::file_size(file_name, ec);
      if (ec)
        return;
      std::ifstream in(file_name);
      std::string   line, format = "2";
      while (std::getline(in, line))
        {
          if (line.rfind("$MeshFormat", 0) == 0 && std::getline(in, line))
            format = line.substr(0, line.find(' '));
          const bool nodes = line.rfind("$Nodes", 0) == 0;
          if (!nodes && line.rfind("$Elements", 0) != 0)
            continue;
          if (!std::getline(in, line))
            break;
          std::istringstream s(line);
          double             first = 0, count = 0;
          s >> first;
          // gmsh 4: "blocks count min max"; gmsh 2: "count".
          count =
            format.rfind("4", 0) == 0 ? (s >> count ? count : first) : first;
          if (!(count >= 0) || count * 8 > double(size))
            throw ExcInput(
              "mesh file '" + file_name + "': its $" +
              (nodes ? "Nodes" : "Elements") + " header claims " +
              line.substr(0, 60) + " -> " + Utilities::to_string(count) +
              " entries, which need at least " +
              Utilities::to_string(8 * count) + " bytes, but the file has " +
              std::to_string(size) + " (a corrupt or truncated file)");
        }
    }

    double
    MeshParameters::element_size_used() const
    {
      const double h = element_size * size_factor;
      // Mesh_3 on a wall thinner than the element leaves surface facets
      // that reach from one face of the wall towards the other: notches
      // that smooth shading shows as pits (doc/render.md).
      if (shape == "revolution" && wall_thickness > 0)
        return std::min(h, wall_thickness);
      return h;
    }

    double
    estimated_tetrahedra(const MeshParameters &p, bool *upper_bound)
    {
      if (upper_bound)
        *upper_bound = false;
      const double h = p.element_size_used();
      if (!(h > 0))
        return 0;
      // A regular tetrahedron of edge h has the volume h^3 / (6 sqrt 2).
      const double per_volume = 6 * std::sqrt(2.) / (h * h * h);
      auto         along      = [&](const double l) {
        return std::max(1., std::round(l / h));
      };
      const Tensor<1, 3> size = p.upper_corner - p.lower_corner;
      if (p.shape == "box" || p.shape == "plate")
        {
          double n = 5; // tetrahedra per hexahedron
          for (unsigned int d = 0; d < 3; ++d)
            n *= p.subdivisions.size() == 3 ?
                   std::max(1., std::round(p.subdivisions[d] / p.size_factor)) :
                   std::max(p.shape == "plate" ? 2. : 1., along(size[d]));
          return n;
        }
      if (p.shape == "hollow box")
        {
          double all = 24, inner = 24;
          for (unsigned int d = 0; d < 3; ++d)
            {
              const double t = p.wall_thickness, in = size[d] - 2 * t;
              all *= 2 * along(t) + along(in);
              inner *= along(in);
            }
          return all - inner;
        }
      if (p.shape == "cylinder" || p.shape == "sphere")
        {
          double refinements = 0;
          while (p.radius / std::pow(2.0, refinements) > 1.5 * h &&
                 refinements < 6)
            ++refinements;
          const double fine = std::pow(8., refinements);
          if (p.shape == "sphere")
            return 7 * fine * 24;
          const double cell_length = p.radius / std::pow(2.0, refinements);
          return 5 *
                 std::max(1.,
                          std::round(p.length / cell_length /
                                     std::pow(2.0, refinements))) *
                 fine * 24;
        }
      if (p.shape == "revolution")
        {
          double v = 0;
          for (std::size_t k = 0; k + 1 < p.profile.size(); ++k)
            {
              const double dr = p.profile[k + 1][0] - p.profile[k][0],
                           dz = p.profile[k + 1][1] - p.profile[k][1];
              v += 2 * M_PI * 0.5 * (p.profile[k][0] + p.profile[k + 1][0]) *
                   std::sqrt(dr * dr + dz * dz) * p.wall_thickness;
            }
          return v * per_volume;
        }
      if (p.shape == "gmsh")
        {
          std::ifstream in(p.file_name);
          std::string   line, format = "2";
          while (std::getline(in, line))
            {
              if (line.rfind("$MeshFormat", 0) == 0 && std::getline(in, line))
                format = line.substr(0, line.find(' '));
              if (line.rfind("$Elements", 0) == 0 && std::getline(in, line))
                {
                  std::istringstream s(line);
                  double             a = 0, b = 0;
                  s >> a;
                  return format.rfind("4", 0) == 0 && (s >> b) ? b : a;
                }
            }
          return 0;
        }
      if (upper_bound)
        *upper_bound = true;
      const double r = p.bounding_radius;
      return 4. / 3 * M_PI * r * r * r * per_volume;
    }

    std::pair<unsigned int, unsigned int>
    inverted_gmsh_tetrahedra(const std::string &file_name)
    {
      std::ifstream in(file_name);
      std::string   line;
      // Node coordinates by gmsh number, then the tetrahedra.
      std::unordered_map<long, std::array<double, 3>> x;
      unsigned int                                    count = 0, first = 0;
      while (std::getline(in, line))
        {
          if (line.rfind("$Nodes", 0) == 0)
            {
              long n = 0;
              in >> n;
              for (long i = 0; i < n && in; ++i)
                {
                  long                  id;
                  std::array<double, 3> p;
                  in >> id >> p[0] >> p[1] >> p[2];
                  x[id] = p;
                }
            }
          else if (line.rfind("$Elements", 0) == 0)
            {
              long n = 0;
              in >> n;
              std::getline(in, line);
              for (long i = 0; i < n && std::getline(in, line); ++i)
                {
                  std::istringstream s(line);
                  long               id, type, ntags;
                  if (!(s >> id >> type >> ntags) || type != 4)
                    continue;
                  long tag;
                  for (long t = 0; t < ntags; ++t)
                    s >> tag;
                  long v[4];
                  if (!(s >> v[0] >> v[1] >> v[2] >> v[3]))
                    continue;
                  std::array<double, 3> p[4];
                  bool                  known = true;
                  for (unsigned int a = 0; a < 4; ++a)
                    {
                      const auto it = x.find(v[a]);
                      known         = known && it != x.end();
                      if (known)
                        p[a] = it->second;
                    }
                  if (!known)
                    continue; // GridIn names the missing vertex
                  double e[3][3];
                  for (unsigned int a = 0; a < 3; ++a)
                    for (unsigned int d = 0; d < 3; ++d)
                      e[a][d] = p[a + 1][d] - p[0][d];
                  const double det =
                    e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                    e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                    e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
                  if (det < 0)
                    {
                      if (count == 0)
                        first = id;
                      ++count;
                    }
                }
            }
        }
      return {count, first};
    }

    namespace
    {
      /** A box or a plate (at least two cells through its thinnest side):
       *  deal.II's subdivided simplex box, with the boundary ids 2d (lower)
       *  and 2d+1 (upper) of the coordinate faces. */
      void
      box_mesh(const MeshParameters &p, const double h, Triangulation<3> &tria)
      {
        std::vector<unsigned int> n(3);
        const Tensor<1, 3>        size = p.upper_corner - p.lower_corner;
        for (unsigned int d = 0; d < 3; ++d)
          n[d] = p.subdivisions.size() == 3 ?
                   std::max(1u,
                            static_cast<unsigned int>(
                              std::lround(p.subdivisions[d] / p.size_factor))) :
                   cells_along(size[d], h);
        if (p.shape == "plate")
          {
            unsigned int thin = 0;
            for (unsigned int d = 1; d < 3; ++d)
              if (size[d] < size[thin])
                thin = d;
            n[thin] = std::max(n[thin], 2u);
          }
        GridGenerator::subdivided_hyper_rectangle_with_simplices(
          tria, n, p.lower_corner, p.upper_corner);
        // deal.II 9.4 cannot colorize simplex boxes: set the ids
        // 2d (lower) and 2d+1 (upper) from the face centres.
        for (const auto &cell : tria.active_cell_iterators())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const Point<3> c = cell->face(f)->center();
                for (unsigned int d = 0; d < 3; ++d)
                  {
                    const double tol = 1e-8 * size[d];
                    if (std::abs(c[d] - p.lower_corner[d]) < tol)
                      cell->face(f)->set_boundary_id(2 * d);
                    else if (std::abs(c[d] - p.upper_corner[d]) < tol)
                      cell->face(f)->set_boundary_id(2 * d + 1);
                  }
              }
      }

      /** A hollow box: hexes graded so that the walls are whole cells, the
       *  inner cells removed, then 24 tetrahedra per hex. */
      void
      hollow_box_mesh(const MeshParameters &p,
                      const double          h,
                      Triangulation<3>     &tria)
      {
        std::vector<std::vector<double>> steps(3);
        const double                     t = p.wall_thickness;
        for (unsigned int d = 0; d < 3; ++d)
          {
            const double inner = p.upper_corner[d] - p.lower_corner[d] - 2 * t;
            const unsigned int nw = cells_along(t, h);
            const unsigned int ni = cells_along(inner, h);
            for (unsigned int k = 0; k < nw; ++k)
              steps[d].push_back(t / nw);
            for (unsigned int k = 0; k < ni; ++k)
              steps[d].push_back(inner / ni);
            for (unsigned int k = 0; k < nw; ++k)
              steps[d].push_back(t / nw);
          }
        Triangulation<3> full, hex;
        GridGenerator::subdivided_hyper_rectangle(full,
                                                  steps,
                                                  p.lower_corner,
                                                  p.upper_corner);
        std::set<Triangulation<3>::active_cell_iterator> inside;
        for (const auto &cell : full.active_cell_iterators())
          {
            bool interior = true;
            for (unsigned int d = 0; d < 3; ++d)
              interior = interior &&
                         cell->center()[d] > p.lower_corner[d] + t &&
                         cell->center()[d] < p.upper_corner[d] - t;
            if (interior)
              inside.insert(cell);
          }
        GridGenerator::create_triangulation_with_removed_cells(full,
                                                               inside,
                                                               hex);
        GridGenerator::convert_hypercube_to_simplex_mesh(hex, tria);
      }

      /** Global refinements of a hex mesh of radius @p radius (at most
       *  6): 24 tets per hex give edges of about half the hex size, so the
       *  hexes aim at 1.5 @p h. */
      unsigned int
      hex_refinements(const double radius, const double h)
      {
        const double hex_size    = 1.5 * h;
        unsigned int refinements = 0;
        while (radius / std::pow(2.0, refinements) > hex_size &&
               refinements < 6)
          ++refinements;
        return refinements;
      }

      /** A cylinder along z from deal.II's hex cylinder. */
      void
      cylinder_mesh(const MeshParameters &p,
                    const double          h,
                    Triangulation<3>     &tria)
      {
        // deal.II's cylinder lies along x.
        const unsigned int refinements = hex_refinements(p.radius, h);
        const double       cell_length = p.radius / std::pow(2.0, refinements);
        Triangulation<3>   hex;
        GridGenerator::subdivided_cylinder(
          hex,
          std::max(1u,
                   static_cast<unsigned int>(std::round(
                     p.length / cell_length / std::pow(2.0, refinements)))),
          p.radius,
          p.length / 2);
        hex.refine_global(refinements);
        to_simplices(hex, CylindricalManifold<3>(0), 0, tria);
        GridTools::rotate(Tensor<1, 3>({0., 1., 0.}), -M_PI / 2, tria);
      }

      /** A sphere from deal.II's hex ball. */
      void
      sphere_mesh(const MeshParameters &p,
                  const double          h,
                  Triangulation<3>     &tria)
      {
        const unsigned int refinements = hex_refinements(p.radius, h);
        Triangulation<3>   hex;
        GridGenerator::hyper_ball(hex, Point<3>(), p.radius);
        hex.refine_global(refinements);
        to_simplices(hex, SphericalManifold<3>(Point<3>()), 0, tria);
      }

      /** A gmsh file, its counts and orientation checked before deal.II's
       *  GridIn reads it. */
      void
      gmsh_mesh(const MeshParameters     &p,
                const std::string        &where,
                std::vector<std::string> &warnings,
                Triangulation<3>         &tria)
      {
        check_gmsh_counts(p.file_name);
        const auto inverted = inverted_gmsh_tetrahedra(p.file_name);
        if (inverted.first > 0)
          warnings.push_back(
            where + ": " + std::to_string(inverted.first) + " tetrahedra of '" +
            p.file_name +
            "' have a negative volume (vertex order inverted; the first "
            "is element " +
            std::to_string(inverted.second) +
            "); re-oriented on reading. Check the mesh generator's "
            "output.");
        GridIn<3>     in(tria);
        std::ifstream f(p.file_name);
        AssertThrow(f, ExcInput("cannot open mesh file '" + p.file_name + "'"));
        in.read_msh(f);
        if (p.scale != 1.0)
          GridTools::scale(p.scale, tria);
      }

      /** CGAL needs f < 0 at the interior point and the body inside the
       *  ball; a violated assumption makes it crash, so check both (the
       *  sphere at 4000 points, Fibonacci spiral). */
      void
      check_implicit_domain(const Function<3> &f,
                            const Point<3>    &interior,
                            const double       radius,
                            const std::string &where)
      {
        AssertThrow(f.value(interior) < 0,
                    ExcInput(where + ": 'Function expression' is not "
                                     "negative at 'Interior point'"));
        const unsigned int n_samples = 4000;
        for (unsigned int k = 0; k < n_samples; ++k)
          {
            const double   z   = 1 - 2 * (k + 0.5) / n_samples;
            const double   rho = std::sqrt(1 - z * z);
            const double   phi = k * M_PI * (3 - std::sqrt(5.));
            const Point<3> q =
              interior +
              radius *
                Tensor<1, 3>({rho * std::cos(phi), rho * std::sin(phi), z});
            AssertThrow(f.value(q) > 0,
                        ExcInput(where +
                                 ": the body is not inside the "
                                 "ball of 'Bounding radius' " +
                                 Utilities::to_string(radius) +
                                 " m around 'Interior point' (the "
                                 "expression is not positive at " +
                                 Utilities::to_string(q[0]) + ", " +
                                 Utilities::to_string(q[1]) + ", " +
                                 Utilities::to_string(q[2]) + ")"));
          }
      }

      /** The body's volume: {f < 0} within the meshing ball, sampled over
       *  the mesh's box widened by two elements. */
      void
      sample_volume(const Function<3>      &f,
                    const Point<3>         &interior,
                    const double            radius,
                    const double            h,
                    const Triangulation<3> &tria,
                    MeshVolume             &volume)
      {
        Point<3> lo = tria.get_vertices()[0], hi = lo;
        for (const auto &v : tria.get_vertices())
          for (unsigned int d = 0; d < 3; ++d)
            {
              lo[d] = std::min(lo[d], v[d]);
              hi[d] = std::max(hi[d], v[d]);
            }
        for (unsigned int d = 0; d < 3; ++d)
          {
            lo[d] = std::max(lo[d] - 2 * h, interior[d] - radius);
            hi[d] = std::min(hi[d] + 2 * h, interior[d] + radius);
          }
        const ScalarFunctionFromFunctionObject<3> in_ball(
          [&](const Point<3> &q) {
            return q.distance(interior) < radius ? f.value(q) : 1.;
          });
        const auto          start = std::chrono::steady_clock::now();
        const SampledVolume sv    = sampled_volume(in_ball, lo, hi);
        volume.seconds            = std::chrono::duration<double>(
                           std::chrono::steady_clock::now() - start)
                           .count();
        volume.exact          = sv.volume;
        volume.standard_error = sv.standard_error;
      }

      /** An implicit or revolution shape meshed by CGAL. */
      void
      implicit_mesh(const MeshParameters &p,
                    const double          h,
                    const std::string    &where,
                    Triangulation<3>     &tria,
                    MeshVolume           *volume)
      {
        std::map<std::string, double> constants;
        for (const auto &c : Utilities::split_string_list(p.constants, ','))
          {
            const auto kv = Utilities::split_string_list(c, '=');
            AssertThrow(kv.size() == 2,
                        ExcInput(where +
                                 ": 'Function constants': expected "
                                 "\"name=value\", got '" +
                                 c + "'"));
            constants[kv[0]] = Utilities::string_to_double(kv[1]);
          }
        std::unique_ptr<Function<3>>       f;
        Point<3>                           interior = p.interior_point;
        double                             radius   = p.bounding_radius;
        std::vector<std::vector<Point<3>>> features;
        if (p.shape == "implicit")
          {
            auto parser = std::make_unique<FunctionParser<3>>(1);
            parser->initialize("x,y,z", p.expression, constants);
            f = std::move(parser);
          }
        else
          {
            auto shell =
              std::make_unique<RevolutionShell>(p.profile, p.wall_thickness);
            interior = shell->interior_point();
            radius   = shell->bounding_radius();
            // The lip's rim is followed by a chain of edges (it
            // zig-zagged between the inner and the outer wall).
            features = shell->rims(h);
            f        = std::move(shell);
          }
        check_implicit_domain(*f, interior, radius, where);
        std::unique_ptr<FunctionParser<3>> size;
        if (!p.size_function.empty())
          {
            size = std::make_unique<FunctionParser<3>>(1);
            size->initialize("x,y,z", p.size_function, constants);
            AssertThrow(size->value(interior) > 0,
                        ExcInput(where + ": 'Size function' is not "
                                         "positive at 'Interior point'"));
          }
        ImplicitMeshData data;
        data.element_size         = h;
        data.size_field           = size.get();
        data.size_scale           = p.size_factor;
        data.optimise             = p.optimise;
        data.facet_distance_ratio = p.facet_distance_ratio;
        data.features             = features;
        mesh_implicit_function(*f, interior, radius, data, tria);
        if (volume != nullptr)
          sample_volume(*f, interior, radius, h, tria, *volume);
      }

      /** The meshed volume against the body's: a deficit larger than 1 %
       *  and than twice the sampling error is a warning (the body is that
       *  much light). */
      void
      check_meshed_volume(const MeshParameters     &p,
                          const std::string        &where,
                          const Triangulation<3>   &tria,
                          MeshVolume               &volume,
                          std::vector<std::string> &warnings)
      {
        volume.meshed = 0;
        for (const auto &cell : tria.active_cell_iterators())
          {
            const Tensor<1, 3> a = cell->vertex(1) - cell->vertex(0),
                               b = cell->vertex(2) - cell->vertex(0),
                               c = cell->vertex(3) - cell->vertex(0);
            volume.meshed += std::abs(a * cross_product_3d(b, c)) / 6;
          }
        if (p.shape == "box" || p.shape == "plate")
          {
            const Tensor<1, 3> size = p.upper_corner - p.lower_corner;
            volume.exact            = std::abs(size[0] * size[1] * size[2]);
          }
        const double deficit = volume.exact - volume.meshed;
        auto         num     = [](const double x, const int digits) {
          std::ostringstream o;
          o << std::setprecision(digits) << x;
          return o.str();
        };
        if (volume.exact > 0 && deficit > 0.01 * volume.exact &&
            deficit > 2 * volume.standard_error)
          warnings.push_back(
            where + ": the mesh holds " +
            num(100 * volume.meshed / volume.exact, 3) +
            " % of the body's volume (" + num(volume.meshed, 4) + " of " +
            num(volume.exact, 4) +
            " m^3): its mass is short by as much; for a finer boundary lower "
            "'Facet distance ratio' (now " +
            num(p.facet_distance_ratio, 3) +
            "; the deficit shrinks with it, "
            "e.g. " +
            num(p.facet_distance_ratio / 4, 3) + ") or the 'Element size'");
      }
    } // namespace

    void
    create_mesh(const MeshParameters     &p,
                Triangulation<3>         &tria,
                const std::string        &where,
                std::vector<std::string> &warnings,
                MeshVolume               *volume)
    {
      tria.clear();
      const double h = p.element_size_used();
      try
        {
          if (p.shape == "box" || p.shape == "plate")
            box_mesh(p, h, tria);
          else if (p.shape == "hollow box")
            hollow_box_mesh(p, h, tria);
          else if (p.shape == "cylinder")
            cylinder_mesh(p, h, tria);
          else if (p.shape == "sphere")
            sphere_mesh(p, h, tria);
          else if (p.shape == "gmsh")
            gmsh_mesh(p, where, warnings, tria);
          else if (p.shape == "implicit" || p.shape == "revolution")
            implicit_mesh(p, h, where, tria, volume);
          else
            throw ExcInput(where + ": unknown mesh shape '" + p.shape + "'");
        }
      catch (const ExcInput &)
        {
          throw;
        }
      catch (const std::exception &e)
        {
          throw ExcInput(where + ": could not create the " + p.shape + " mesh" +
                         (p.shape == "gmsh" ? " from '" + p.file_name + "'" :
                                              std::string()) +
                         ": " + message_of(e));
        }

      AssertThrow(tria.n_active_cells() > 0,
                  ExcInput(where + ": the " + p.shape + " mesh has no cells"));
      if (volume != nullptr)
        check_meshed_volume(p, where, tria, *volume, warnings);
      for (const auto &cell : tria.active_cell_iterators())
        AssertThrow(cell->reference_cell() == ReferenceCells::Tetrahedron,
                    ExcInput(where +
                             ": the mesh contains a cell that is not a "
                             "tetrahedron (cell " +
                             std::to_string(cell->active_cell_index()) +
                             "); shatter needs linear tetrahedra"));
    }
  } // namespace Mesh
} // namespace shatter
