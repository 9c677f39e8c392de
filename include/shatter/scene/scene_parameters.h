/**
 * @file
 * What a scene contains: bodies (mesh, placement, material, initial motion),
 * boundary conditions, gravity.  Bodies, materials and boundary conditions
 * are named lists: subsection "Scene" names them, and each has a subsection
 * of its own ("Body NAME", "Material NAME", "Boundary condition NAME").
 */
#ifndef shatter_scene_scene_parameters_h
#define shatter_scene_scene_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <shatter/base/parameters.h>
#include <shatter/contact/contact_parameters.h>
#include <shatter/material/material_parameters.h>
#include <shatter/mesh/mesh_generator.h>

#include <string>
#include <vector>

namespace shatter
{
  namespace Scene
  {
    /**
     * The named lists of a scene, read in a first pass over the file.
     */
    struct SceneNames
    {
      std::vector<std::string> bodies;
      std::vector<std::string> materials;
      std::vector<std::string> boundary_conditions;
      std::vector<std::string> rigid_planes;
    };

    /**
     * One body: "Body NAME".  The mesh is built in its own coordinates,
     * rotated by 'Rotation angle' about 'Rotation axis' through the origin,
     * then translated.  Initial velocity v = v0(x) + omega x (x - x_c), x_c the
     * placed body's centre of mass.
     */
    struct BodyParameters
    {
      std::string          name;
      std::string          material;
      Mesh::MeshParameters mesh;
      dealii::Tensor<1, 3> translation;
      dealii::Tensor<1, 3> rotation_axis;
      double               rotation_angle; ///< [rad] (entry in degrees)
      dealii::Tensor<1, 3> velocity;       ///< [m/s]
      /**
       * "vx; vy; vz" in x, y, z (placed coordinates at t = 0) when the
       * initial velocity is a field; empty for the constant 'velocity'.
       */
      std::string          velocity_expression;
      dealii::Tensor<1, 3> angular_velocity; ///< [rad/s]
      /**
       * "constant-strain", "nodal-pressure" (averaged nodal pressure against
       * volumetric locking) or "auto" (nodal-pressure for plastic materials).
       */
      std::string element_formulation;
      /** All nodes start as particles (all elements failed). */
      bool start_as_particles = false;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input,
                       const std::string           &path);
    };

    /**
     * A kinematic boundary condition on the nodes of one body selected by
     * boundary id, by a box or by a plane (in placed coordinates at t = 0).
     */
    struct BoundaryConditionParameters
    {
      enum class Type
      {
        fixed,    ///< v = 0
        velocity, ///< v = v(x, y, z, t) from 'Velocity'
        roller    ///< v . n = 0 with n = 'Normal'
      };
      enum class Selector
      {
        all,
        boundary_id,
        box,
        plane
      };
      std::string               name;
      std::string               body;
      Type                      type;
      Selector                  selector;
      std::vector<unsigned int> boundary_ids;
      dealii::Point<3>          box_lower, box_upper;
      dealii::Point<3>          plane_point;
      dealii::Tensor<1, 3>      normal;
      double                    tolerance;
      /** Three muparser expressions of x, y, z (reference position) and t. */
      std::string velocity;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input,
                       const std::string           &path);
    };

    /**
     * Subsection "Scene" and the named subsections it lists.
     */
    struct SceneParameters
    {
      SceneNames                                 names;
      dealii::Tensor<1, 3>                       gravity; ///< [m/s^2]
      std::vector<BodyParameters>                bodies;
      std::vector<Material::MaterialParameters>  materials;
      std::vector<BoundaryConditionParameters>   boundary_conditions;
      std::vector<Contact::RigidPlaneParameters> rigid_planes;
      /** Scene/Resolution (empty when the scene names none). */
      std::string resolution;
      /** Factor of the chosen resolution on every body's element size. */
      double resolution_factor = 1;

      /** Declare 'Material NAME/Library' of every material. */
      static void
      declare_libraries(dealii::ParameterHandler &prm, const SceneNames &names);

      /** Declare only the lists (first pass). */
      static void
      declare_lists(dealii::ParameterHandler &prm);
      /** Read the lists (first pass). */
      static SceneNames
      parse_lists(dealii::ParameterHandler &prm);

      /** Declare "Scene" and every named subsection in @p names. */
      static void
      declare_parameters(dealii::ParameterHandler &prm,
                         const SceneNames         &names);
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input);

      /** Index of the material called @p name. */
      unsigned int
      material_index(const std::string &name) const;
    };
  } // namespace Scene
} // namespace shatter

#endif
