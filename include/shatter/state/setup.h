/**
 * @file
 * Building the flat state from the scene: meshes, placement, reference
 * shape gradients, lumped masses (deal.II FEValues, once), node-to-element
 * slots, constraints and initial velocities.
 */
#ifndef shatter_state_setup_h
#define shatter_state_setup_h

#include <deal.II/base/function_parser.h>

#include <deal.II/grid/tria.h>

#include <shatter/mesh/mesh_generator.h>
#include <shatter/scene/scene_parameters.h>
#include <shatter/state/state.h>

#include <memory>
#include <string>
#include <vector>

namespace shatter
{
  namespace State
  {
    /**
     * A body of the scene: its deal.II mesh (placed at t = 0) and where its
     * nodes and elements are in the flat arrays (both in Morton order of
     * their positions for locality).
     */
    struct Body
    {
      std::string                               name;
      unsigned int                              material;
      std::unique_ptr<dealii::Triangulation<3>> tria;
      /** Node index of each vertex of tria (invalid for unused vertices). */
      std::vector<unsigned int> vertex_to_node;
      /** Element index of each cell, by active_cell_index(). */
      std::vector<unsigned int> cell_to_element;
      unsigned int              node_begin, node_end;
      unsigned int              element_begin, element_end;
      /**
       * Element blocks (global element indices, n_blocks + 1 offsets) and
       * their colours: blocks colour_offsets[c] .. colour_offsets[c+1] have
       * colour c, and no two blocks of one colour share a node.
       */
      std::vector<unsigned int> block_offsets;
      std::vector<unsigned int> colour_offsets;
      /** Averaged nodal pressure elements (Element formulation). */
      bool nodal_pressure = false;
      /** The body starts as particles: its elements are failed. */
      bool particles = false;
      /** Its meshed volume against its exact one (where known). */
      Mesh::MeshVolume volume;
    };

    /**
     * Mesh quality figures of the whole scene.
     */
    struct MeshQuality
    {
      unsigned int cells = 0, vertices = 0;
      double       min_edge = 0, max_edge = 0;
      /** Smallest dihedral angle [degrees] and its element. */
      double       min_dihedral_angle   = 0;
      unsigned int min_dihedral_element = 0;
    };

    /**
     * Everything set up from the scene.
     */
    struct Setup
    {
      std::vector<Body> bodies;
      /** Velocity functions of the constraints (Type::velocity). */
      std::vector<std::unique_ptr<dealii::FunctionParser<3>>>
                  velocity_functions;
      MeshQuality quality;
      /** What the input needed repaired (logged, and in summary.json). */
      std::vector<std::string> warnings;
    };

    /**
     * Build @p state and @p setup from @p scene.  Throws ExcInput for a bad
     * mesh (zero-volume or inverted element, empty constraint selection).
     */
    void
    build(const Scene::SceneParameters &scene,
          const std::string            &input_name,
          State                        &state,
          Setup                        &setup);

    /**
     * Face neighbours of the tetrahedra: entry 4 e + f is the element
     * across the face of e opposite its local vertex f, or -1 on the
     * boundary (by sorting the faces' vertex triples).
     */
    std::vector<int>
    face_neighbours(const Elements &elements);

    /** Quality figures computed from the reference configuration. */
    MeshQuality
    mesh_quality(const State &state);
  } // namespace State
} // namespace shatter

#endif
