#include <deal.II/base/utilities.h>

#include <shatter/base/exceptions.h>
#include <shatter/output/render_parameters.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

using namespace dealii;

namespace shatter
{
  namespace Render
  {
    namespace
    {
      /** The picture: size, camera, light, colours, ground. */
      void
      declare_view_entries(ParameterHandler &prm)
      {
        prm.declare_entry("Resolution",
                          "1280, 720",
                          Patterns::List(Patterns::Integer(16), 2, 2, ","),
                          "Image width, height [pixels].");
        prm.declare_entry(
          "Supersampling",
          "2",
          Patterns::Integer(1, 4),
          "Anti-aliasing: pixels rendered per image pixel and axis [-].");
        prm.declare_entry(
          "Camera",
          "follow",
          Patterns::Selection("follow|auto|fixed"),
          "follow: from 'Azimuth' and 'Elevation', frame in every frame "
          "the ball holding 95 % of the nodes around their median, "
          "smoothed over a tenth of the sequence, the near plane halfway "
          "to it (stray debris flying at the eye is clipped); auto: frame "
          "the first frame's bounding box once; fixed: 'Camera position' "
          "and 'Camera target'.");
        prm.declare_entry("Camera position",
                          "1, -1, 1",
                          Patterns::List(Patterns::Double(), 3, 3, ","),
                          "Camera = fixed: eye position [m].");
        prm.declare_entry("Camera target",
                          "0, 0, 0",
                          Patterns::List(Patterns::Double(), 3, 3, ","),
                          "Camera = fixed: point looked at [m].");
        prm.declare_entry("Field of view",
                          "35",
                          Patterns::Double(1, 170),
                          "Vertical field of view [degrees].");
        prm.declare_entry(
          "Azimuth",
          "-60",
          Patterns::Double(),
          "Camera = follow or auto: direction of the eye about z from x [degrees].");
        prm.declare_entry(
          "Elevation",
          "25",
          Patterns::Double(-89, 89),
          "Camera = follow or auto: angle of the eye above the horizontal [degrees].");
        prm.declare_entry(
          "Colour mode",
          "material",
          Patterns::Selection("material|damage"),
          "material: a colour per body; damage: nodal damage through a "
          "colour map (blue 0 .. red 1, the paper's Fig. 3).");
        prm.declare_entry(
          "Particles",
          "spheres",
          Patterns::Selection("spheres|none"),
          "spheres: particles as spheres of their radius; none: not drawn.");
        prm.declare_entry(
          "Shapes",
          "reconstructed",
          Patterns::Selection("reconstructed|mesh"),
          "reconstructed: the shapes of the fragments and particles "
          "by tetrahedral splitting of the failed elements (paper "
          "section 4, the paper's Fig. 8 bottom row); mesh: the "
          "remaining elements' surface, particles as 'Particles' "
          "says (Fig. 8 top row with spheres).");
        prm.declare_entry("Ground",
                          "true",
                          Patterns::Bool(),
                          "Draw the ground plane.");
        prm.declare_entry("Shadows",
                          "true",
                          Patterns::Bool(),
                          "Shadows of the bodies and particles on the ground.");
        prm.declare_entry(
          "Finish",
          "glazed",
          Patterns::List(Patterns::Selection("glazed|stone|matte"), 1, 64, ","),
          "Surface finish per body, in the order of Scene/Bodies (one "
          "value: every body): glazed (a glazed ceramic: a tight, "
          "bright highlight), stone (a wide, faint sheen) or matte "
          "(none).  The particles of a body take its finish.");
        prm.declare_entry(
          "Body colours",
          "",
          Patterns::List(
            Patterns::List(Patterns::Double(0, 1), 3, 3, ","), 0, 64, ";"),
          "Colour per body, in the order of Scene/Bodies, as 'r, g, b' "
          "(0..1) separated by ';' (the last for the bodies after "
          "it); empty: a palette (porcelain white for the first body).");
        prm.declare_entry(
          "Ambient occlusion",
          "true",
          Patterns::Bool(),
          "Screen-space ambient occlusion: creases, the insides of "
          "shards and the ground under piles of debris darken as "
          "the sky light they see shrinks.");
        prm.declare_entry(
          "Ambient occlusion radius",
          "0.05",
          Patterns::Double(0.001, 1),
          "Reach of the ambient occlusion as a fraction of the framed "
          "radius [-]: about the size of the pieces whose piles and "
          "creases it should darken.");
        prm.declare_entry("Shadow softness",
                          "0.02",
                          Patterns::Double(0, 0.5),
                          "Width of the shadows' penumbra as a fraction of the "
                          "framed radius [-] (0: hard shadows).");
        prm.declare_entry(
          "Ground height",
          "auto",
          Patterns::Anything(),
          "z of the ground [m]; auto: the lowest point of the first frame.");
        prm.declare_entry("Background",
                          "0.16, 0.18, 0.22",
                          Patterns::List(Patterns::Double(0, 1), 3, 3, ","),
                          "Background colour (RGB in 0..1).");
      }

      /** What is written and how the surfaces are reconstructed. */
      void
      declare_output_entries(ParameterHandler &prm)
      {
        prm.declare_entry(
          "Render after run",
          "false",
          Patterns::Bool(),
          "Run shatter-render on the output directory when the "
          "simulation ends (needs Output/Write render states).");
        prm.declare_entry("Write surfaces",
                          "false",
                          Patterns::Bool(),
                          "Write the drawn surfaces of every frame as .vtp "
                          "(render/surface_NNNN.vtp, zlib-compressed) for "
                          "ParaView; several MB per frame for a shattered "
                          "scene.");
        prm.declare_entry(
          "Radiograph",
          "false",
          Patterns::Bool(),
          "Also a flash radiograph of every frame, as the "
          "experiments take of a debris cloud: "
          "images/radiograph_NNNN.png, the transmission "
          "exp(-k rho_A) of the areal density rho_A (kg/m^2, "
          "every node's mass projected along 'Radiograph "
          "direction', orthographic), k such that the median "
          "shadow of each frame transmits half, framed like "
          "the follow camera (95 % of the nodes); and "
          "images/radiograph_NNNN.vti, rho_A itself for ParaView.");
        prm.declare_entry(
          "Radiograph direction",
          "0, 1, 0",
          Patterns::List(Patterns::Double(), 3, 3, ","),
          "The direction the X-rays travel (need not be unit).");
        prm.declare_entry(
          "Radiograph up",
          "0, 0, 1",
          Patterns::List(Patterns::Double(), 3, 3, ","),
          "The direction that is up in the radiograph (its part "
          "across the rays).");
        prm.declare_entry(
          "Mesh export",
          "none",
          Patterns::Selection("none|ply|obj"),
          "The reconstructed surfaces of fragments and debris of "
          "every frame for Blender, Houdini and the like (needs "
          "Shapes = reconstructed): ply, binary with normals, "
          "material colour and a piece id per face "
          "(meshes/frame_NNNN.ply; scripts/blender_import.py "
          "loads the sequence), or obj with one object per piece "
          "and an .mtl (meshes/frame_NNNN.obj). Metres, z up.");
        prm.declare_entry(
          "Contact sheet times",
          "",
          Patterns::List(Patterns::Double(0), 0, 1000, ","),
          "Times [s] of the frames of a contact sheet, "
          "images/contact_sheet.png, to judge a run at a glance "
          "(the frame nearest each time, tiled row by row, each "
          "tile 1/columns of a frame); empty: none.");
        prm.declare_entry("Contact sheet columns",
                          "4",
                          Patterns::Integer(1, 16),
                          "Tiles per row of the contact sheet.");
        prm.declare_entry(
          "Comparison",
          "false",
          Patterns::Bool(),
          "Every frame as the paper's Fig. 8: the remaining mesh "
          "with the particles as spheres (top) over the "
          "reconstructed shapes (bottom), one image of twice the "
          "height (needs Shapes = reconstructed).");
        prm.declare_entry(
          "Split points",
          "damage",
          Patterns::Selection("damage|midpoint"),
          "Where a failed tetrahedron is split (paper section 4.2): "
          "damage: on an edge whose nodal damages lie on either side "
          "of 'Damage threshold', where the damage interpolated "
          "along it equals the threshold (mid-edge on the other "
          "edges; face and tetrahedron points the means of their "
          "edge points), fixed once when the element is first seen "
          "failed; midpoint: mid-edge, mid-face and mid-tetrahedron "
          "points.");
        prm.declare_entry(
          "Damage threshold",
          "0.5",
          Patterns::Double(0, 1),
          "Split points = damage: the damage the cut follows [-].");
        prm.declare_entry(
          "Virtual tetrahedra",
          "rotating",
          Patterns::Selection("rotating|translating"),
          "rotating: the pieces of a fragment turn and stretch with "
          "a base triangle on its boundary (paper eqs. 12-14); "
          "translating: they move with the mean of the fragment's "
          "vertices.  Particles' pieces translate either way.");
        prm.declare_entry(
          "Stretch limit",
          "2",
          Patterns::Double(1),
          "Shards, not needles: where an edge, face or tetrahedron "
          "is first split between owners with its vertices further "
          "apart than this times their distance in the reference "
          "mesh (the frame comes late in the failure, or the "
          "sequence starts late), its split points are placed from "
          "the reference shape (eqs. 12-14) instead of where they "
          "are, so that no piece reaches out towards owners that "
          "have flown away [-].");
        prm.declare_entry(
          "Fragment motion tolerance",
          "1e-3",
          Patterns::Double(0),
          "A fragment whose reconstructed triangles are those of "
          "the frame its surface was built in, moved rigidly to "
          "within this fraction of its size (best rigid fit), gets "
          "that cleaned surface turned and moved instead of a new "
          "clean-up; 0: every fragment is built in every frame [-].");
        prm.declare_entry(
          "Simplification",
          "edge-collapse",
          Patterns::Selection("none|edge-collapse"),
          "Clean-up of every reconstructed surface with CGAL: "
          "edge-collapse simplification (Lindstrom-Turk) down to "
          "'Simplification ratio' of its edges, or none.");
        prm.declare_entry("Simplification ratio",
                          "0.5",
                          Patterns::Double(0.01, 1),
                          "Fraction of the edges a surface keeps [-].");
        prm.declare_entry(
          "Smoothing",
          "none",
          Patterns::Selection("none|tangential|shape"),
          "Clean-up smoothing with CGAL (Polygon Mesh Processing), "
          "edges sharper than 'Feature angle' kept: tangential "
          "(relaxation within the surface, better triangles, same "
          "shape), shape (mean-curvature flow, rounds the cut "
          "surfaces) or none.");
        prm.declare_entry("Smoothing iterations",
                          "3",
                          Patterns::Integer(1, 100),
                          "Iterations of the smoothing [-].");
        prm.declare_entry("Feature angle",
                          "40",
                          Patterns::Double(0, 180),
                          "Dihedral angle above which an edge is a feature the "
                          "smoothing keeps [degrees].");
        prm.declare_entry(
          "POV-Ray interval",
          "0",
          Patterns::Integer(0),
          "Write a POV-Ray scene every this many frames (0: none) "
          "as pov/frame_NNNN.pov (camera, light, ground, the drawn "
          "surfaces as one mesh2) for ray-traced stills, as the "
          "paper's images were made: povray +W1280 +H720 +A "
          "pov/frame_0100.pov.  About 60 bytes per triangle [frames].");
      }
    } // namespace

    void
    RenderParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Render");
      declare_view_entries(prm);
      declare_output_entries(prm);
      prm.leave_subsection();
    }

    void
    RenderParameters::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Render");
      auto list = [](const std::string &s) {
        std::vector<double> v;
        for (const auto &x : Utilities::split_string_list(s, ','))
          v.push_back(Utilities::string_to_double(x));
        return v;
      };
      const auto res  = list(prm.get("Resolution"));
      width           = static_cast<unsigned int>(res[0]);
      height          = static_cast<unsigned int>(res[1]);
      supersampling   = prm.get_integer("Supersampling");
      camera          = prm.get("Camera");
      auto_camera     = camera != "fixed";
      const auto cp   = list(prm.get("Camera position")),
                 ct   = list(prm.get("Camera target"));
      camera_position = {{cp[0], cp[1], cp[2]}};
      camera_target   = {{ct[0], ct[1], ct[2]}};
      if (camera == "fixed")
        {
          double d2 = 0;
          for (unsigned int k = 0; k < 3; ++k)
            d2 += (camera_position[k] - camera_target[k]) *
                  (camera_position[k] - camera_target[k]);
          AssertThrow(
            d2 > 0,
            ExcInput("Render/Camera position is the Camera target: a camera at "
                     "the point it looks at sees no direction; accepted: a "
                     "position away from the target (or Camera = follow)"));
        }
      field_of_view = prm.get_double("Field of view");
      azimuth       = prm.get_double("Azimuth");
      elevation     = prm.get_double("Elevation");
      colour_mode   = prm.get("Colour mode");
      particles     = prm.get("Particles");
      shapes        = prm.get("Shapes");
      ground        = prm.get_bool("Ground");
      shadows       = prm.get_bool("Shadows");
      finish        = Utilities::split_string_list(prm.get("Finish"), ',');
      body_colours.clear();
      for (const auto &c :
           Utilities::split_string_list(prm.get("Body colours"), ';'))
        {
          const auto v = list(c);
          body_colours.push_back({{v[0], v[1], v[2]}});
        }
      ambient_occlusion        = prm.get_bool("Ambient occlusion");
      shadow_softness          = prm.get_double("Shadow softness");
      ambient_occlusion_radius = prm.get_double("Ambient occlusion radius");
      const std::string gh     = prm.get("Ground height");
      ground_height = gh == "auto" ? std::numeric_limits<double>::quiet_NaN() :
                                     Utilities::string_to_double(gh);
      const auto bg = list(prm.get("Background"));
      background    = {{bg[0], bg[1], bg[2]}};
      write_vtp     = prm.get_bool("Write surfaces");
      radiograph    = prm.get_bool("Radiograph");
      {
        auto vec = [&](const std::string &entry) {
          const auto l = Utilities::split_string_list(prm.get(entry), ',');
          std::array<double, 3> v{{0, 0, 0}};
          for (unsigned int d = 0; d < 3 && d < l.size(); ++d)
            v[d] = Utilities::string_to_double(l[d]);
          return v;
        };
        radiograph_direction = vec("Radiograph direction");
        radiograph_up        = vec("Radiograph up");
      }
      mesh_export = prm.get("Mesh export");
      contact_sheet_times.clear();
      for (const auto &t :
           Utilities::split_string_list(prm.get("Contact sheet times"), ','))
        {
          contact_sheet_times.push_back(Utilities::string_to_double(t));
        }
      contact_sheet_columns     = prm.get_integer("Contact sheet columns");
      comparison                = prm.get_bool("Comparison");
      render_after_run          = prm.get_bool("Render after run");
      split_points              = prm.get("Split points");
      damage_threshold          = prm.get_double("Damage threshold");
      rotate_virtual_tetrahedra = prm.get("Virtual tetrahedra") == "rotating";
      stretch_limit             = prm.get_double("Stretch limit");
      fragment_motion_tolerance = prm.get_double("Fragment motion tolerance");
      simplification            = prm.get("Simplification");
      simplification_ratio      = prm.get_double("Simplification ratio");
      smoothing                 = prm.get("Smoothing");
      smoothing_iterations      = prm.get_integer("Smoothing iterations");
      feature_angle             = prm.get_double("Feature angle");
      povray_interval           = prm.get_integer("POV-Ray interval");
      prm.leave_subsection();
    }

    std::string
    RenderParameters::to_prm() const
    {
      std::ostringstream o;
      o << std::setprecision(17);
      auto v3 = [&](const std::array<double, 3> &a) {
        std::ostringstream s;
        s << std::setprecision(17) << a[0] << ", " << a[1] << ", " << a[2];
        return s.str();
      };
      o << "# Written by shatter from the scene's subsection Render.\n"
        << "subsection Render\n"
        << "  set Resolution      = " << width << ", " << height << "\n"
        << "  set Supersampling   = " << supersampling << "\n"
        << "  set Camera          = " << camera << "\n"
        << "  set Camera position = " << v3(camera_position) << "\n"
        << "  set Camera target   = " << v3(camera_target) << "\n"
        << "  set Field of view   = " << field_of_view << "\n"
        << "  set Azimuth         = " << azimuth << "\n"
        << "  set Elevation       = " << elevation << "\n"
        << "  set Colour mode     = " << colour_mode << "\n"
        << "  set Particles       = " << particles << "\n"
        << "  set Shapes          = " << shapes << "\n"
        << "  set Ground          = " << (ground ? "true" : "false") << "\n"
        << "  set Shadows         = " << (shadows ? "true" : "false") << "\n"
        << "  set Finish          = ";
      for (std::size_t k = 0; k < finish.size(); ++k)
        o << (k ? ", " : "") << finish[k];
      o << "\n"
        << "  set Body colours    = ";
      for (std::size_t k = 0; k < body_colours.size(); ++k)
        o << (k ? "; " : "") << v3(body_colours[k]);
      o << "\n"
        << "  set Ambient occlusion = "
        << (ambient_occlusion ? "true" : "false") << "\n"
        << "  set Shadow softness = " << shadow_softness << "\n"
        << "  set Ambient occlusion radius = " << ambient_occlusion_radius
        << "\n"
        << "  set Ground height   = ";
      if (std::isnan(ground_height))
        o << "auto";
      else
        o << ground_height;
      o << "\n"
        << "  set Background      = " << v3(background) << "\n"
        << "  set Render after run = " << (render_after_run ? "true" : "false")
        << "\n"
        << "  set Write surfaces  = " << (write_vtp ? "true" : "false") << "\n"
        << "  set Radiograph      = " << (radiograph ? "true" : "false") << "\n"
        << "  set Radiograph direction = " << v3(radiograph_direction) << "\n"
        << "  set Radiograph up   = " << v3(radiograph_up) << "\n"
        << "  set Mesh export     = " << mesh_export << "\n"
        << "  set Contact sheet times = ";
      for (std::size_t k = 0; k < contact_sheet_times.size(); ++k)
        o << (k ? ", " : "") << contact_sheet_times[k];
      o << "\n"
        << "  set Contact sheet columns = " << contact_sheet_columns << "\n"
        << "  set Comparison      = " << (comparison ? "true" : "false") << "\n"
        << "  set Split points    = " << split_points << "\n"
        << "  set Damage threshold = " << damage_threshold << "\n"
        << "  set Virtual tetrahedra = "
        << (rotate_virtual_tetrahedra ? "rotating" : "translating") << "\n"
        << "  set Stretch limit   = " << stretch_limit << "\n"
        << "  set Fragment motion tolerance = " << fragment_motion_tolerance
        << "\n"
        << "  set Simplification  = " << simplification << "\n"
        << "  set Simplification ratio = " << simplification_ratio << "\n"
        << "  set Smoothing       = " << smoothing << "\n"
        << "  set Smoothing iterations = " << smoothing_iterations << "\n"
        << "  set Feature angle   = " << feature_angle << "\n"
        << "  set POV-Ray interval = " << povray_interval << "\n"
        << "end\n";
      return o.str();
    }
  } // namespace Render
} // namespace shatter
