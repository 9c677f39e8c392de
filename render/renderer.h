/**
 * @file
 * shatter-render: images of a run from its render state files alone
 * (paper section 4: the visualisation stage is separate from the
 * simulation).  Off-screen OpenGL through OSMesa (no display), PNG through
 * VTK, fragment surfaces as .vtp for ParaView.
 */
#ifndef shatter_render_renderer_h
#define shatter_render_renderer_h

#include <deal.II/base/parameter_handler.h>

#include <shatter/output/render_parameters.h>
#include <shatter/output/state_file.h>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "render_mesh.h"

namespace shatter
{
  namespace Render
  {

    /** Triangles of one frame, with per-vertex normals and colours. */
    struct TriangleSoup
    {
      std::vector<float> position, normal, colour;
      /** The body of each triangle (its finish; may be empty: body 0). */
      std::vector<unsigned int> body;
      std::size_t
      n_triangles() const
      {
        return position.size() / 9;
      }
    };

    /**
     * The boundary surface of the unfailed elements of a frame, oriented
     * outwards, flat-shaded, coloured by body or damage.
     */
    TriangleSoup
    boundary_surface(const RenderMesh        &mesh,
                     const Output::StateFile &state,
                     const RenderParameters  &params);

    /** An RGB image, rows bottom-up. */
    struct Image
    {
      unsigned int               width = 0, height = 0;
      std::vector<unsigned char> rgb;
    };

    /** Where the camera is for one frame. */
    struct CameraPose
    {
      std::array<double, 3> eye{{0, 0, 0}}, target{{0, 0, 0}};
      /** Radius of the ball framed around @p target [m]. */
      double radius = 1;
      /** Near clipping distance [m] (0: the renderer's own). */
      double near = 0;
    };

    /**
     * The robust extent of a frame's nodes @p x (x, y, z per node): the
     * centre is the per-axis median and the radius the distance from it
     * within which a fraction @p keep of the nodes lie (outliers -- the
     * fastest debris -- left out).
     */
    std::pair<std::array<double, 3>, double>
    robust_extent(const std::vector<double> &x, const double keep = 0.95);

    /**
     * Camera = follow: one pose per frame from the frames' robust extents
     * (@p centres, @p radii; robust_extent()), looking from @p azimuth and
     * @p elevation [degrees] with the vertical field of view @p fov
     * [degrees].  The extents are smoothed over a window of about a tenth
     * of the sequence so that the camera moves and zooms smoothly: the
     * radius is the window's largest, then averaged, and grown by the
     * shift of the smoothed centre, so that each frame's ball stays inside
     * the smoothed one.  The near plane sits halfway between the eye and
     * the framed ball: a stray piece flying at the camera is clipped
     * rather than filling the picture.
     */
    std::vector<CameraPose>
    follow_camera(const std::vector<std::array<double, 3>> &centres,
                  const std::vector<double>                &radii,
                  const double                              azimuth,
                  const double                              elevation,
                  const double                              fov);

    /**
     * Read the Render settings of @p file into @p prm (declared with
     * RenderParameters): the file may be a whole scene, whose other
     * subsections are left out (their lines blanked, so that the line
     * numbers stay); within subsection Render an unknown entry is an
     * error naming the file and line, as in a scene.
     */
    void
    parse_render_file(const std::string &file, dealii::ParameterHandler &prm);

    /** A flash radiograph: the areal density of a frame on a grid. */
    struct Radiograph
    {
      unsigned int width = 0, height = 0;
      /** Pixel size [m] and the world position of pixel (0, 0)'s centre. */
      double                pixel = 0;
      std::array<double, 3> origin{{0, 0, 0}}, right{{1, 0, 0}}, up{{0, 0, 1}};
      /** Areal density per pixel, row by row from the bottom [kg/m^2]. */
      std::vector<double> density;
    };

    /**
     * The areal density of the point masses @p mass at @p x (x, y, z per
     * point) seen along @p direction with @p up up, orthographic, on a
     * @p width x @p height grid of pixels of size 2 @p radius / height
     * centred on @p centre: each mass is spread over a square of its
     * @p size [m] (at least a pixel) around its projection, shared by
     * overlap (the total is exact), then a 3 x 3 binomial blur.
     */
    Radiograph
    radiograph(const std::vector<double>   &x,
               const std::vector<double>   &mass,
               const std::vector<double>   &size,
               const std::array<double, 3> &direction,
               const std::array<double, 3> &up,
               const std::array<double, 3> &centre,
               const double                 radius,
               const unsigned int           width,
               const unsigned int           height);

    /** The transmission exp(-k rho_A) of @p r as a grey image. */
    Image
    radiograph_image(const Radiograph &r, const double k);

    class Renderer
    {
    public:
      explicit Renderer(const RenderParameters &params);
      ~Renderer();

      /** Fix the camera (auto: from the bounding box of @p x) and the
       *  ground height (from the lowest point of @p x). */
      void
      frame_camera(const std::vector<double> &x);

      /** Put the camera at @p pose (Camera = follow, frame by frame). */
      void
      set_camera(const CameraPose &pose);

      /** Render the surface and the particles (positions, radii, colours
       *  and bodies, for their finish; no bodies: body 0). */
      Image
      render(const TriangleSoup              &surface,
             const std::vector<double>       &particle_x,
             const std::vector<double>       &particle_r,
             const std::vector<float>        &particle_colour,
             const std::vector<unsigned int> &particle_body = {});

      static void
      write_png(const Image &image, const std::string &file);

      /**
       * The same scene as a POV-Ray scene file (the camera, light, ground
       * and background of render(); the surface as one mesh2 with welded
       * vertices and a texture per colour; particles as spheres), for
       * ray-traced stills.
       */
      void
      write_povray(const TriangleSoup        &surface,
                   const std::vector<double> &particle_x,
                   const std::vector<double> &particle_r,
                   const std::vector<float>  &particle_colour,
                   const std::string         &file) const;

    private:
      /** render(): the viewport, the projection, the view and the lights;
       *  returns the near and far planes and the eye's distance [m]. */
      std::array<double, 3>
      set_view_and_lights(const unsigned int W, const unsigned int H);
      /** render(): the tiled ground, marked in the stencil, and with
       *  shadows the key light's projection of @p draw_scene into it (read
       *  back: 2 where a shadow falls on the ground). */
      std::vector<unsigned char>
      draw_ground(const unsigned int                     W,
                  const unsigned int                     H,
                  const std::function<void(const bool)> &draw_scene);
      /** render(): the shadows of @p shadow_mask, blurred for the
       *  penumbra, on the ground's pixels. */
      void
      apply_shadows(const std::vector<unsigned char> &shadow_mask,
                    const unsigned int                W,
                    const unsigned int                H,
                    const double                      dist);
      /** render(): the supersampled buffer to the image: depth, ambient
       *  occlusion, box filter and tone curve. */
      Image
      resolve(const unsigned int W,
              const unsigned int H,
              const double       zn,
              const double       zf);

      RenderParameters           params;
      void                      *context = nullptr;
      std::vector<unsigned char> buffer;
      std::array<double, 3>      eye, target, up{{0, 0, 1}};
      double ground_z = 0, scene_radius = 1, near_distance = 0;
      /** The floor's tiles [m]: the power of ten nearest half the first
       *  framed radius. */
      double tile_size = 0;
      /** Index of each body's finish (Render/Finish). */
      std::vector<unsigned int> body_finish;
    };

    /** @p image reduced by an integer @p factor (box filter). */
    Image
    downscale(const Image &image, const unsigned int factor);

    /** Write @p surface as VTK PolyData (.vtp). */
    void
    write_vtp(const TriangleSoup &surface, const std::string &file);

    /** Render every state file of OUTPUT_DIR/render into OUTPUT_DIR/images. */
    void
    render_run(const std::string &output_dir, const RenderParameters &params);
  } // namespace Render
} // namespace shatter

#endif
