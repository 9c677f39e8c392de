#include <deal.II/base/utilities.h>

#include <shatter/base/exceptions.h>
#include <shatter/scene/all_parameters.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

using namespace dealii;

namespace shatter
{
  namespace Scene
  {
    namespace
    {
      std::string
      join(const std::vector<std::string> &names)
      {
        std::string s;
        for (const auto &n : names)
          s += (s.empty() ? "" : ", ") + n;
        return s;
      }

      Tensor<1, 3>
      vec(const std::string &s, const std::string &what)
      {
        return Parameters::parse_point(s, what);
      }
    } // namespace

    // ------------------------------------------------------------- bodies
    void
    BodyParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Material",
                        "",
                        Patterns::Anything(),
                        "Name of the material of this body (one of "
                        "Scene/Materials). Required.");
      prm.declare_entry("Translation",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "Translation applied to the mesh after rotation [m].");
      prm.declare_entry("Rotation axis",
                        "0, 0, 1",
                        Parameters::vector_pattern(),
                        "Axis of the rotation applied to the mesh, through "
                        "the origin of the mesh coordinates.");
      prm.declare_entry("Rotation angle",
                        "0",
                        Patterns::Double(),
                        "Rotation angle about 'Rotation axis' [degrees].");
      prm.declare_entry("Initial velocity",
                        "0, 0, 0",
                        Patterns::Anything(),
                        "Initial velocity [m/s]: three numbers \"vx, vy, vz\" "
                        "(a translation), or three expressions \"vx; vy; vz\" "
                        "of the placed position x, y, z at t = 0 [m] (an "
                        "expanding ring: \"100*x/0.05; 100*y/0.05; 0\"), "
                        "the syntax of a boundary condition's Velocity.");
      prm.declare_entry("Initial angular velocity",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "Initial angular velocity about the body's centre "
                        "of mass [rad/s].");
      prm.declare_entry("Start as particles",
                        "false",
                        Patterns::Bool(),
                        "Every node of the mesh starts as a debris particle "
                        "(all its elements failed): a granular pile or a "
                        "debris cloud from a mesh, with the nodes' lumped "
                        "masses.");
      prm.declare_entry(
        "Element formulation",
        "auto",
        Patterns::Selection("auto|constant-strain|nodal-pressure"),
        "constant-strain: the linear tetrahedron. nodal-pressure: "
        "the pressure of each element from the average of its "
        "nodes' volume ratios (Bonet & Burton 1998; LS-DYNA "
        "element form 13), against the volumetric locking of "
        "isochoric plastic flow. auto: nodal-pressure for "
        "materials with plasticity, constant-strain otherwise.");
      Mesh::MeshParameters::declare_parameters(prm);
    }

    void
    BodyParameters::parse_parameters(ParameterHandler            &prm,
                                     const Parameters::InputFile &input,
                                     const std::string           &path)
    {
      material = prm.get("Material");
      if (material.empty())
        Parameters::throw_entry_error(input,
                                      path,
                                      "Material",
                                      "required: the name of a material "
                                      "listed in Scene/Materials");
      translation    = vec(prm.get("Translation"), path + "/Translation");
      rotation_axis  = vec(prm.get("Rotation axis"), path + "/Rotation axis");
      rotation_angle = prm.get_double("Rotation angle") * M_PI / 180;
      if (rotation_angle != 0 && rotation_axis.norm() == 0)
        Parameters::throw_entry_error(input,
                                      path,
                                      "Rotation axis",
                                      "must be a non-zero vector");
      {
        const std::string v = prm.get("Initial velocity");
        velocity_expression.clear();
        velocity = Tensor<1, 3>();
        if (v.find(';') != std::string::npos)
          {
            if (Utilities::split_string_list(v, ';').size() != 3)
              Parameters::throw_entry_error(
                input,
                path,
                "Initial velocity",
                "expected three numbers \"vx, vy, vz\" "
                "or three expressions \"vx; vy; vz\" "
                "of x, y, z, got '" +
                  v + "'");
            velocity_expression = v;
          }
        else
          velocity = vec(v, path + "/Initial velocity");
      }
      angular_velocity    = vec(prm.get("Initial angular velocity"),
                             path + "/Initial angular velocity");
      element_formulation = prm.get("Element formulation");
      start_as_particles  = prm.get_bool("Start as particles");
      mesh.parse_parameters(prm, input, path);
    }

    // ------------------------------------------------ boundary conditions
    void
    BoundaryConditionParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Body",
                        "",
                        Patterns::Anything(),
                        "Name of the body whose nodes are constrained. "
                        "Required.");
      prm.declare_entry("Type",
                        "",
                        Patterns::Anything(),
                        "fixed: v = 0. velocity: v = 'Velocity'. roller: the "
                        "velocity component along 'Normal' is zero. "
                        "Required.");
      prm.declare_entry("Selector",
                        "boundary id",
                        Patterns::Selection("all|boundary id|box|plane"),
                        "Which nodes: all nodes of the body; the nodes on "
                        "faces with one of 'Boundary ids'; the nodes inside "
                        "the box 'Box lower corner'..'Box upper corner'; the "
                        "nodes within 'Tolerance' of the plane through "
                        "'Plane point' with normal 'Normal'. Coordinates are "
                        "placed coordinates at t = 0.");
      prm.declare_entry("Boundary ids",
                        "",
                        Patterns::List(Patterns::Integer(0), 0, 255, ","),
                        "Boundary ids for Selector = boundary id (see "
                        "Mesh/Shape for the ids of each shape).");
      prm.declare_entry("Box lower corner",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "Selector = box: lower corner [m].");
      prm.declare_entry("Box upper corner",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "Selector = box: upper corner [m].");
      prm.declare_entry("Plane point",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "Selector = plane: a point of the plane [m].");
      prm.declare_entry("Normal",
                        "0, 0, 1",
                        Parameters::vector_pattern(),
                        "Plane normal (Selector = plane) and the constrained "
                        "direction (Type = roller).");
      prm.declare_entry("Tolerance",
                        "1e-9",
                        Patterns::Double(0),
                        "Selector = plane: distance from the plane within "
                        "which nodes are selected [m].");
      prm.declare_entry("Velocity",
                        "0; 0; 0",
                        Patterns::Anything(),
                        "Type = velocity: three expressions separated by ';' "
                        "for vx, vy, vz [m/s], functions of the reference "
                        "position x, y, z [m] and time t [s].");
    }

    void
    BoundaryConditionParameters::parse_parameters(
      ParameterHandler            &prm,
      const Parameters::InputFile &input,
      const std::string           &path)
    {
      body = prm.get("Body");
      if (body.empty())
        Parameters::throw_entry_error(input,
                                      path,
                                      "Body",
                                      "required: a name from Scene/Bodies");
      const std::string t = Parameters::get_required_selection(
        prm, input, path, "Type", "fixed|velocity|roller");
      type                = t == "fixed"    ? Type::fixed :
                            t == "velocity" ? Type::velocity :
                                              Type::roller;
      const std::string s = prm.get("Selector");
      selector            = s == "all"         ? Selector::all :
                            s == "boundary id" ? Selector::boundary_id :
                            s == "box"         ? Selector::box :
                                                 Selector::plane;
      boundary_ids.clear();
      for (const auto &id :
           Utilities::split_string_list(prm.get("Boundary ids"), ','))
        boundary_ids.push_back(Utilities::string_to_int(id));
      if (selector == Selector::boundary_id && boundary_ids.empty())
        Parameters::throw_entry_error(input,
                                      path,
                                      "Boundary ids",
                                      "required for Selector = boundary id");
      box_lower   = Parameters::parse_point(prm.get("Box lower corner"), path);
      box_upper   = Parameters::parse_point(prm.get("Box upper corner"), path);
      plane_point = Parameters::parse_point(prm.get("Plane point"), path);
      normal      = vec(prm.get("Normal"), path + "/Normal");
      if (normal.norm() == 0)
        Parameters::throw_entry_error(input,
                                      path,
                                      "Normal",
                                      "must be a non-zero vector");
      normal /= normal.norm();
      tolerance = prm.get_double("Tolerance");
      velocity  = prm.get("Velocity");
      if (Utilities::split_string_list(velocity, ';').size() != 3)
        Parameters::throw_entry_error(input,
                                      path,
                                      "Velocity",
                                      "expected three expressions "
                                      "\"vx; vy; vz\"");
    }

    // ------------------------------------------------------------ scene
    void
    SceneParameters::declare_libraries(ParameterHandler &prm,
                                       const SceneNames &names)
    {
      for (const auto &m : names.materials)
        {
          prm.enter_subsection("Material " + m);
          prm.declare_entry(
            "Library",
            "",
            Patterns::Anything(),
            "A material of the library (prm/materials/NAME.prm, "
            "e.g. ofhc_copper) or a .prm file relative to this "
            "file: its entries are read first, and the entries "
            "written here override them. Empty: none.");
          prm.leave_subsection();
        }
    }

    void
    SceneParameters::declare_lists(ParameterHandler &prm)
    {
      prm.enter_subsection("Scene");
      prm.declare_entry("Bodies",
                        "",
                        Patterns::List(Patterns::Anything()),
                        "Names of the bodies; each has a subsection "
                        "'Body NAME'. At least one.");
      prm.declare_entry("Materials",
                        "",
                        Patterns::List(Patterns::Anything()),
                        "Names of the materials; each has a subsection "
                        "'Material NAME'.");
      prm.declare_entry("Boundary conditions",
                        "",
                        Patterns::List(Patterns::Anything()),
                        "Names of the boundary conditions; each has a "
                        "subsection 'Boundary condition NAME'. Empty: none.");
      prm.declare_entry("Rigid planes",
                        "",
                        Patterns::List(Patterns::Anything()),
                        "Names of fixed rigid planes (ground, walls); each "
                        "has a subsection 'Rigid plane NAME'. Empty: none.");
      prm.leave_subsection();
    }

    SceneNames
    SceneParameters::parse_lists(ParameterHandler &prm)
    {
      SceneNames n;
      prm.enter_subsection("Scene");
      n.bodies    = Parameters::parse_names(prm.get("Bodies"));
      n.materials = Parameters::parse_names(prm.get("Materials"));
      n.boundary_conditions =
        Parameters::parse_names(prm.get("Boundary conditions"));
      n.rigid_planes = Parameters::parse_names(prm.get("Rigid planes"));
      prm.leave_subsection();
      return n;
    }

    void
    SceneParameters::declare_parameters(ParameterHandler &prm,
                                        const SceneNames &names)
    {
      declare_lists(prm);
      prm.enter_subsection("Scene");
      prm.declare_entry(
        "Gravity",
        "0, 0, 0",
        Parameters::vector_pattern(),
        "Gravitational acceleration [m/s^2], e.g. 0, 0, -9.81.");
      prm.declare_entry("Resolutions",
                        "",
                        Patterns::Map(Patterns::Anything(),
                                      Patterns::Double(0)),
                        "Named mesh resolutions of the scene, \"name: "
                        "factor, ...\" (e.g. \"preview: 2, paper: 1\"): the "
                        "factor multiplies every body's 'Element size' and "
                        "'Size function' (and divides box 'Subdivisions') "
                        "[-]. Empty: none.");
      prm.declare_entry("Resolution",
                        "",
                        Patterns::Anything(),
                        "Which of 'Resolutions' this run uses (e.g. --set "
                        "Scene/Resolution=paper). Empty: the first one, or "
                        "factor 1 when there are none.");
      prm.leave_subsection();
      for (const auto &b : names.bodies)
        {
          prm.enter_subsection("Body " + b);
          BodyParameters::declare_parameters(prm);
          prm.leave_subsection();
        }
      declare_libraries(prm, names);
      for (const auto &m : names.materials)
        {
          prm.enter_subsection("Material " + m);
          Material::MaterialParameters::declare_parameters(prm);
          prm.leave_subsection();
        }
      for (const auto &c : names.boundary_conditions)
        {
          prm.enter_subsection("Boundary condition " + c);
          BoundaryConditionParameters::declare_parameters(prm);
          prm.leave_subsection();
        }
      for (const auto &c : names.rigid_planes)
        {
          prm.enter_subsection("Rigid plane " + c);
          Contact::RigidPlaneParameters::declare_parameters(prm);
          prm.leave_subsection();
        }
    }

    void
    SceneParameters::parse_parameters(ParameterHandler            &prm,
                                      const Parameters::InputFile &input)
    {
      names             = parse_lists(prm);
      auto check_unique = [&](const std::vector<std::string> &list,
                              const std::string              &entry) {
        std::set<std::string> seen;
        for (const auto &n : list)
          if (!seen.insert(n).second)
            Parameters::throw_entry_error(input,
                                          "Scene",
                                          entry,
                                          "the name '" + n + "' appears twice");
      };
      check_unique(names.bodies, "Bodies");
      check_unique(names.materials, "Materials");
      check_unique(names.boundary_conditions, "Boundary conditions");
      check_unique(names.rigid_planes, "Rigid planes");
      if (names.bodies.empty())
        Parameters::throw_entry_error(input,
                                      "Scene",
                                      "Bodies",
                                      "a scene needs at least one body");
      if (names.materials.empty())
        Parameters::throw_entry_error(input,
                                      "Scene",
                                      "Materials",
                                      "a scene needs at least one material");

      prm.enter_subsection("Scene");
      gravity           = vec(prm.get("Gravity"), "Scene/Gravity");
      resolution        = prm.get("Resolution");
      resolution_factor = 1;
      {
        std::vector<std::pair<std::string, double>> levels;
        for (const auto &item :
             Utilities::split_string_list(prm.get("Resolutions"), ','))
          {
            const auto kv = Utilities::split_string_list(item, ':');
            for (const auto &l : levels)
              if (l.first == kv.at(0))
                Parameters::throw_entry_error(
                  input,
                  "Scene",
                  "Resolutions",
                  "the name '" + kv.at(0) +
                    "' appears twice; accepted: each name once, "
                    "\"preview: 2, paper: 1\"");
            levels.emplace_back(kv.at(0),
                                Utilities::string_to_double(kv.at(1)));
          }
        if (!levels.empty() || !resolution.empty())
          {
            if (resolution.empty())
              resolution = levels.front().first;
            auto it =
              std::find_if(levels.begin(), levels.end(), [&](const auto &l) {
                return l.first == resolution;
              });
            if (it == levels.end())
              {
                std::vector<std::string> accepted;
                for (const auto &l : levels)
                  accepted.push_back(l.first);
                Parameters::throw_entry_error(
                  input,
                  "Scene",
                  "Resolution",
                  "unknown resolution '" + resolution + "'; accepted: " +
                    (accepted.empty() ? std::string("none (the scene has no "
                                                    "'Resolutions')") :
                                        join(accepted)));
              }
            resolution_factor = it->second;
          }
      }
      prm.leave_subsection();

      materials.clear();
      for (const auto &m : names.materials)
        {
          const std::string path = "Material " + m;
          prm.enter_subsection(path);
          Material::MaterialParameters mp;
          mp.name = m;
          mp.parse_parameters(prm, input, path);
          materials.push_back(mp);
          prm.leave_subsection();
        }
      bodies.clear();
      for (const auto &b : names.bodies)
        {
          const std::string path = "Body " + b;
          prm.enter_subsection(path);
          BodyParameters bp;
          bp.name = b;
          bp.parse_parameters(prm, input, path);
          bp.mesh.size_factor = resolution_factor;
          prm.leave_subsection();
          if (std::find(names.materials.begin(),
                        names.materials.end(),
                        bp.material) == names.materials.end())
            Parameters::throw_entry_error(input,
                                          path,
                                          "Material",
                                          "unknown material '" + bp.material +
                                            "'; accepted: " +
                                            join(names.materials));
          bodies.push_back(bp);
        }
      boundary_conditions.clear();
      for (const auto &c : names.boundary_conditions)
        {
          const std::string path = "Boundary condition " + c;
          prm.enter_subsection(path);
          BoundaryConditionParameters bc;
          bc.name = c;
          bc.parse_parameters(prm, input, path);
          prm.leave_subsection();
          if (std::find(names.bodies.begin(), names.bodies.end(), bc.body) ==
              names.bodies.end())
            Parameters::throw_entry_error(input,
                                          path,
                                          "Body",
                                          "unknown body '" + bc.body +
                                            "'; accepted: " +
                                            join(names.bodies));
          boundary_conditions.push_back(bc);
        }
      rigid_planes.clear();
      for (const auto &c : names.rigid_planes)
        {
          const std::string path = "Rigid plane " + c;
          prm.enter_subsection(path);
          Contact::RigidPlaneParameters rp;
          rp.name = c;
          rp.parse_parameters(prm, input, path);
          prm.leave_subsection();
          if (!rp.ground_material.empty() &&
              std::find(names.materials.begin(),
                        names.materials.end(),
                        rp.ground_material) == names.materials.end())
            Parameters::throw_entry_error(
              input,
              path,
              "Ground material",
              "unknown material '" + rp.ground_material +
                "'; accepted: a name of Scene/Materials (" +
                join(names.materials) + ")");
          rigid_planes.push_back(rp);
        }
    }

    unsigned int
    SceneParameters::material_index(const std::string &name) const
    {
      for (unsigned int i = 0; i < materials.size(); ++i)
        if (materials[i].name == name)
          return i;
      throw ExcInput("unknown material '" + name + "'");
    }
  } // namespace Scene

  // ------------------------------------------------------------- all
  void
  AllParameters::declare_parameters(ParameterHandler        &prm,
                                    const Scene::SceneNames &names)
  {
    Time::SimulationParameters::declare_parameters(prm);
    Output::OutputParameters::declare_parameters(prm);
    Contact::ContactParameters::declare_parameters(prm);
    Particles::ParticleParameters::declare_parameters(prm);
    Render::RenderParameters::declare_parameters(prm);
    Scene::SceneParameters::declare_parameters(prm, names);
  }

  namespace
  {
    /**
     * The material library files named by 'Material NAME/Library', as
     * parameter texts wrapped in their subsection (the first line of a
     * library file is a comment, replaced by the subsection line so that
     * line numbers stay right).
     */
    std::vector<Parameters::InputFile>
    material_libraries(const Parameters::InputFile &input,
                       const Scene::SceneNames     &names)
    {
      ParameterHandler prm;
      Scene::SceneParameters::declare_libraries(prm, names);
      input.parse(prm, true);
      std::vector<Parameters::InputFile> libraries;
      for (const auto &m : names.materials)
        {
          prm.enter_subsection("Material " + m);
          const std::string name = prm.get("Library");
          prm.leave_subsection();
          if (name.empty())
            continue;
          std::vector<std::string> candidates;
          if (name.size() > 4 && name.substr(name.size() - 4) == ".prm")
            candidates.push_back(
              Parameters::resolve_path(name, input.directory()));
          else
            {
              candidates.push_back(input.directory() + "/../materials/" + name +
                                   ".prm");
              candidates.push_back(input.directory() + "/materials/" + name +
                                   ".prm");
              candidates.push_back(std::string(SHATTER_MATERIALS_DIR) + "/" +
                                   name + ".prm");
            }
          std::string file;
          for (const auto &c : candidates)
            if (std::ifstream(c))
              {
                file = c;
                break;
              }
          if (file.empty())
            Parameters::throw_entry_error(
              input,
              "Material " + m,
              "Library",
              "no library file for '" + name + "' (looked for " +
                candidates.front() + " and in " SHATTER_MATERIALS_DIR ")");
          std::ifstream      in(file);
          std::ostringstream text;
          text << in.rdbuf();
          std::string t     = text.str();
          const auto  first = t.find('\n');
          AssertThrow(!t.empty() && t[0] == '#',
                      ExcInput(file +
                               ":1: a material library file starts with a "
                               "comment line (it is replaced by the "
                               "subsection line)"));
          t = "subsection Material " + m + t.substr(first) + "\nend\n";
          libraries.push_back(Parameters::InputFile::from_string(t, file));
        }
      return libraries;
    }
  } // namespace

  namespace
  {
    /** Bytes per tetrahedron of a run (meshes, state, contact surfaces,
     *  particles, frames and render states): the vase preview peaks at
     *  209 MB for 9 829 tetrahedra, 155 MB without them (doc/user-guide.md,
     *  "Pre-flight"). */
    constexpr double bytes_per_tetrahedron = 6000;
    /** What a run takes before its first element (libraries) [bytes]. */
    constexpr double base_bytes = 200e6;

    /** MemAvailable of /proc/meminfo [bytes]; 0 if unknown. */
    double
    available_memory()
    {
      std::ifstream in("/proc/meminfo");
      std::string   key, unit;
      double        kb = 0;
      while (in >> key >> kb >> unit)
        if (key == "MemAvailable:")
          return 1024 * kb;
      return 0;
    }

    /**
     * Issue 19 item 3: before meshing, the tetrahedra the scene's mesh
     * settings will make and the memory they need, against
     * Simulation/Memory limit or the machine's available memory.
     */
    void
    preflight(const AllParameters &p, const Parameters::InputFile &input)
    {
      double      total = 0, largest = -1;
      std::string body;
      bool        bound = false;
      for (const auto &b : p.scene.bodies)
        {
          bool         ub = false;
          const double n  = Mesh::estimated_tetrahedra(b.mesh, &ub);
          total += n;
          if (n > largest)
            {
              largest = n;
              body    = b.name;
              bound   = ub;
            }
        }
      const bool   set_limit = p.simulation.memory_limit > 0;
      const double limit =
        set_limit ? p.simulation.memory_limit : available_memory();
      const double bytes = base_bytes + bytes_per_tetrahedron * total;
      // An upper bound (an implicit shape) refuses only far beyond the limit.
      if (!(limit > 0) || bytes <= (bound ? 100 : 1) * limit)
        return;
      auto gb = [](const double b) {
        std::ostringstream s;
        s << std::setprecision(3) << b / 1e9 << " GB";
        return s.str();
      };
      std::ostringstream n;
      n << std::setprecision(3) << total;
      std::ostringstream nb;
      nb << std::setprecision(3) << largest;
      const auto &mesh =
        std::find_if(p.scene.bodies.begin(),
                     p.scene.bodies.end(),
                     [&](const auto &b) { return b.name == body; })
          ->mesh;
      const double factor =
        std::cbrt(bytes / ((bound ? 100 : 1) * limit)) * 1.1;
      std::ostringstream h;
      h << std::setprecision(3) << mesh.element_size * factor;
      Parameters::throw_entry_error(
        input,
        "Body " + body + "/Mesh",
        mesh.shape == "gmsh" ? "File name" : "Element size",
        "the scene's meshes come to about " + n.str() + " tetrahedra (Body " +
          body + ": " + nb.str() +
          (bound ? ", an upper bound from its bounding ball" : "") +
          "), which need about " + gb(bytes) + " of memory; the limit is " +
          gb(limit) + " (" +
          (set_limit ? std::string("Simulation/Memory limit") :
                       std::string("the memory available on this machine")) +
          "); accepted: " +
          (base_bytes >= limit ?
             "a 'Simulation/Memory limit' above " + gb(base_bytes) +
               " (what a run takes before its first element)" :
             (mesh.shape == "gmsh" ?
                std::string("a smaller mesh") :
                "an element size of about " + h.str() + " m or larger") +
               ", or a larger 'Simulation/Memory limit' [bytes]"));
    }
  } // namespace

  AllParameters
  AllParameters::read(const Parameters::InputFile &input)
  {
    Scene::SceneNames names;
    {
      ParameterHandler lists;
      Scene::SceneParameters::declare_lists(lists);
      input.parse(lists, true);
      names = Scene::SceneParameters::parse_lists(lists);
    }
    ParameterHandler prm;
    declare_parameters(prm, names);
    // Library entries first: the scene's own entries override them.
    for (const auto &library : material_libraries(input, names))
      library.parse(prm, false);
    try
      {
        input.parse(prm, false);
      }
    catch (const ExcInput &e)
      {
        // An empty list leaves 'subsection Body NAME' (or Material NAME)
        // undeclared, and deal.II's "no such subsection" blames that line:
        // the list is the cause.
        const std::string m = message_of(e);
        if (m.find("no such subsection") != std::string::npos &&
            (names.bodies.empty() || names.materials.empty()))
          Parameters::throw_entry_error(
            input,
            "Scene",
            names.bodies.empty() ? "Bodies" : "Materials",
            std::string("the list is empty; accepted: the names "
                        "of the scene's ") +
              (names.bodies.empty() ? "bodies, \"ball, plate\", each with a "
                                      "subsection 'Body NAME'" :
                                      "materials, each with a subsection "
                                      "'Material NAME'"));
        throw;
      }

    AllParameters p;
    p.file_name = input.name();
    p.simulation.parse_parameters(prm, input);
    p.output.parse_parameters(prm, input);
    p.contact.parse_parameters(prm, input);
    p.particles.parse_parameters(prm, input);
    {
      // 'Ground height' is free text ("auto" or a number): checked here,
      // where the error can name the file and line.
      prm.enter_subsection("Render");
      const std::string gh = prm.get("Ground height");
      prm.leave_subsection();
      bool ok = gh == "auto";
      if (!ok)
        try
          {
            Utilities::string_to_double(gh);
            ok = true;
          }
        catch (...)
          {}
      if (!ok)
        Parameters::throw_entry_error(input,
                                      "Render",
                                      "Ground height",
                                      "got '" + gh +
                                        "'; accepted: auto or a "
                                        "height z [m]");
    }
    p.render.parse_parameters(prm);
    p.scene.parse_parameters(prm, input);
    if (!p.output.cloud_bumper.empty() &&
        std::find(names.bodies.begin(),
                  names.bodies.end(),
                  p.output.cloud_bumper) == names.bodies.end())
      Parameters::throw_entry_error(input,
                                    "Output/Debris cloud",
                                    "Bumper",
                                    "unknown body '" + p.output.cloud_bumper +
                                      "'; accepted: a name of Scene/Bodies (" +
                                      Scene::join(names.bodies) + ") or empty");
    preflight(p, input);
    {
      // The physics entries, for the restart check (ShortPRM: every entry,
      // "subsection"/"set"/"end" lines, no comments).
      std::ostringstream out;
      prm.print_parameters(out, ParameterHandler::ShortPRM);
      std::istringstream       in(out.str());
      std::string              line;
      std::vector<std::string> path;
      while (std::getline(in, line))
        {
          const std::string t = Utilities::trim(line);
          if (t.rfind("subsection ", 0) == 0)
            path.push_back(Utilities::trim(t.substr(11)));
          else if (t == "end")
            {
              if (!path.empty())
                path.pop_back();
            }
          else if (t.rfind("set ", 0) == 0)
            {
              const auto  eq    = t.find('=');
              const auto  entry = Utilities::trim(t.substr(4, eq - 4));
              std::string key;
              for (const auto &q : path)
                key += q + "/";
              key += entry;
              if (!path.empty() && (path[0] == "Output" || path[0] == "Render"))
                continue;
              if (key == "Simulation/End time" ||
                  key == "Simulation/Output directory")
                continue;
              p.physics_entries.push_back(
                key + " = " +
                (eq == std::string::npos ? "" :
                                           Utilities::trim(t.substr(eq + 1))));
            }
        }
      std::sort(p.physics_entries.begin(), p.physics_entries.end());
    }
    return p;
  }

  void
  AllParameters::print(std::ostream &out, const Parameters::InputFile *input)
  {
    Scene::SceneNames names;
    if (input)
      {
        ParameterHandler lists;
        Scene::SceneParameters::declare_lists(lists);
        input->parse(lists, true);
        names = Scene::SceneParameters::parse_lists(lists);
      }
    else
      names = {{"NAME"}, {"NAME"}, {"NAME"}, {"NAME"}};
    ParameterHandler prm;
    declare_parameters(prm, names);
    if (input)
      input->parse(prm, true);
    prm.print_parameters(out, ParameterHandler::PRM);
  }
  std::string
  AllParameters::physics_text() const
  {
    std::string text;
    for (const auto &e : physics_entries)
      text += e + "\n";
    return text;
  }

  std::uint32_t
  AllParameters::physics_hash() const
  {
    const std::string text = physics_text();
    return static_cast<std::uint32_t>(
      crc32_z(crc32(0L, Z_NULL, 0),
              reinterpret_cast<const Bytef *>(text.data()),
              static_cast<z_size_t>(text.size())));
  }
} // namespace shatter
