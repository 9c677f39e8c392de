/**
 * @file
 * Subsection "Render": what shatter-render draws (camera, light, ground,
 * colours, resolution).  Declared by the simulator too, so that a scene
 * carries its render settings; the simulator writes them to
 * OUTPUT_DIR/render/render.prm for the renderer.
 */
#ifndef shatter_output_render_parameters_h
#define shatter_output_render_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace shatter
{
  namespace Render
  {

    /** Subsection "Render" of a scene (or of OUTPUT_DIR/render/render.prm). */
    struct RenderParameters
    {
      unsigned int width = 1280, height = 720;
      /** Supersampling factor per axis (anti-aliasing). */
      unsigned int supersampling = 2;
      /** auto: frame the first frame's bounding box from azimuth/elevation. */
      /** follow, auto or fixed (the entry Camera). */
      std::string           camera      = "follow";
      bool                  auto_camera = true;
      std::array<double, 3> camera_position{{1, -1, 1}},
        camera_target{{0, 0, 0}};
      double field_of_view = 35;            ///< vertical [degrees]
      double azimuth = -60, elevation = 25; ///< [degrees]
      /** material: a colour per body; damage: nodal damage through a colour
       * map. */
      std::string colour_mode = "material";
      /** spheres: particles as spheres of their radius; none: not drawn. */
      std::string particles = "spheres";
      /** reconstructed: fragment and particle shapes by tetrahedral
       *  splitting (paper section 4); mesh: the remaining elements'
       *  surface with the particles as 'Particles' says. */
      std::string shapes = "reconstructed";
      bool        ground = true, shadows = true;
      /** Surface finish per body (glazed, stone or matte); the last value
       *  applies to the bodies after it. */
      std::vector<std::string> finish{"glazed"};
      /** Colour per body (RGB in 0..1; the last for the rest); empty: the
       *  palette. */
      std::vector<std::array<double, 3>> body_colours;
      /** Screen-space ambient occlusion. */
      bool ambient_occlusion = true;
      /** Its reach as a fraction of the framed radius [-]. */
      double ambient_occlusion_radius = 0.05;
      /** Penumbra width as a fraction of the framed radius [-]. */
      double shadow_softness = 0.02;
      /** Ground height [m]; nan: the lowest point of the first frame. */
      double ground_height = std::numeric_limits<double>::quiet_NaN();
      std::array<double, 3> background{{0.16, 0.18, 0.22}};
      bool                  write_vtp = false;
      /** Radiograph: also images/radiograph_NNNN.png (and .vti) of the
       *  areal density seen along radiograph_direction, with
       *  radiograph_up pointing up in the image. */
      bool                  radiograph = false;
      std::array<double, 3> radiograph_direction{{0, 1, 0}},
        radiograph_up{{0, 0, 1}};
      /** Fragment and debris surfaces for DCC tools, every frame: none,
       *  ply or obj (OUTPUT_DIR/meshes/frame_NNNN.ply|.obj). */
      std::string mesh_export = "none";
      /** A contact sheet (images/contact_sheet.png): the frames nearest
       *  these times [s], tiled row by row; empty: none. */
      std::vector<double> contact_sheet_times;
      /** Each frame as the paper's Fig. 8: the mesh with the particles as
       *  spheres over the reconstructed shapes (twice the height). */
      bool comparison = false;
      /** Tiles per row of the contact sheet (each 1/columns of a frame). */
      unsigned int contact_sheet_columns = 4;

      /** Split points: damage (from the nodal damage against
       *  damage_threshold, paper section 4.2) or midpoint. */
      std::string split_points     = "damage";
      double      damage_threshold = 0.5;
      /** Virtual tetrahedra of fragments rotate with a base triangle
       *  (paper eqs. 12-14); false: they translate. */
      bool rotate_virtual_tetrahedra = true;
      /** Entities first split with their vertices further apart than this
       *  times the reference distance get points from the reference shape
       *  (render/reconstruction.h) [-]. */
      double stretch_limit = 2.0;
      /** Fragments moved rigidly to within this fraction of their size
       *  reuse their cleaned surface (render/cleanup.h); 0: off [-]. */
      double fragment_motion_tolerance = 1e-3;
      /** Clean-up with CGAL: none or edge-collapse simplification to a
       *  fraction of the edges; none, tangential or shape smoothing with
       *  the edges sharper than feature_angle kept. */
      std::string  simplification       = "edge-collapse";
      double       simplification_ratio = 0.5;
      std::string  smoothing            = "none";
      unsigned int smoothing_iterations = 3;
      double       feature_angle        = 40; ///< [degrees]
      /** A POV-Ray scene every this many frames (OUTPUT_DIR/pov/
       *  frame_NNNN.pov); 0: none. */
      unsigned int povray_interval = 0;

      /** Run shatter-render on the output directory after the run. */
      bool render_after_run = false;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
      /** The values as a parameter file (subsection Render), for the
       *  renderer: OUTPUT_DIR/render/render.prm. */
      std::string
      to_prm() const;
    };

  } // namespace Render
} // namespace shatter

#endif
