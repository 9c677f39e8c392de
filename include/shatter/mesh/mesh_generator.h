/**
 * @file
 * Tetrahedral meshes of a body: deal.II GridGenerator shapes converted to
 * simplices, gmsh files read by GridIn, and implicit shapes meshed by CGAL
 * (through GridGenerator::implicit_function).
 */
#ifndef shatter_mesh_mesh_generator_h
#define shatter_mesh_mesh_generator_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <deal.II/grid/tria.h>

#include <shatter/base/parameters.h>

#include <array>
#include <string>

namespace shatter
{
  namespace Mesh
  {
    /**
     * Parameters of subsection "Mesh" of a body.  All lengths in metres.
     */
    struct MeshParameters
    {
      /** box, plate, cylinder, sphere, gmsh or implicit. */
      std::string shape;
      /** Target edge length of the tetrahedra [m]. */
      double element_size;
      /** Box and plate corners [m]. */
      dealii::Point<3> lower_corner, upper_corner;
      /** Optional explicit subdivisions of a box (overrides element size). */
      std::vector<unsigned int> subdivisions;
      /** Cylinder and sphere radius [m]; cylinder length along z [m]. */
      double radius, length;
      /** gmsh file (resolved relative to the parameter file) and scale. */
      std::string file_name;
      double      scale;
      /** Implicit shape: expression negative inside, its constants. */
      std::string expression, constants;
      /** implicit: element size field (empty: constant) and sliver removal. */
      std::string size_function;
      /** hollow box: wall thickness [m]. */
      double wall_thickness = 0;
      /** revolution: profile points (r, z) of the mid-surface [m]. */
      std::vector<std::array<double, 2>> profile;
      bool                               optimise = true;
      /** implicit and revolution: CGAL's facet distance (how far a boundary
       *  facet may lie from the surface) over the element size [-]. */
      double facet_distance_ratio = 0.1;
      /** Scene/Resolutions factor on element size and size field [-]. */
      double           size_factor = 1;
      dealii::Point<3> interior_point;
      double           bounding_radius;

      /** The element size the mesher uses [m]: 'Element size' times the
       *  resolution factor, for a revolution at most the wall thickness. */
      double
      element_size_used() const;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input,
                       const std::string           &path);
    };

    /**
     * Create the tetrahedral mesh described by @p p.  Boundary ids: box and
     * plate 0..5 for x-, x+, y-, y+, z-, z+; cylinder 0 hull, 1 bottom (z-),
     * 2 top (z+); sphere and implicit 0; gmsh: the file's physical tags.
     * Throws ExcInput (naming @p where) when the mesh cannot be made or
     * contains cells that are not tetrahedra.  What the mesh needed
     * repaired (gmsh tetrahedra with a negative volume, which deal.II's
     * GridIn re-orients) is appended to @p warnings.
     */
    /**
     * Pre-flight: the number of tetrahedra create_mesh() will make from
     * @p p, computed from the same subdivisions (box, plate, hollow box,
     * cylinder, sphere), from the volume (revolution: about 8.5 V / h^3,
     * regular tetrahedra of edge h), from the file's element count (gmsh)
     * or, for an implicit shape, from its bounding ball (an upper bound;
     * @p upper_bound is then set).
     */
    double
    estimated_tetrahedra(const MeshParameters &p, bool *upper_bound = nullptr);

    /**
     * Check the counts in a gmsh file's $Nodes and $Elements headers
     * against the file's size (each entry takes at least 8 bytes): a
     * header claiming more than the file holds is an ExcInput naming the
     * file, the count and the size, before anything is allocated.
     */
    void
    check_gmsh_counts(const std::string &file_name);

    /** The meshed volume against the body's, where it is known. */
    struct MeshVolume
    {
      double meshed = 0; ///< sum of the tetrahedra [m^3]
      /** The body's volume (implicit, revolution: sampled from the
       *  function; box, plate: exact; 0: not known) and its standard
       *  error [m^3]. */
      double exact = 0, standard_error = 0;
      /** Wall time of the sampling [s]. */
      double seconds = 0;
    };

    /**
     * ... and, for implicit and revolution shapes, the meshed volume
     * against the body's (@p volume, when given): a deficit above 1 %
     * (the body's mass that much short) is appended to @p warnings with
     * the finer boundary setting that recovers it.
     */
    void
    create_mesh(const MeshParameters     &p,
                dealii::Triangulation<3> &tria,
                const std::string        &where,
                std::vector<std::string> &warnings,
                MeshVolume               *volume = nullptr);

    /**
     * The tetrahedra (type 4) of the gmsh 2.2 ASCII file @p file_name whose
     * vertex order gives a negative volume: their count and the gmsh number
     * of the first.  deal.II's GridIn::read_msh re-orients them silently
     * (GridTools::invert_all_negative_measure_cells); this tells the user.
     */
    std::pair<unsigned int, unsigned int>
    inverted_gmsh_tetrahedra(const std::string &file_name);
  } // namespace Mesh
} // namespace shatter

#endif
