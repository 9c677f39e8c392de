#include "renderer.h"

#include <deal.II/base/parallel.h>

#include <shatter/base/parameters.h>
#include <shatter/output/json.h>
#include <shatter/output/manifest.h>
#include <shatter/output/state_file.h>
#include <shatter/state/tetrahedron.h>

#include "cleanup.h"
#include "reconstruction.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "mesh_export.h"

using namespace dealii;

namespace shatter
{
  namespace Render
  {
    namespace
    {
      /** Towards the key light (world coordinates). */
      constexpr float light_direction[3] = {-0.4f, -0.3f, 1.0f};

      using State::face_vertices; // (shatter/state/tetrahedron.h)

      /** Render/Body colours, set by the Renderer (empty: the palette). */
      std::vector<std::array<double, 3>> custom_colours;

      /** Body colours: Render/Body colours, else a palette (porcelain
       *  white, a blue grey, copper, green, mauve, grey). */
      std::array<float, 3>
      body_colour(const unsigned int b)
      {
        if (!custom_colours.empty())
          {
            const auto &c =
              custom_colours[std::min<std::size_t>(b,
                                                   custom_colours.size() - 1)];
            return {{float(c[0]), float(c[1]), float(c[2])}};
          }
        static const float palette[6][3] = {{0.93f, 0.91f, 0.86f},
                                            {0.62f, 0.66f, 0.74f},
                                            {0.80f, 0.55f, 0.35f},
                                            {0.45f, 0.70f, 0.50f},
                                            {0.75f, 0.45f, 0.60f},
                                            {0.55f, 0.55f, 0.55f}};
        const float       *c             = palette[b % 6];
        return {{c[0], c[1], c[2]}};
      }

      /** A 1D colour map of damage (the paper's Fig. 3): blue - cyan -
       *  green - yellow - red. */
      std::array<float, 3>
      damage_colour(double d)
      {
        d                          = std::clamp(d, 0., 1.);
        static const float k[5][3] = {{0.23f, 0.30f, 0.75f},
                                      {0.25f, 0.70f, 0.85f},
                                      {0.35f, 0.80f, 0.35f},
                                      {0.95f, 0.85f, 0.25f},
                                      {0.85f, 0.15f, 0.12f}};
        const double       s       = d * 4;
        const unsigned     i       = std::min(3u, static_cast<unsigned>(s));
        const float        w       = static_cast<float>(s - i);
        return {{(1 - w) * k[i][0] + w * k[i + 1][0],
                 (1 - w) * k[i][1] + w * k[i + 1][1],
                 (1 - w) * k[i][2] + w * k[i + 1][2]}};
      }

      std::array<double, 3>
      sub(const std::array<double, 3> &a, const std::array<double, 3> &b)
      {
        return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
      }
      std::array<double, 3>
      cross(const std::array<double, 3> &a, const std::array<double, 3> &b)
      {
        return {{a[1] * b[2] - a[2] * b[1],
                 a[2] * b[0] - a[0] * b[2],
                 a[0] * b[1] - a[1] * b[0]}};
      }
      std::array<double, 3>
      normalise(std::array<double, 3> a)
      {
        const double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        if (l > 0)
          for (auto &c : a)
            c /= l;
        return a;
      }

      /** Unit icosphere (one subdivision, 80 triangles) as a soup. */
      std::vector<float>
      icosphere()
      {
        const double                       t = (1 + std::sqrt(5.)) / 2;
        std::vector<std::array<double, 3>> v = {{{-1, t, 0}},
                                                {{1, t, 0}},
                                                {{-1, -t, 0}},
                                                {{1, -t, 0}},
                                                {{0, -1, t}},
                                                {{0, 1, t}},
                                                {{0, -1, -t}},
                                                {{0, 1, -t}},
                                                {{t, 0, -1}},
                                                {{t, 0, 1}},
                                                {{-t, 0, -1}},
                                                {{-t, 0, 1}}};
        const unsigned int f[20][3] = {{0, 11, 5}, {0, 5, 1},   {0, 1, 7},
                                       {0, 7, 10}, {0, 10, 11}, {1, 5, 9},
                                       {5, 11, 4}, {11, 10, 2}, {10, 7, 6},
                                       {7, 1, 8},  {3, 9, 4},   {3, 4, 2},
                                       {3, 2, 6},  {3, 6, 8},   {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11},  {6, 2, 10},
                                       {8, 6, 7},  {9, 8, 1}};
        std::vector<float> out;
        auto               push = [&](const std::array<double, 3> &p) {
          const auto n = normalise(p);
          for (const double c : n)
            out.push_back(static_cast<float>(c));
        };
        for (const auto &tri : f)
          {
            const auto a = normalise(v[tri[0]]), b = normalise(v[tri[1]]),
                       c = normalise(v[tri[2]]);
            auto mid     = [](const std::array<double, 3> &p,
                          const std::array<double, 3> &q) {
              return normalise({{p[0] + q[0], p[1] + q[1], p[2] + q[2]}});
            };
            const auto ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
            for (const auto &s :
                 {std::array<std::array<double, 3>, 3>{{a, ab, ca}},
                  std::array<std::array<double, 3>, 3>{{ab, b, bc}},
                  std::array<std::array<double, 3>, 3>{{ca, bc, c}},
                  std::array<std::array<double, 3>, 3>{{ab, bc, ca}}})
              for (const auto &p : s)
                push(p);
          }
        return out;
      }

      /** Column-major lookAt and perspective matrices (no GLU). */
      void
      look_at(const std::array<double, 3> &eye,
              const std::array<double, 3> &target,
              const std::array<double, 3> &up,
              double                       m[16])
      {
        const auto   f     = normalise(sub(target, eye));
        const auto   s     = normalise(cross(f, up));
        const auto   u     = cross(s, f);
        const double r[16] = {s[0],
                              u[0],
                              -f[0],
                              0,
                              s[1],
                              u[1],
                              -f[1],
                              0,
                              s[2],
                              u[2],
                              -f[2],
                              0,
                              0,
                              0,
                              0,
                              1};
        for (unsigned int i = 0; i < 16; ++i)
          m[i] = r[i];
        m[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
        m[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
        m[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
      }
      /** Towards the sky fill light (world coordinates). */
      constexpr float fill_direction[3] = {0.55f, 0.65f, 0.55f};

      /** The frame buffer holds 1/headroom of the radiance (no clipping
       *  in GL's fixed-point colours below headroom x white). */
      constexpr double headroom = 2.;

      /** The tone curve: radiance (1 = a white face lit head-on by the key
       *  light) to display value; 0.86 at 1, 0.98 at the headroom, never 1. */
      double
      tone(const double v)
      {
        return 1 - std::exp(-2.0 * v);
      }
      double
      inverse_tone(const double y)
      {
        return -std::log(1 - std::min(y, 0.95)) / 2.0;
      }

      /** How much of the light a full shadow takes from the ground [-]. */
      constexpr float shadow_darkness = 0.5f;

      /** A surface finish: specular reflectance [-] and Blinn-Phong
       *  exponent (from the roughness r: 2 / r^2 - 2). */
      struct Finish
      {
        float specular, shininess;
      };
      constexpr std::array<const char *, 3> finish_names = {
        {"glazed", "stone", "matte"}};
      /** glazed: specular 0.55, roughness 0.15; stone: 0.07, 0.45; matte: 0. */
      const std::array<Finish, 3> finishes = {{{0.55f, 2 / (0.15f * 0.15f) - 2},
                                               {0.07f, 2 / (0.45f * 0.45f) - 2},
                                               {0.f, 1.f}}};

      /** In-place box blur of radius @p r of a W x H image (rows), edges
       *  clamped: a running sum per row, then per column. */
      void
      box_blur(std::vector<float> &m,
               const unsigned int  W,
               const unsigned int  H,
               const int           r)
      {
        // Rows (then columns) are independent: each thread its own line.
        auto blur = [&](std::vector<float> &line,
                        const std::size_t   start,
                        const std::size_t   stride,
                        const unsigned int  n) {
          for (unsigned int k = 0; k < n; ++k)
            line[k] = m[start + k * stride];
          double sum = 0;
          for (int k = -r; k <= r; ++k)
            sum += line[std::clamp(k, 0, int(n) - 1)];
          for (unsigned int k = 0; k < n; ++k)
            {
              m[start + k * stride] = static_cast<float>(sum / (2 * r + 1));
              sum += line[std::min<int>(k + r + 1, n - 1)] -
                     line[std::max<int>(int(k) - r, 0)];
            }
        };
        parallel::apply_to_subranges(
          0u,
          H,
          [&](const unsigned int j_begin, const unsigned int j_end) {
            std::vector<float> line(W);
            for (unsigned int j = j_begin; j < j_end; ++j)
              blur(line, std::size_t(j) * W, 1, W);
          },
          16);
        parallel::apply_to_subranges(
          0u,
          W,
          [&](const unsigned int i_begin, const unsigned int i_end) {
            std::vector<float> line(H);
            for (unsigned int i = i_begin; i < i_end; ++i)
              blur(line, i, W, H);
          },
          16);
      }

      /**
       * Screen-space ambient occlusion from the linear depth @p z (inf:
       * background) of a w x h image with vertical field of view @p fov
       * [degrees]: per pixel, 12 samples on a spiral in the disc that a
       * ball of @p radius [m] covers on the screen; a sample occludes by
       * the sine of its elevation above the pixel's tangent plane (normal
       * from the depth), fading with its distance to zero at @p radius
       * (the estimator of McGuire et al., "The Alchemy screen-space
       * ambient obscurance algorithm", HPG 2011); then a depth-aware 5 x 5
       * blur.  1: open sky, smaller: occluded.
       */
      std::vector<float>
      ambient_occlusion(const std::vector<float> &z,
                        const unsigned int        w,
                        const unsigned int        h,
                        const double              fov,
                        const double              radius)
      {
        std::vector<float> ao(z.size(), 1.f);
        if (!(radius > 0) || w < 3 || h < 3)
          return ao;
        const double ty = std::tan(0.5 * fov * M_PI / 180), tx = ty * w / h;
        const double focal = 0.5 * h / ty, r2 = radius * radius;
        auto         pos = [&](const int i, const int j, const double zz) {
          return std::array<double, 3>{{(2 * (i + 0.5) / w - 1) * tx * zz,
                                        (2 * (j + 0.5) / h - 1) * ty * zz,
                                        zz}};
        };
        constexpr int n_samples = 12;
        // The spiral's directions per pixel rotation (16) and sample: the
        // same angles as computed in the loop, once per image.
        std::array<std::array<std::array<double, 2>, n_samples>, 16> spiral;
        for (unsigned int p = 0; p < 16; ++p)
          for (int k = 0; k < n_samples; ++k)
            {
              const double ang = p * (2 * M_PI / 16) + 2.399963 * k;
              spiral[p][k]     = {{std::cos(ang), std::sin(ang)}};
            }
        std::vector<float> raw(z.size(), 1.f);
        parallel::apply_to_subranges(
          0u,
          h,
          [&](const unsigned int j_begin, const unsigned int j_end) {
            for (unsigned int j = j_begin; j < j_end; ++j)
              for (unsigned int i = 0; i < w; ++i)
                {
                  const std::size_t q  = std::size_t(j) * w + i;
                  const double      zq = z[q];
                  if (!std::isfinite(zq))
                    continue;
                  const double r_px = std::min(64., radius * focal / zq);
                  if (r_px < 1.5)
                    continue;
                  const auto P = pos(i, j, zq);
                  // Tangents towards the neighbour with the smaller depth jump.
                  auto tangent = [&](const int di, const int dj) {
                    const int i1 = int(i) + di, j1 = int(j) + dj,
                              i0 = int(i) - di, j0 = int(j) - dj;
                    const bool a = i1 >= 0 && i1 < int(w) && j1 >= 0 &&
                                   j1 < int(h) &&
                                   std::isfinite(z[std::size_t(j1) * w + i1]);
                    const bool b = i0 >= 0 && i0 < int(w) && j0 >= 0 &&
                                   j0 < int(h) &&
                                   std::isfinite(z[std::size_t(j0) * w + i0]);
                    if (!a && !b)
                      return std::array<double, 3>{{0, 0, 0}};
                    const double za = a ? z[std::size_t(j1) * w + i1] : 0,
                                 zb = b ? z[std::size_t(j0) * w + i0] : 0;
                    if (a && (!b || std::abs(za - zq) <= std::abs(zb - zq)))
                      return sub(pos(i1, j1, za), P);
                    return sub(P, pos(i0, j0, zb));
                  };
                  auto n = normalise(cross(tangent(1, 0), tangent(0, 1)));
                  if (n[0] == 0 && n[1] == 0 && n[2] == 0)
                    continue;
                  if (n[0] * P[0] + n[1] * P[1] + n[2] * P[2] > 0)
                    n = {{-n[0], -n[1], -n[2]}};
                  // A rotation per pixel of a 4 x 4 pattern (the blur removes
                  // it).
                  const auto &dirs = spiral[(i & 3) * 4 + (j & 3)];
                  double      sum  = 0;
                  for (int k = 0; k < n_samples; ++k)
                    {
                      const double a  = (k + 0.5) / n_samples;
                      const int    si = int(i) +
                                     int(std::lround(a * r_px * dirs[k][0])),
                                sj = int(j) +
                                     int(std::lround(a * r_px * dirs[k][1]));
                      if (si < 0 || si >= int(w) || sj < 0 || sj >= int(h))
                        continue;
                      const double zs = z[std::size_t(sj) * w + si];
                      if (!std::isfinite(zs))
                        continue;
                      const auto   v  = sub(pos(si, sj, zs), P);
                      const double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                      if (vv >= r2 || vv <= 0)
                        continue;
                      const double s =
                        (v[0] * n[0] + v[1] * n[1] + v[2] * n[2]) /
                        std::sqrt(vv);
                      sum += std::max(0., s - 0.1) * (1 - vv / r2);
                    }
                  raw[q] =
                    static_cast<float>(std::max(0., 1 - 3 * sum / n_samples));
                }
          },
          8);
        parallel::apply_to_subranges(
          0u,
          h,
          [&](const unsigned int j_begin, const unsigned int j_end) {
            for (unsigned int j = j_begin; j < j_end; ++j)
              for (unsigned int i = 0; i < w; ++i)
                {
                  const std::size_t q = std::size_t(j) * w + i;
                  if (!std::isfinite(z[q]))
                    continue;
                  double sum = 0, weight = 0;
                  for (int dj = -2; dj <= 2; ++dj)
                    for (int di = -2; di <= 2; ++di)
                      {
                        const int si = int(i) + di, sj = int(j) + dj;
                        if (si < 0 || si >= int(w) || sj < 0 || sj >= int(h))
                          continue;
                        const std::size_t s = std::size_t(sj) * w + si;
                        if (std::isfinite(z[s]) &&
                            std::abs(z[s] - z[q]) < 0.5 * radius)
                          {
                            sum += raw[s];
                            weight += 1;
                          }
                      }
                  ao[q] = static_cast<float>(sum / weight);
                }
          },
          8);
        return ao;
      }
    } // namespace

    TriangleSoup
    boundary_surface(const RenderMesh        &mesh,
                     const Output::StateFile &state,
                     const RenderParameters  &params)
    {
      custom_colours     = params.body_colours;
      const auto &x      = state.f64("x");
      const auto &failed = state.u8("failed");
      const auto &damage = state.f64("damage");
      if (x.size() != mesh.x0.size() || failed.size() != mesh.tets.size())
        throw std::runtime_error("a state file does not match the mesh (" +
                                 std::to_string(x.size() / 3) + " nodes, " +
                                 std::to_string(failed.size()) + " elements)");
      const bool by_damage = params.colour_mode == "damage";
      // The boundary triangles (outwards) and their area-weighted normals.
      struct Face
      {
        std::array<unsigned int, 3> v;
        std::array<double, 3>       n; ///< area-weighted
        unsigned int                element;
      };
      std::vector<Face> faces;
      for (unsigned e = 0; e < mesh.tets.size(); ++e)
        {
          if (failed[e])
            continue;
          for (unsigned f = 0; f < 4; ++f)
            {
              const int nb = mesh.neighbour[4 * e + f];
              if (nb >= 0 && !failed[nb])
                continue;
              Face fc;
              fc.v       = {{mesh.tets[e][face_vertices[f][0]],
                             mesh.tets[e][face_vertices[f][1]],
                             mesh.tets[e][face_vertices[f][2]]}};
              fc.element = e;
              // The simulator's elements are positively oriented (it checks
              // them at the start and stops or erodes an inverted one), so
              // these faces point outwards -- a test against the opposite
              // vertex is ambiguous for the flat slivers on a surface.
              std::array<std::array<double, 3>, 3> p;
              for (unsigned a = 0; a < 3; ++a)
                p[a] = {
                  {x[3 * fc.v[a]], x[3 * fc.v[a] + 1], x[3 * fc.v[a] + 2]}};
              fc.n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
              faces.push_back(fc);
            }
        }
      // Vertex normals with a crease angle of 50 degrees: smooth across
      // the gently curved surface, sharp at crack edges and corners (and
      // no lighting speckle from the nearly coplanar faces of surface
      // slivers).
      const unsigned int        n_nodes = x.size() / 3;
      std::vector<unsigned int> offset(n_nodes + 1, 0), incident;
      for (const auto &fc : faces)
        for (const auto v : fc.v)
          ++offset[v + 1];
      for (unsigned int i = 0; i < n_nodes; ++i)
        offset[i + 1] += offset[i];
      incident.resize(offset[n_nodes]);
      {
        std::vector<unsigned int> pos(offset.begin(), offset.end() - 1);
        for (unsigned int q = 0; q < faces.size(); ++q)
          for (const auto v : faces[q].v)
            incident[pos[v]++] = q;
      }
      const double cos_crease = std::cos(50 * M_PI / 180);
      TriangleSoup s;
      s.position.reserve(9 * faces.size());
      s.normal.reserve(9 * faces.size());
      s.colour.reserve(9 * faces.size());
      for (const auto &fc : faces)
        {
          s.body.push_back(mesh.element_body[fc.element]);
          const auto nf = normalise(fc.n);
          for (unsigned a = 0; a < 3; ++a)
            {
              const unsigned int    v = fc.v[a];
              std::array<double, 3> n{{0, 0, 0}};
              for (unsigned int q = offset[v]; q < offset[v + 1]; ++q)
                {
                  const auto &g  = faces[incident[q]].n;
                  const auto  ng = normalise(g);
                  if (ng[0] * nf[0] + ng[1] * nf[1] + ng[2] * nf[2] >=
                      cos_crease)
                    for (unsigned k = 0; k < 3; ++k)
                      n[k] += g[k];
                }
              n            = normalise(n);
              const auto c = by_damage ?
                               damage_colour(damage[v]) :
                               body_colour(mesh.element_body[fc.element]);
              for (unsigned k = 0; k < 3; ++k)
                {
                  s.position.push_back(static_cast<float>(x[3 * v + k]));
                  s.normal.push_back(static_cast<float>(n[k]));
                  s.colour.push_back(c[k]);
                }
            }
        }
      return s;
    }

    Renderer::Renderer(const RenderParameters &p)
      : params(p)
    {
      const unsigned int W = params.width * params.supersampling,
                         H = params.height * params.supersampling;
      OSMesaContext ctx =
        OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
      if (!ctx)
        throw std::runtime_error("OSMesa: cannot create an off-screen context");
      context = ctx;
      buffer.resize(std::size_t(W) * H * 4);
      if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, W, H))
        throw std::runtime_error("OSMesa: cannot make the context current");
      custom_colours = params.body_colours;
      for (const auto &f : params.finish)
        {
          unsigned int k = 0;
          while (k < finish_names.size() && f != finish_names[k])
            ++k;
          if (k == finish_names.size())
            throw std::runtime_error(
              "Render/Finish: '" + f +
              "' is not a finish; accepted: glazed, stone, matte");
          body_finish.push_back(k);
        }
    }

    Renderer::~Renderer()
    {
      if (context)
        OSMesaDestroyContext(static_cast<OSMesaContext>(context));
    }

    void
    Renderer::frame_camera(const std::vector<double> &x)
    {
      std::array<double, 3> lo{{1e300, 1e300, 1e300}},
        hi{{-1e300, -1e300, -1e300}};
      for (std::size_t i = 0; i + 2 < x.size(); i += 3)
        for (unsigned d = 0; d < 3; ++d)
          {
            lo[d] = std::min(lo[d], x[i + d]);
            hi[d] = std::max(hi[d], x[i + d]);
          }
      ground_z =
        std::isnan(params.ground_height) ? lo[2] : params.ground_height;
      const std::array<double, 3> c = {
        {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])}};
      scene_radius = 0.5 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
                                     (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
      tile_size =
        std::pow(10.,
                 std::round(std::log10(0.5 * std::max(scene_radius, 1e-12))));
      if (params.auto_camera)
        {
          const double a    = params.azimuth * M_PI / 180,
                       e    = params.elevation * M_PI / 180;
          const double half = 0.5 * params.field_of_view * M_PI / 180;
          const double dist = 1.15 * scene_radius / std::sin(half);
          target            = c;
          eye               = {{c[0] + dist * std::cos(e) * std::cos(a),
                                c[1] + dist * std::cos(e) * std::sin(a),
                                c[2] + dist * std::sin(e)}};
        }
      else
        {
          eye    = params.camera_position;
          target = params.camera_target;
        }
    }

    void
    Renderer::set_camera(const CameraPose &pose)
    {
      eye           = pose.eye;
      target        = pose.target;
      scene_radius  = pose.radius;
      near_distance = pose.near;
    }

    std::pair<std::array<double, 3>, double>
    robust_extent(const std::vector<double> &x, const double keep)
    {
      const std::size_t n = x.size() / 3;
      if (n == 0)
        return {{{0, 0, 0}}, 1.};
      std::array<double, 3> c{{0, 0, 0}};
      std::vector<double>   v(n);
      for (unsigned int d = 0; d < 3; ++d)
        {
          for (std::size_t i = 0; i < n; ++i)
            v[i] = x[3 * i + d];
          std::nth_element(v.begin(), v.begin() + n / 2, v.end());
          c[d] = v[n / 2];
        }
      for (std::size_t i = 0; i < n; ++i)
        v[i] = std::sqrt((x[3 * i] - c[0]) * (x[3 * i] - c[0]) +
                         (x[3 * i + 1] - c[1]) * (x[3 * i + 1] - c[1]) +
                         (x[3 * i + 2] - c[2]) * (x[3 * i + 2] - c[2]));
      const std::size_t k =
        std::min(n - 1,
                 static_cast<std::size_t>(std::ceil(keep * n)) -
                   (keep * n >= 1 ? 1 : 0));
      std::nth_element(v.begin(), v.begin() + k, v.end());
      return {c, std::max(v[k], 1e-9)};
    }

    void
    parse_render_file(const std::string &file, dealii::ParameterHandler &prm)
    {
      // The simulator's reader: a wrong entry names the file, the line
      // and the accepted values, without deal.II's stack trace.  The
      // file may be a whole scene: its other subsections are blanked
      // (the lines kept, so that the line numbers stay), and within
      // subsection Render an unknown entry is an error, as in a scene.
      std::ifstream      in(file);
      std::ostringstream kept;
      std::string        line;
      int                depth  = 0;
      bool               render = false;
      while (std::getline(in, line))
        {
          std::istringstream words(line);
          std::string        first, second;
          words >> first;
          std::getline(words >> std::ws, second);
          bool keep = render;
          if (first == "subsection")
            {
              if (depth == 0)
                render = dealii::Utilities::trim(
                           second.substr(0, second.find('#'))) == "Render";
              keep = render;
              ++depth;
            }
          else if (first == "end" && depth > 0)
            {
              keep = render;
              if (--depth == 0)
                render = false;
            }
          kept << (keep ? line : std::string()) << '\n';
        }
      shatter::Parameters::InputFile::from_string(kept.str(), file)
        .parse(prm, false);
    }

    Radiograph
    radiograph(const std::vector<double>   &x,
               const std::vector<double>   &mass,
               const std::vector<double>   &size,
               const std::array<double, 3> &direction,
               const std::array<double, 3> &up_in,
               const std::array<double, 3> &centre,
               const double                 radius,
               const unsigned int           width,
               const unsigned int           height)
    {
      auto dot = [](const std::array<double, 3> &a,
                    const std::array<double, 3> &b) {
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
      };
      std::array<double, 3> d = direction, up = up_in;
      const double          nd = std::sqrt(dot(d, d));
      AssertThrow(nd > 0,
                  ExcMessage("Render/Radiograph direction is the zero vector"));
      for (auto &c : d)
        c /= nd;
      const double along = dot(up, d);
      for (unsigned int k = 0; k < 3; ++k)
        up[k] -= along * d[k];
      const double nu = std::sqrt(dot(up, up));
      AssertThrow(
        nu > 1e-9,
        ExcMessage("Render/Radiograph up is along Render/Radiograph direction; "
                   "accepted: a direction across the rays"));
      for (auto &c : up)
        c /= nu;
      // right = up x d: the image's x axis, so that (right, up) look along d.
      const std::array<double, 3> right{{up[1] * d[2] - up[2] * d[1],
                                         up[2] * d[0] - up[0] * d[2],
                                         up[0] * d[1] - up[1] * d[0]}};
      Radiograph                  r;
      r.width  = width;
      r.height = height;
      r.pixel  = 2 * radius / height;
      r.right  = right;
      r.up     = up;
      for (unsigned int k = 0; k < 3; ++k)
        r.origin[k] = centre[k] - (0.5 * width - 0.5) * r.pixel * right[k] -
                      (0.5 * height - 0.5) * r.pixel * up[k];
      std::vector<double> grid(std::size_t(width) * height, 0.);
      const double        inv_area = 1 / (r.pixel * r.pixel);
      for (std::size_t i = 0; i < mass.size() && 3 * i + 2 < x.size(); ++i)
        {
          const std::array<double, 3> rel{{x[3 * i] - r.origin[0],
                                           x[3 * i + 1] - r.origin[1],
                                           x[3 * i + 2] - r.origin[2]}};
          // Pixel coordinates with pixel (a, b) spanning [a - 1/2, a + 1/2].
          const double u = dot(rel, right) / r.pixel,
                       v = dot(rel, up) / r.pixel;
          // The node's square footprint (its own size, at least a pixel),
          // shared by the area each pixel overlaps: the total is exact.
          const double h =
            0.5 * std::max(i < size.size() ? size[i] / r.pixel : 1., 1.);
          const long a0  = std::lround(std::floor(u - h + 0.5)),
                     a1  = std::lround(std::floor(u + h + 0.5));
          const long b0  = std::lround(std::floor(v - h + 0.5)),
                     b1  = std::lround(std::floor(v + h + 0.5));
          const double m = mass[i] * inv_area / (4 * h * h);
          for (long b = std::max(b0, 0L); b <= std::min(b1, long(height) - 1);
               ++b)
            {
              const double ov =
                std::min(v + h, b + 0.5) - std::max(v - h, b - 0.5);
              if (!(ov > 0))
                continue;
              for (long a = std::max(a0, 0L);
                   a <= std::min(a1, long(width) - 1);
                   ++a)
                {
                  const double ou =
                    std::min(u + h, a + 0.5) - std::max(u - h, a - 0.5);
                  if (ou > 0)
                    grid[std::size_t(b) * width + a] += m * ou * ov;
                }
            }
        }
      // 3 x 3 binomial blur (1 2 1 / 4 each way), the edge pixels'
      // weights renormalised: the nodes' lattice smoothed out.
      r.density.assign(grid.size(), 0.);
      std::vector<double> row(grid.size(), 0.);
      const double        w[3] = {0.25, 0.5, 0.25};
      for (unsigned int b = 0; b < height; ++b)
        for (unsigned int a = 0; a < width; ++a)
          {
            double s = 0, n = 0;
            for (int k = -1; k <= 1; ++k)
              {
                const long aa = long(a) + k;
                if (aa < 0 || aa >= long(width))
                  continue;
                s += w[k + 1] * grid[std::size_t(b) * width + aa];
                n += w[k + 1];
              }
            row[std::size_t(b) * width + a] = s / n;
          }
      for (unsigned int b = 0; b < height; ++b)
        for (unsigned int a = 0; a < width; ++a)
          {
            double s = 0, n = 0;
            for (int k = -1; k <= 1; ++k)
              {
                const long bb = long(b) + k;
                if (bb < 0 || bb >= long(height))
                  continue;
                s += w[k + 1] * row[std::size_t(bb) * width + a];
                n += w[k + 1];
              }
            r.density[std::size_t(b) * width + a] = s / n;
          }
      return r;
    }

    Image
    radiograph_image(const Radiograph &r, const double k)
    {
      Image img;
      img.width  = r.width;
      img.height = r.height;
      img.rgb.resize(3 * r.density.size());
      for (std::size_t p = 0; p < r.density.size(); ++p)
        {
          // Film: dark where the X-rays got through, light in the shadow
          // of the material, as the experiments' radiographs print.
          const double T = std::exp(-k * r.density[p]);
          const auto   g =
            static_cast<unsigned char>(std::lround(255 * (1 - T) * 0.92 + 10));
          img.rgb[3 * p] = img.rgb[3 * p + 1] = img.rgb[3 * p + 2] = g;
        }
      return img;
    }

    std::vector<CameraPose>
    follow_camera(const std::vector<std::array<double, 3>> &centres,
                  const std::vector<double>                &radii,
                  const double                              azimuth,
                  const double                              elevation,
                  const double                              fov)
    {
      const std::size_t n = radii.size();
      const long        w = static_cast<long>(std::max<std::size_t>(1, n / 20));
      auto              window = [&](const long f) {
        return std::make_pair(std::max(0L, f - w),
                              std::min(long(n) - 1, f + w));
      };
      std::vector<double> largest(n);
      for (long f = 0; f < long(n); ++f)
        {
          const auto [a, b] = window(f);
          largest[f] =
            *std::max_element(radii.begin() + a, radii.begin() + b + 1);
        }
      const double a = azimuth * M_PI / 180, e = elevation * M_PI / 180;
      const double half = 0.5 * fov * M_PI / 180;
      std::vector<CameraPose> poses(n);
      for (long f = 0; f < long(n); ++f)
        {
          const auto [lo, hi] = window(f);
          std::array<double, 3> c{{0, 0, 0}};
          double                r = 0;
          for (long g = lo; g <= hi; ++g)
            {
              for (unsigned int d = 0; d < 3; ++d)
                c[d] += centres[g][d] / (hi - lo + 1);
              r += largest[g] / (hi - lo + 1);
            }
          r += std::sqrt((c[0] - centres[f][0]) * (c[0] - centres[f][0]) +
                         (c[1] - centres[f][1]) * (c[1] - centres[f][1]) +
                         (c[2] - centres[f][2]) * (c[2] - centres[f][2]));
          const double dist = 1.15 * r / std::sin(half);
          CameraPose  &p    = poses[f];
          p.target          = c;
          p.eye             = {{c[0] + dist * std::cos(e) * std::cos(a),
                                c[1] + dist * std::cos(e) * std::sin(a),
                                c[2] + dist * std::sin(e)}};
          p.radius          = r;
          p.near            = 0.5 * (dist - r);
        }
      return poses;
    }

    Image
    Renderer::render(const TriangleSoup              &surface,
                     const std::vector<double>       &px,
                     const std::vector<double>       &pr,
                     const std::vector<float>        &pc,
                     const std::vector<unsigned int> &pb)
    {
      if (tile_size == 0)
        tile_size = std::pow(10., std::round(std::log10(0.5 * scene_radius)));
      const unsigned int          S = params.supersampling;
      const unsigned int          W = params.width * S, H = params.height * S;
      const std::array<double, 3> planes = set_view_and_lights(W, H);
      const double zn = planes[0], zf = planes[1], dist = planes[2];
      const float  h          = 1.f / headroom;
      auto         use_finish = [&](const unsigned int k) {
        const Finish &f       = finishes[k];
        const float   spec[4] = {h * f.specular,
                                 h * f.specular,
                                 h * f.specular,
                                 1};
        glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spec);
        glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, f.shininess);
      };
      auto finish_index = [&](const unsigned int body) {
        return body_finish.empty() ?
                 0u :
                 body_finish[std::min<std::size_t>(body,
                                                   body_finish.size() - 1)];
      };

      // The surface's triangles grouped by finish (one draw when all share
      // one).
      std::array<std::vector<unsigned int>, 3> by_finish;
      bool                                     one_finish = true;
      if (surface.body.size() == surface.n_triangles())
        {
          const unsigned int k0 =
            surface.n_triangles() ? finish_index(surface.body[0]) : 0;
          for (std::size_t t = 0; t < surface.n_triangles(); ++t)
            one_finish = one_finish && finish_index(surface.body[t]) == k0;
          if (!one_finish)
            for (std::size_t t = 0; t < surface.n_triangles(); ++t)
              for (unsigned int a = 0; a < 3; ++a)
                by_finish[finish_index(surface.body[t])].push_back(3 * t + a);
        }
      const unsigned int surface_finish =
        surface.body.empty() ? 0u : finish_index(surface.body[0]);

      static const std::vector<float> sphere     = icosphere();
      auto                            draw_scene = [&](const bool colours) {
        if (surface.n_triangles() > 0)
          {
            glEnableClientState(GL_VERTEX_ARRAY);
            glEnableClientState(GL_NORMAL_ARRAY);
            glVertexPointer(3, GL_FLOAT, 0, surface.position.data());
            glNormalPointer(GL_FLOAT, 0, surface.normal.data());
            if (colours)
              {
                glEnableClientState(GL_COLOR_ARRAY);
                glColorPointer(3, GL_FLOAT, 0, surface.colour.data());
              }
            if (one_finish || !colours)
              {
                if (colours)
                  use_finish(surface_finish);
                glDrawArrays(GL_TRIANGLES, 0, surface.n_triangles() * 3);
              }
            else
              for (unsigned int k = 0; k < 3; ++k)
                if (!by_finish[k].empty())
                  {
                    use_finish(k);
                    glDrawElements(GL_TRIANGLES,
                                   by_finish[k].size(),
                                   GL_UNSIGNED_INT,
                                   by_finish[k].data());
                  }
            glDisableClientState(GL_COLOR_ARRAY);
          }
        if (params.particles == "spheres" && !pr.empty())
          {
            glEnableClientState(GL_VERTEX_ARRAY);
            glEnableClientState(GL_NORMAL_ARRAY);
            glVertexPointer(3, GL_FLOAT, 0, sphere.data());
            glNormalPointer(GL_FLOAT, 0, sphere.data());
            unsigned int current = 99;
            for (std::size_t k = 0; k < pr.size(); ++k)
              {
                if (colours)
                  {
                    const unsigned int f =
                      finish_index(k < pb.size() ? pb[k] : 0);
                    if (f != current)
                      use_finish(current = f);
                    glColor3f(pc[3 * k], pc[3 * k + 1], pc[3 * k + 2]);
                  }
                glPushMatrix();
                glTranslated(px[3 * k], px[3 * k + 1], px[3 * k + 2]);
                glScaled(pr[k], pr[k], pr[k]);
                glDrawArrays(GL_TRIANGLES, 0, sphere.size() / 3);
                glPopMatrix();
              }
          }
        glDisableClientState(GL_VERTEX_ARRAY);
        glDisableClientState(GL_NORMAL_ARRAY);
      };

      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      const std::vector<unsigned char> shadow_mask =
        params.ground ? draw_ground(W, H, draw_scene) :
                        std::vector<unsigned char>();
      glEnable(GL_LIGHTING);
      draw_scene(true);
      glFinish();
      glDisable(GL_STENCIL_TEST);

      if (!shadow_mask.empty())
        apply_shadows(shadow_mask, W, H, dist);

      return resolve(W, H, zn, zf);
    }

    std::array<double, 3>
    Renderer::set_view_and_lights(const unsigned int W, const unsigned int H)
    {
      glViewport(0, 0, W, H);
      glClearColor(inverse_tone(params.background[0]) / headroom,
                   inverse_tone(params.background[1]) / headroom,
                   inverse_tone(params.background[2]) / headroom,
                   1);
      glClearStencil(0);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT |
              GL_STENCIL_BUFFER_BIT);
      glEnable(GL_DEPTH_TEST);
      glEnable(GL_NORMALIZE);

      const double dist =
        std::sqrt((eye[0] - target[0]) * (eye[0] - target[0]) +
                  (eye[1] - target[1]) * (eye[1] - target[1]) +
                  (eye[2] - target[2]) * (eye[2] - target[2]));
      const double zn  = near_distance > 0 ?
                           std::max(1e-4 * dist, near_distance) :
                           std::max(1e-4 * dist,
                                   dist - 20 * scene_radius - dist * 0.5),
                   zf  = dist + 40 * scene_radius;
      const double top = zn * std::tan(0.5 * params.field_of_view * M_PI / 180);
      const double right = top * W / H;
      glMatrixMode(GL_PROJECTION);
      glLoadIdentity();
      glFrustum(-right, right, -top, top, std::max(zn, 1e-6), zf);
      glMatrixMode(GL_MODELVIEW);
      double                      view[16];
      const auto                  dir = normalise(sub(target, eye));
      const std::array<double, 3> up_ =
        std::abs(dir[2]) > 0.999 ? std::array<double, 3>{{0, 1, 0}} : up;
      look_at(eye, target, up_, view);
      glLoadMatrixd(view);

      // Light (doc/render.md, "Light and material"): a warm key light from
      // above behind the camera's left, a cool sky fill from the other side
      // and a sky ambient.  The frame buffer holds half the radiance; the
      // read-back maps it through the tone curve, which never reaches
      // white, so a lit face is never clipped to flat 255.
      const float light_dir[4] = {light_direction[0],
                                  light_direction[1],
                                  light_direction[2],
                                  0.0f};
      const float fill_dir[4]  = {fill_direction[0],
                                  fill_direction[1],
                                  fill_direction[2],
                                  0.0f};
      const float h            = 1.f / headroom;
      const float key[4]       = {h * 0.95f, h * 0.92f, h * 0.86f, 1};
      const float fill[4]      = {h * 0.20f, h * 0.23f, h * 0.28f, 1};
      const float sky[4]       = {h * 0.20f, h * 0.21f, h * 0.24f, 1};
      const float zero[4] = {0, 0, 0, 1}, white[4] = {h, h, h, 1};
      glLightModelfv(GL_LIGHT_MODEL_AMBIENT, sky);
      glEnable(GL_LIGHT0);
      glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
      glLightfv(GL_LIGHT0, GL_AMBIENT, zero);
      glLightfv(GL_LIGHT0, GL_DIFFUSE, key);
      glLightfv(GL_LIGHT0, GL_SPECULAR, white);
      glEnable(GL_LIGHT1);
      glLightfv(GL_LIGHT1, GL_POSITION, fill_dir);
      glLightfv(GL_LIGHT1, GL_AMBIENT, zero);
      glLightfv(GL_LIGHT1, GL_DIFFUSE, fill);
      glLightfv(GL_LIGHT1, GL_SPECULAR, zero);
      glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
      glEnable(GL_COLOR_MATERIAL);
      glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
      glShadeModel(GL_SMOOTH);
      return {{zn, zf, dist}};
    }

    std::vector<unsigned char>
    Renderer::draw_ground(const unsigned int                     W,
                          const unsigned int                     H,
                          const std::function<void(const bool)> &draw_scene)
    {
      std::vector<unsigned char> shadow_mask;
      // The ground, a floor of square tiles (a power of ten metres,
      // fixed in the world: it gives scale and motion), marked 1 in the
      // stencil buffer; far from the scene it is one plain quad.
      const double g = 40 * scene_radius;
      glEnable(GL_STENCIL_TEST);
      glStencilFunc(GL_ALWAYS, 1, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
      glEnable(GL_LIGHTING);
      const float matte[4] = {0, 0, 0, 1};
      glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, matte);
      // Darker than the porcelain and of low contrast: the pieces,
      // not the tiles, catch the eye.
      const float c0[3] = {0.34f, 0.33f, 0.315f}, c1[3] = {0.30f, 0.29f, 0.28f};
      const int   n_tiles = 30;
      const double t      = tile_size;
      const long   i0 =
                   static_cast<long>(std::floor(target[0] / t)) - n_tiles / 2,
                 j0 =
                   static_cast<long>(std::floor(target[1] / t)) - n_tiles / 2;
      glBegin(GL_QUADS);
      glNormal3f(0, 0, 1);
      glColor3f(0.5f * (c0[0] + c1[0]),
                0.5f * (c0[1] + c1[1]),
                0.5f * (c0[2] + c1[2]));
      // The plain outside, as four quads round the tiled square.
      const double x0 = i0 * t, x1 = (i0 + n_tiles) * t, y0 = j0 * t,
                   y1          = (j0 + n_tiles) * t;
      const double X0          = std::min(x0, target[0] - g),
                   X1          = std::max(x1, target[0] + g),
                   Y0          = std::min(y0, target[1] - g),
                   Y1          = std::max(y1, target[1] + g);
      const double quads[4][4] = {{X0, x0, Y0, Y1},
                                  {x1, X1, Y0, Y1},
                                  {x0, x1, Y0, y0},
                                  {x0, x1, y1, Y1}};
      for (const auto &q : quads)
        {
          glVertex3d(q[0], q[2], ground_z);
          glVertex3d(q[1], q[2], ground_z);
          glVertex3d(q[1], q[3], ground_z);
          glVertex3d(q[0], q[3], ground_z);
        }
      for (long i = i0; i < i0 + n_tiles; ++i)
        for (long j = j0; j < j0 + n_tiles; ++j)
          {
            const float *c = ((i + j) % 2 + 2) % 2 ? c1 : c0;
            glColor3f(c[0], c[1], c[2]);
            glVertex3d(i * t, j * t, ground_z);
            glVertex3d((i + 1) * t, j * t, ground_z);
            glVertex3d((i + 1) * t, (j + 1) * t, ground_z);
            glVertex3d(i * t, (j + 1) * t, ground_z);
          }
      glEnd();
      if (params.shadows)
        {
          // Planar projected shadows from the key light, into the
          // stencil buffer only (2 on the ground where a body's
          // shadow falls); read back, blurred for the penumbra and
          // applied to the ground pixels after the bodies are drawn.
          const double L[3]  = {light_direction[0],
                                light_direction[1],
                                light_direction[2]};
          double       M[16] = {1,
                                0,
                                0,
                                0,
                                0,
                                1,
                                0,
                                0,
                                -L[0] / L[2],
                                -L[1] / L[2],
                                0,
                                0,
                                L[0] / L[2] * ground_z,
                                L[1] / L[2] * ground_z,
                                ground_z,
                                1};
          glStencilFunc(GL_EQUAL, 1, 0xff);
          glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
          glDisable(GL_LIGHTING);
          glDisable(GL_DEPTH_TEST);
          glDepthMask(GL_FALSE);
          glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
          glPushMatrix();
          glMultMatrixd(M);
          draw_scene(false);
          glPopMatrix();
          glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
          glDepthMask(GL_TRUE);
          glEnable(GL_DEPTH_TEST);
          shadow_mask.resize(std::size_t(W) * H);
          glReadPixels(
            0, 0, W, H, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, shadow_mask.data());
        }
      // The bodies clear the stencil where they cover the ground.
      glStencilFunc(GL_ALWAYS, 0, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
      return shadow_mask;
    }

    void
    Renderer::apply_shadows(const std::vector<unsigned char> &shadow_mask,
                            const unsigned int                W,
                            const unsigned int                H,
                            const double                      dist)
    {
      std::vector<unsigned char> ground(std::size_t(W) * H);
      glReadPixels(
        0, 0, W, H, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, ground.data());
      std::vector<float> m(shadow_mask.size());
      parallel::apply_to_subranges(
        std::size_t(0),
        m.size(),
        [&](const std::size_t b, const std::size_t e) {
          for (std::size_t p = b; p < e; ++p)
            m[p] = shadow_mask[p] >= 2 ? 1.f : 0.f;
        },
        4096);
      // Penumbra: two box blurs (a tent) of the projected width.
      const double focal =
        0.5 * H / std::tan(0.5 * params.field_of_view * M_PI / 180);
      const int r = static_cast<int>(std::lround(0.5 * params.shadow_softness *
                                                 scene_radius * focal / dist));
      if (r > 0)
        for (unsigned int pass = 0; pass < 2; ++pass)
          {
            box_blur(m, W, H, r);
          }
      parallel::apply_to_subranges(
        std::size_t(0),
        m.size(),
        [&](const std::size_t b, const std::size_t e) {
          for (std::size_t p = b; p < e; ++p)
            if (ground[p] >= 1 && m[p] > 0)
              {
                const float s = 1.f - shadow_darkness * m[p];
                for (unsigned int c = 0; c < 3; ++c)
                  buffer[4 * p + c] =
                    static_cast<unsigned char>(buffer[4 * p + c] * s + 0.5f);
              }
        },
        4096);
    }

    Image
    Renderer::resolve(const unsigned int W,
                      const unsigned int H,
                      const double       zn,
                      const double       zf)
    {
      const unsigned int S = params.supersampling;
      // Depth, for the background test and the ambient occlusion.
      std::vector<float> depth(std::size_t(W) * H);
      glReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
      Image img;
      img.width  = params.width;
      img.height = params.height;
      img.rgb.resize(std::size_t(img.width) * img.height * 3);
      const unsigned int w = img.width, hgt = img.height;
      // Linear depth of the nearest sample per image pixel (inf: background).
      std::vector<float> z(std::size_t(w) * hgt,
                           std::numeric_limits<float>::infinity());
      const double       zn_ = std::max(zn, 1e-6);
      parallel::apply_to_subranges(
        0u,
        hgt,
        [&](const unsigned int j_begin, const unsigned int j_end) {
          for (unsigned int j = j_begin; j < j_end; ++j)
            for (unsigned int i = 0; i < w; ++i)
              for (unsigned int b = 0; b < S; ++b)
                for (unsigned int a = 0; a < S; ++a)
                  {
                    const float d =
                      depth[(std::size_t(j) * S + b) * W + i * S + a];
                    if (d < 1.f)
                      z[std::size_t(j) * w + i] =
                        std::min<float>(z[std::size_t(j) * w + i],
                                        zn_ * zf / (zf - d * (zf - zn_)));
                  }
        },
        8);
      std::vector<float> ao;
      if (params.ambient_occlusion)
        {
          // At half the image resolution (the occlusion is a smooth field;
          // a quarter of the cost): the nearest depth of each 2 x 2 block,
          // then per pixel the half-resolution value of the 3 x 3 blocks
          // round it whose depth is nearest its own (no halo at edges).
          const unsigned int w2 = (w + 1) / 2, h2 = (hgt + 1) / 2;
          std::vector<float> z2(std::size_t(w2) * h2,
                                std::numeric_limits<float>::infinity());
          for (unsigned int j = 0; j < hgt; ++j)
            for (unsigned int i = 0; i < w; ++i)
              {
                float &t = z2[std::size_t(j / 2) * w2 + i / 2];
                t        = std::min(t, z[std::size_t(j) * w + i]);
              }
          const auto ao2 =
            ambient_occlusion(z2,
                              w2,
                              h2,
                              params.field_of_view,
                              params.ambient_occlusion_radius * scene_radius);
          ao.assign(std::size_t(w) * hgt, 1.f);
          for (unsigned int j = 0; j < hgt; ++j)
            for (unsigned int i = 0; i < w; ++i)
              {
                const float zq = z[std::size_t(j) * w + i];
                if (!std::isfinite(zq))
                  continue;
                float best  = std::numeric_limits<float>::infinity(),
                      value = 1.f;
                for (int b = -1; b <= 1; ++b)
                  for (int a = -1; a <= 1; ++a)
                    {
                      const int I = int(i / 2) + a, J = int(j / 2) + b;
                      if (I < 0 || J < 0 || I >= int(w2) || J >= int(h2))
                        continue;
                      const std::size_t k = std::size_t(J) * w2 + I;
                      const float       d = std::abs(z2[k] - zq) +
                                      (a != 0 || b != 0 ? 1e-6f * zq : 0.f);
                      if (d < best)
                        {
                          best  = d;
                          value = ao2[k];
                        }
                    }
                ao[std::size_t(j) * w + i] = value;
              }
        }
      // Box filter, occlusion, tone curve; background pixels exactly the
      // background colour.
      const unsigned int         n_levels = 255 * S * S;
      std::vector<unsigned char> lut(n_levels + 1);
      for (unsigned int k = 0; k <= n_levels; ++k)
        lut[k] = static_cast<unsigned char>(
          std::lround(255 * tone(headroom * double(k) / n_levels)));
      unsigned char bg[3];
      for (unsigned int c = 0; c < 3; ++c)
        bg[c] =
          static_cast<unsigned char>(std::lround(255 * params.background[c]));
      parallel::apply_to_subranges(
        0u,
        hgt,
        [&](const unsigned int j_begin, const unsigned int j_end) {
          for (unsigned int j = j_begin; j < j_end; ++j)
            for (unsigned int i = 0; i < w; ++i)
              {
                const std::size_t q = std::size_t(j) * w + i;
                if (!std::isfinite(z[q]))
                  {
                    for (unsigned int c = 0; c < 3; ++c)
                      img.rgb[3 * q + c] = bg[c];
                    continue;
                  }
                const float o = ao.empty() ? 1.f : ao[q];
                for (unsigned int c = 0; c < 3; ++c)
                  {
                    unsigned int sum = 0;
                    for (unsigned int b = 0; b < S; ++b)
                      for (unsigned int a = 0; a < S; ++a)
                        sum += buffer[4 * ((std::size_t(j) * S + b) * W +
                                           i * S + a) +
                                      c];
                    img.rgb[3 * q + c] =
                      lut[std::min<unsigned int>(n_levels,
                                                 std::lround(o * sum))];
                  }
              }
        },
        8);
      return img;
    }

    void
    Renderer::write_png(const Image &image, const std::string &file)
    {
      vtkNew<vtkImageData> data;
      data->SetDimensions(image.width, image.height, 1);
      data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
      auto *p = static_cast<unsigned char *>(data->GetScalarPointer());
      std::copy(image.rgb.begin(), image.rgb.end(), p);
      vtkNew<vtkPNGWriter> w;
      w->SetCompressionLevel(2); // zlib's time, not the file size, matters here
      const std::string tmp = file + ".tmp.png";
      w->SetFileName(tmp.c_str());
      w->SetInputData(data);
      w->Write();
      std::filesystem::rename(tmp, file);
      Output::Manifest::note(file);
    }

    void
    Renderer::write_povray(const TriangleSoup        &surface,
                           const std::vector<double> &px,
                           const std::vector<double> &pr,
                           const std::vector<float>  &pc,
                           const std::string         &file) const
    {
      const std::string tmp = file + ".tmp";
      std::ofstream     o(tmp);
      if (!o)
        throw std::runtime_error("cannot write '" + file + "'");
      o << std::setprecision(7);
      auto v3 = [&](const double a, const double b, const double c) {
        std::ostringstream s;
        s << std::setprecision(9) << "<" << a << ", " << b << ", " << c << ">";
        return s.str();
      };
      const double aspect = double(params.width) / params.height;
      // POV-Ray's angle is the horizontal field of view.
      const double hfov =
        2 *
        std::atan(std::tan(0.5 * params.field_of_view * M_PI / 180) * aspect) *
        180 / M_PI;
      const double dist =
        std::sqrt((eye[0] - target[0]) * (eye[0] - target[0]) +
                  (eye[1] - target[1]) * (eye[1] - target[1]) +
                  (eye[2] - target[2]) * (eye[2] - target[2]));
      o << "// shatter-render: POV-Ray 3.7 scene (z up, SI units).\n"
        << "// povray +W" << params.width << " +H" << params.height
        << " +A0.1 +FN " << file << "\n#version 3.7;\n"
        << "global_settings { assumed_gamma 1.0 }\n"
        << "background { color rgb "
        << v3(params.background[0], params.background[1], params.background[2])
        << " }\n"
        // A right-handed camera with z up: direction y, up z, right x
        // (POV-Ray's own frame is left-handed; tests/render/povray_cube
        // checks the image is not mirrored).
        << "camera {\n  perspective\n  location " << v3(eye[0], eye[1], eye[2])
        << "\n  sky <0, 0, 1>\n  up <0, 0, 1>\n  right <" << aspect
        << ", 0, 0>\n  direction <0, 1, 0>\n  angle " << hfov << "\n  look_at "
        << v3(target[0], target[1], target[2]) << "\n}\n";
      const double L  = 100 * (dist + scene_radius);
      const double ln = std::sqrt(light_direction[0] * light_direction[0] +
                                  light_direction[1] * light_direction[1] +
                                  light_direction[2] * light_direction[2]);
      o << "light_source {\n  "
        << v3(target[0] + L * light_direction[0] / ln,
              target[1] + L * light_direction[1] / ln,
              target[2] + L * light_direction[2] / ln)
        << "\n  color rgb <0.85, 0.83, 0.8>\n  parallel\n  point_at "
        << v3(target[0], target[1], target[2]) << "\n"
        << (params.shadows ? "" : "  shadowless\n") << "}\n"
        << "#default { finish { ambient 0.28 diffuse 0.85 specular 0.25 roughness 0.04 } }\n";
      if (params.ground)
        o << "plane {\n  <0, 0, 1>, " << ground_z
          << "\n  pigment { color rgb <0.52, 0.53, 0.55> }\n}\n";
      // The surface: vertices welded by their coordinates, a texture per
      // distinct (quantised) colour.
      const std::size_t n_tri = surface.n_triangles();
      if (n_tri > 0)
        {
          std::vector<std::uint32_t> corner(3 * n_tri);
          std::iota(corner.begin(), corner.end(), 0u);
          const float *P = surface.position.data();
          std::sort(corner.begin(),
                    corner.end(),
                    [&](const std::uint32_t a, const std::uint32_t b) {
                      return std::lexicographical_compare(P + 3 * a,
                                                          P + 3 * a + 3,
                                                          P + 3 * b,
                                                          P + 3 * b + 3);
                    });
          std::vector<std::uint32_t> index(3 * n_tri);
          std::vector<std::uint32_t> vertex_corner;
          for (std::size_t i = 0; i < corner.size(); ++i)
            {
              if (i == 0 || !std::equal(P + 3 * corner[i],
                                        P + 3 * corner[i] + 3,
                                        P + 3 * corner[i - 1]))
                vertex_corner.push_back(corner[i]);
              index[corner[i]] = vertex_corner.size() - 1;
            }
          std::map<std::array<int, 3>, unsigned int> colours;
          std::vector<unsigned int>                  texture(n_tri);
          for (std::size_t t = 0; t < n_tri; ++t)
            {
              const float             *c = &surface.colour[9 * t];
              const std::array<int, 3> q{{int(std::lround(c[0] * 255)),
                                          int(std::lround(c[1] * 255)),
                                          int(std::lround(c[2] * 255))}};
              texture[t] = colours.emplace(q, colours.size()).first->second;
            }
          o << "mesh2 {\n  vertex_vectors {\n    " << vertex_corner.size();
          for (const auto c : vertex_corner)
            o << ",\n    <" << P[3 * c] << ", " << P[3 * c + 1] << ", "
              << P[3 * c + 2] << ">";
          o << "\n  }\n  texture_list {\n    " << colours.size();
          std::vector<std::array<int, 3>> by_index(colours.size());
          for (const auto &[q, k] : colours)
            by_index[k] = q;
          for (const auto &q : by_index)
            o << ",\n    texture { pigment { color rgb <" << q[0] / 255. << ", "
              << q[1] / 255. << ", " << q[2] / 255. << "> } }";
          o << "\n  }\n  face_indices {\n    " << n_tri;
          for (std::size_t t = 0; t < n_tri; ++t)
            o << ",\n    <" << index[3 * t] << ", " << index[3 * t + 1] << ", "
              << index[3 * t + 2] << ">, " << texture[t];
          o << "\n  }\n}\n";
        }
      if (params.particles == "spheres")
        for (std::size_t k = 0; k < pr.size(); ++k)
          o << "sphere { " << v3(px[3 * k], px[3 * k + 1], px[3 * k + 2])
            << ", " << pr[k] << " pigment { color rgb <" << pc[3 * k] << ", "
            << pc[3 * k + 1] << ", " << pc[3 * k + 2] << "> } }\n";
      o.close();
      if (!o)
        throw std::runtime_error("cannot write '" + file + "'");
      std::filesystem::rename(tmp, file);
      Output::Manifest::note(file);
    }

    void
    write_vtp(const TriangleSoup &surface, const std::string &file)
    {
      vtkNew<vtkPoints>    points;
      vtkNew<vtkCellArray> cells;
      const std::size_t    n = surface.n_triangles();
      points->SetNumberOfPoints(3 * n);
      for (std::size_t v = 0; v < 3 * n; ++v)
        points->SetPoint(v,
                         surface.position[3 * v],
                         surface.position[3 * v + 1],
                         surface.position[3 * v + 2]);
      for (std::size_t t = 0; t < n; ++t)
        {
          const vtkIdType ids[3] = {vtkIdType(3 * t),
                                    vtkIdType(3 * t + 1),
                                    vtkIdType(3 * t + 2)};
          cells->InsertNextCell(3, ids);
        }
      vtkNew<vtkPolyData> poly;
      poly->SetPoints(points);
      poly->SetPolys(cells);
      vtkNew<vtkUnsignedCharArray> colours;
      colours->SetName("colour");
      colours->SetNumberOfComponents(3);
      colours->SetNumberOfTuples(3 * n);
      for (std::size_t v = 0; v < 3 * n; ++v)
        for (unsigned c = 0; c < 3; ++c)
          colours->SetValue(3 * v + c,
                            static_cast<unsigned char>(
                              255 * surface.colour[3 * v + c]));
      poly->GetPointData()->SetScalars(colours);
      vtkNew<vtkXMLPolyDataWriter> w;
      const std::string            tmp = file + ".tmp.vtp";
      w->SetFileName(tmp.c_str());
      w->SetInputData(poly);
      w->SetDataModeToBinary();
      w->Write();
      std::filesystem::rename(tmp, file);
      Output::Manifest::note(file);
    }

    Image
    downscale(const Image &image, const unsigned int factor)
    {
      Image out;
      out.width  = image.width / factor;
      out.height = image.height / factor;
      out.rgb.resize(3 * std::size_t(out.width) * out.height);
      for (unsigned int j = 0; j < out.height; ++j)
        for (unsigned int i = 0; i < out.width; ++i)
          for (unsigned int c = 0; c < 3; ++c)
            {
              unsigned int sum = 0;
              for (unsigned int b = 0; b < factor; ++b)
                for (unsigned int a = 0; a < factor; ++a)
                  sum +=
                    image.rgb[3 * ((std::size_t(j) * factor + b) * image.width +
                                   i * factor + a) +
                              c];
              out.rgb[3 * (std::size_t(j) * out.width + i) + c] =
                static_cast<unsigned char>((sum + factor * factor / 2) /
                                           (factor * factor));
            }
      return out;
    }

    namespace
    {
      /** A contact-sheet tile: the frame nearest its time so far. */
      struct SheetTile
      {
        double distance = std::numeric_limits<double>::infinity();
        Image  tile;
      };

      /** The particles drawn as spheres: centres, radii, colours, bodies. */
      struct Spheres
      {
        std::vector<double>       x, r;
        std::vector<float>        c;
        std::vector<unsigned int> b;
      };

      /** The particles of @p state as spheres (body or damage colours). */
      Spheres
      particle_spheres(const RenderMesh        &mesh,
                       const Output::StateFile &state,
                       const RenderParameters  &params)
      {
        const auto &x      = state.f64("x");
        const auto &flag   = state.u8("particle");
        const auto &radius = state.f64("radius");
        const auto &damage = state.f64("damage");
        Spheres     s;
        for (std::size_t i = 0; i < flag.size(); ++i)
          if (flag[i])
            {
              for (unsigned d = 0; d < 3; ++d)
                s.x.push_back(x[3 * i + d]);
              s.r.push_back(radius[i]);
              s.b.push_back(mesh.node_body[i]);
              const auto c = params.colour_mode == "damage" ?
                               damage_colour(damage[i]) :
                               body_colour(mesh.node_body[i]);
              s.c.insert(s.c.end(), c.begin(), c.end());
            }
        return s;
      }

      /**
       * The triangles of the closed piece @p sm, moved by @p tr, into
       * @p surface with colour @p c and @p body.  With @p smooth (the
       * fragments, shaded smooth where the body is smooth) a vertex normal
       * per face corner from the faces round the vertex within @p
       * feature_angle [deg] of the face (area weighted): fracture edges
       * and corners stay sharp.  Without (debris particles) faceted.
       */
      void
      append_piece(const SurfaceMesh           &sm,
                   const std::array<double, 3> &tr,
                   const std::array<float, 3>  &c,
                   const unsigned int           body,
                   const bool                   smooth,
                   const double                 feature_angle,
                   TriangleSoup                &surface)
      {
        std::vector<std::array<double, 3>> area_normal;
        if (smooth)
          {
            area_normal.assign(sm.num_faces(), {{0, 0, 0}});
            for (const auto f : sm.faces())
              {
                std::array<std::array<double, 3>, 3> p;
                unsigned int                         k = 0;
                for (const auto v :
                     CGAL::vertices_around_face(sm.halfedge(f), sm))
                  {
                    const auto &q = sm.point(v);
                    p[k++]        = {{q.x(), q.y(), q.z()}};
                  }
                area_normal[f.idx()] = cross(sub(p[1], p[0]), sub(p[2], p[0]));
              }
          }
        const double cos_feature = std::cos(feature_angle * M_PI / 180);
        for (const auto f : sm.faces())
          {
            std::array<std::array<double, 3>, 3> p, vn;
            unsigned int                         k = 0;
            for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
              {
                const auto &q = sm.point(v);
                p[k]          = {{q.x() + tr[0], q.y() + tr[1], q.z() + tr[2]}};
                if (smooth)
                  {
                    const auto            nf = normalise(area_normal[f.idx()]);
                    std::array<double, 3> sum{{0, 0, 0}};
                    for (const auto g :
                         CGAL::faces_around_target(sm.halfedge(v), sm))
                      {
                        if (g == SurfaceMesh::null_face())
                          continue;
                        const auto &a  = area_normal[g.idx()];
                        const auto  ng = normalise(a);
                        if (ng[0] * nf[0] + ng[1] * nf[1] + ng[2] * nf[2] >=
                            cos_feature)
                          for (unsigned int d = 0; d < 3; ++d)
                            sum[d] += a[d];
                      }
                    vn[k] = normalise(sum);
                  }
                ++k;
              }
            const auto n = normalise(cross(sub(p[1], p[0]), sub(p[2], p[0])));
            if (!smooth)
              vn = {{n, n, n}};
            surface.body.push_back(body);
            for (unsigned int v = 0; v < 3; ++v)
              for (unsigned int d = 0; d < 3; ++d)
                {
                  surface.position.push_back(static_cast<float>(p[v][d]));
                  surface.normal.push_back(static_cast<float>(vn[v][d]));
                  surface.colour.push_back(c[d]);
                }
          }
      }

      /** An indexed copy of the closed piece @p sm (moved by @p tr) of
       *  fragment or particle @p o of @p body, for Render/Mesh export. */
      ExportPiece
      export_piece(const SurfaceMesh           &sm,
                   const std::array<double, 3> &tr,
                   const unsigned int           o,
                   const unsigned int           body,
                   const unsigned int           n_fragments)
      {
        ExportPiece piece;
        piece.particle = o >= n_fragments;
        piece.id       = o;
        piece.body     = body;
        piece.colour   = body_colour(piece.body);
        std::vector<std::uint32_t> index(sm.number_of_vertices() +
                                           sm.number_of_removed_vertices(),
                                         0);
        std::uint32_t              k = 0;
        for (const auto v : sm.vertices())
          {
            index[v.idx()] = k++;
            const auto &q  = sm.point(v);
            piece.x.push_back(static_cast<float>(q.x() + tr[0]));
            piece.x.push_back(static_cast<float>(q.y() + tr[1]));
            piece.x.push_back(static_cast<float>(q.z() + tr[2]));
          }
        for (const auto face : sm.faces())
          for (const auto v : CGAL::vertices_around_face(sm.halfedge(face), sm))
            piece.triangles.push_back(index[v.idx()]);
        return piece;
      }

      /** The contact sheet: the tiles in @p columns columns, as @p file. */
      void
      write_contact_sheet(const std::vector<SheetTile> &sheet,
                          const unsigned int            columns,
                          const std::string            &file)
      {
        const unsigned int rows = (sheet.size() + columns - 1) / columns;
        const unsigned int tw = sheet[0].tile.width, th = sheet[0].tile.height;
        Image              out;
        out.width  = std::min<std::size_t>(columns, sheet.size()) * tw;
        out.height = rows * th;
        out.rgb.assign(3 * std::size_t(out.width) * out.height, 255);
        // Row by row from the top (image rows are bottom-up).
        for (std::size_t k = 0; k < sheet.size(); ++k)
          {
            const unsigned int c = k % columns, r = rows - 1 - k / columns;
            for (unsigned int j = 0; j < th; ++j)
              std::copy_n(
                &sheet[k].tile.rgb[3 * std::size_t(j) * tw],
                3 * tw,
                &out.rgb[3 * ((std::size_t(r) * th + j) * out.width + c * tw)]);
          }
        Renderer::write_png(out, file);
      }

      /** OUTPUT_DIR/movie.mp4 from the frames, when ffmpeg is installed. */
      void
      make_movie(const std::string &output_dir)
      {
        namespace fs = std::filesystem;
        if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0)
          return;
        const std::string cmd =
          "ffmpeg -loglevel error -y -framerate 25 -i '" +
          (fs::path(output_dir) / "images" / "frame_%04d.png").string() +
          "' -c:v libx264 -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' '" +
          (fs::path(output_dir) / "movie.mp4").string() + "'";
        if (std::system(cmd.c_str()) != 0)
          std::cerr
            << "shatter-render: ffmpeg failed; the PNG frames are in images/"
            << std::endl;
        else
          Output::Manifest::note((fs::path(output_dir) / "movie.mp4").string());
      }

      /**
       * Render/Radiograph: images/radiograph_NNNN.png and .vti of frame
       * @p f, framed by the follow camera's ball (else the frame's robust
       * extent); @p k is set so that the frame's median shadow transmits
       * half.
       */
      void
      write_radiograph(const std::size_t              f,
                       const RenderMesh              &mesh,
                       const Output::StateFile       &state,
                       const std::vector<CameraPose> &follow,
                       const RenderParameters        &params,
                       const std::filesystem::path   &out,
                       double                        &k)
      {
        const auto &x = state.f64("x");
        // The nodes' lumped volumes (their footprint's size) and masses
        // (older files without masses: the volumes, a unit density).
        std::vector<double> volume(x.size() / 3, 0.);
        for (const auto &t : mesh.tets)
          {
            double e[3][3];
            for (unsigned int a = 0; a < 3; ++a)
              for (unsigned int d = 0; d < 3; ++d)
                e[a][d] = mesh.x0[3 * t[a + 1] + d] - mesh.x0[3 * t[0] + d];
            const double V =
              std::abs(e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                       e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                       e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) /
              6;
            for (const auto n : t)
              volume[n] += 0.25 * V;
          }
        const std::vector<double> &mass =
          mesh.node_mass.size() == volume.size() ? mesh.node_mass : volume;
        std::vector<double> size(volume.size());
        for (std::size_t i = 0; i < volume.size(); ++i)
          size[i] = std::cbrt(volume[i]);
        std::array<double, 3> centre;
        double                radius;
        if (f < follow.size())
          {
            centre = follow[f].target;
            radius = follow[f].radius;
          }
        else
          std::tie(centre, radius) = robust_extent(x);
        const Radiograph r = radiograph(x,
                                        mass,
                                        size,
                                        params.radiograph_direction,
                                        params.radiograph_up,
                                        centre,
                                        1.1 * radius,
                                        params.width,
                                        params.height);
        {
          // The exposure of each frame: the median of its shadow transmits
          // half (the cloud thins out as it flies; a fixed exposure would
          // lose it against the bumper seen edge-on).
          std::vector<double> shadow;
          for (const double rho : r.density)
            if (rho > 0)
              shadow.push_back(rho);
          if (!shadow.empty())
            {
              std::nth_element(shadow.begin(),
                               shadow.begin() + shadow.size() / 2,
                               shadow.end());
              k = std::log(2.) / shadow[shadow.size() / 2];
            }
          else
            k = 1;
        }
        char name[64];
        std::snprintf(name, sizeof(name), "radiograph_%04zu", f);
        Renderer::write_png(
          radiograph_image(r, k),
          (out / "images" / (std::string(name) + ".png")).string());
        vtkNew<vtkImageData> data;
        data->SetDimensions(r.width, r.height, 1);
        data->SetSpacing(r.pixel, r.pixel, r.pixel);
        vtkNew<vtkDoubleArray> rho;
        rho->SetName("areal_density");
        rho->SetNumberOfTuples(r.density.size());
        for (std::size_t p = 0; p < r.density.size(); ++p)
          rho->SetValue(p, r.density[p]);
        data->GetPointData()->SetScalars(rho);
        vtkNew<vtkXMLImageDataWriter> w;
        const std::string             file =
          (out / "images" / (std::string(name) + ".vti")).string();
        w->SetFileName((file + ".tmp.vti").c_str());
        w->SetInputData(data);
        w->SetDataModeToBinary();
        w->Write();
        std::filesystem::rename(file + ".tmp.vti", file);
        Output::Manifest::note(file);
      }

      /** Camera = follow: the camera of every frame, from a pre-pass over
       *  the frames' positions (robust_extent, follow_camera). */
      std::vector<CameraPose>
      follow_poses(const std::vector<std::filesystem::path> &states,
                   const RenderParameters                   &params)
      {
        std::vector<std::array<double, 3>> centres;
        std::vector<double>                radii;
        for (const auto &file : states)
          {
            const auto [c, r] =
              robust_extent(Output::StateFile::read(file.string()).f64("x"));
            centres.push_back(c);
            radii.push_back(r);
          }
        return follow_camera(centres,
                             radii,
                             params.azimuth,
                             params.elevation,
                             params.field_of_view);
      }
    } // namespace

    namespace
    {
      /**
       * Render/Shapes = reconstructed: the fragment and particle shapes of
       * the frames (paper section 4), reconstructed in order (the split
       * points' history), cleaned up with CGAL (surfaces kept between
       * frames while their piece only moves), as triangles; and what that
       * cost and found.
       */
      struct Pieces
      {
        explicit Pieces(const RenderParameters &params)
          : params(params)
        {
          reconstruction.damage_threshold =
            params.split_points == "damage" ? params.damage_threshold : -1.;
          reconstruction.rotate        = params.rotate_virtual_tetrahedra;
          reconstruction.stretch_limit = params.stretch_limit;
          cleanup.simplification       = params.simplification;
          cleanup.simplification_ratio = params.simplification_ratio;
          cleanup.smoothing            = params.smoothing;
          cleanup.smoothing_iterations = params.smoothing_iterations;
          cleanup.feature_angle        = params.feature_angle;
          cache.fragment_tolerance     = params.fragment_motion_tolerance;
        }

        /** Frame @p f of @p state at @p time: its pieces' triangles into
         *  @p surface (and @p exported with Render/Mesh export). */
        void
        add(const RenderMesh        &mesh,
            const Output::StateFile &state,
            const std::size_t        f,
            const double             time,
            TriangleSoup            &surface,
            ExportFrame             &exported)
        {
          const auto &x = state.f64("x");
          // Fragment and particle shapes (paper section 4), as CGAL
          // surface meshes, cleaned up, flat-shaded.
          const auto &flags = state.u8("particle");
          const auto &dmg   = state.f64("damage");
          auto        t0    = std::chrono::steady_clock::now();
          // Particles whose surface is cached only move.
          std::vector<std::uint8_t> skip(flags.size(), 0);
          for (std::size_t v = 0; v < flags.size(); ++v)
            skip[v] = flags[v] && cache.particle.count(v) > 0;
          const auto r      = reconstruct(mesh,
                                     x,
                                     state.u8("failed"),
                                     flags,
                                     &history,
                                     &dmg,
                                     reconstruction,
                                     &skip);
          auto       t1     = std::chrono::steady_clock::now();
          const auto meshes = surface_meshes(r, cleanup, &cache, &x, &skip);
          auto       t2     = std::chrono::steady_clock::now();
          seconds_reconstruction +=
            std::chrono::duration<double>(t1 - t0).count();
          seconds_cleanup += std::chrono::duration<double>(t2 - t1).count();
          particles_built += cache.n_built;
          particles_reused += cache.n_reused;
          fragments_built += cache.n_fragments_built;
          fragments_moved += cache.n_fragments_reused;
          for (const auto p : flags)
            particle_count += p;
          for (const auto &m : meshes)
            {
              const unsigned int o = m.owner;
              if (m.built)
                {
                  ++surfaces_built;
                  if (!CGAL::is_closed(*m.mesh))
                    {
                      ++surfaces_open;
                      const bool        particle = o >= r.n_fragments;
                      const std::string cause =
                        !m.open_cause.empty() ?
                          m.open_cause :
                          "the clean-up (Render/Simplification, Render/Smoothing) opened it";
                      open_rows << f << ',' << time << ','
                                << (particle ? "particle" : "fragment") << ','
                                << (particle ? o - r.n_fragments : o) << ",\""
                                << cause << "\"\n";
                      if (surfaces_open <= 3)
                        std::cerr
                          << "shatter-render: frame " << f
                          << ": the surface of "
                          << (particle ? "the particle of node " : "fragment ")
                          << (particle ? o - r.n_fragments : o)
                          << " is not closed: " << cause << std::endl;
                    }
                }
              if (o >= r.n_fragments)
                {
                  particle_triangles += m.n_triangles_reconstructed;
                  particle_triangles_clean += m.mesh->number_of_faces();
                }
              std::array<float, 3> c;
              const unsigned int   body = o < r.n_fragments ?
                                            r.fragment_body[o] :
                                            mesh.node_body[o - r.n_fragments];
              if (o < r.n_fragments)
                c = body_colour(r.fragment_body[o]);
              else
                c = params.colour_mode == "damage" ?
                      damage_colour(dmg[o - r.n_fragments]) :
                      body_colour(mesh.node_body[o - r.n_fragments]);
              const SurfaceMesh &sm = *m.mesh;
              const auto        &tr = m.translation;
              if (params.mesh_export != "none")
                exported.pieces.push_back(
                  export_piece(sm, tr, o, body, r.n_fragments));
              // Fragments are shaded smooth where the body is smooth,
              // debris particles stay faceted.
              append_piece(sm,
                           tr,
                           c,
                           body,
                           o < r.n_fragments,
                           params.feature_angle,
                           surface);
            }
        }

        const RenderParameters &params;
        ReconstructionHistory   history;
        ReconstructionOptions   reconstruction;
        CleanupCache            cache;
        CleanupOptions          cleanup;
        std::size_t particle_triangles = 0, particle_triangles_clean = 0,
                    particle_count         = 0;
        double      seconds_reconstruction = 0, seconds_cleanup = 0;
        std::size_t particles_built = 0, particles_reused = 0;
        std::size_t fragments_built = 0, fragments_moved = 0;
        std::size_t surfaces_built = 0, surfaces_open = 0;
        /** Every surface built open, with its cause (render/open_surfaces.csv).
         */
        std::ostringstream open_rows;
      };
    } // namespace

    namespace
    {
      /** The run's figures: on standard output, render/summary.json and
       *  render/open_surfaces.csv (the surfaces built open, with causes). */
      void
      write_render_summary(const std::filesystem::path &rd,
                           const RenderParameters      &params,
                           const Pieces                &pieces,
                           const std::size_t            n_frames,
                           const double                 el,
                           const double                 seconds_drawing)
      {
        // What the paper reports: the seconds per frame and the triangles
        // a particle brings (about 100 before simplification).
        const double per_particle =
          pieces.particle_count > 0 ?
            double(pieces.particle_triangles) / pieces.particle_count :
            0.;
        const double per_particle_clean =
          pieces.particle_count > 0 ?
            double(pieces.particle_triangles_clean) / pieces.particle_count :
            0.;
        const double nf = n_frames;
        std::cout << "shatter-render: " << n_frames << " frames, " << el / nf
                  << " s per frame at " << params.width << "x" << params.height
                  << " (reconstruction " << pieces.seconds_reconstruction / nf
                  << ", clean-up " << pieces.seconds_cleanup / nf
                  << ", drawing and PNG " << seconds_drawing / nf << "), "
                  << per_particle << " triangles per particle ("
                  << per_particle_clean
                  << " after the clean-up); particle surfaces built "
                  << pieces.particles_built << " times, moved "
                  << pieces.particles_reused
                  << " times; fragment surfaces built "
                  << pieces.fragments_built << " times, moved "
                  << pieces.fragments_moved << " times; "
                  << pieces.surfaces_open << " of " << pieces.surfaces_built
                  << " surfaces built not closed"
                  << (pieces.surfaces_open > 0 ?
                        " (each with its cause in render/open_surfaces.csv)" :
                        "")
                  << std::endl;
        if (pieces.surfaces_open > 0)
          {
            Output::Manifest::note((rd / "open_surfaces.csv").string());
            std::ofstream csv(rd / "open_surfaces.csv");
            csv << "frame,time,kind,id,cause\n" << pieces.open_rows.str();
          }
        Output::Manifest::note((rd / "summary.json").string());
        Json::Value j(Json::objectValue);
        j["frames"]            = Json::UInt64(n_frames);
        j["seconds_per_frame"] = el / nf;
        j["reconstruction_seconds_per_frame"] =
          pieces.seconds_reconstruction / nf;
        j["cleanup_seconds_per_frame"]            = pieces.seconds_cleanup / nf;
        j["drawing_seconds_per_frame"]            = seconds_drawing / nf;
        j["triangles_per_particle"]               = per_particle;
        j["triangles_per_particle_after_cleanup"] = per_particle_clean;
        j["surfaces_built"]      = Json::UInt64(pieces.surfaces_built);
        j["surfaces_not_closed"] = Json::UInt64(pieces.surfaces_open);
        j["simplification"]      = params.simplification;
        j["smoothing"]           = params.smoothing;
        j["width"]               = params.width;
        j["height"]              = params.height;
        j["supersampling"]       = params.supersampling;
        j["shapes"]              = params.shapes;
        std::ofstream((rd / "summary.json").string()) << Output::json_text(j);
      }

      /** The options that need others (an input error otherwise). */
      void
      check_options(const RenderParameters &params)
      {
        if (params.comparison && params.shapes != "reconstructed")
          throw std::runtime_error(
            "Render/Comparison = true draws the reconstructed "
            "shapes under the spheres: it needs Render/Shapes = "
            "reconstructed (it is " +
            params.shapes + ")");
        if (params.mesh_export != "none" && params.shapes != "reconstructed")
          throw std::runtime_error(
            "Render/Mesh export = " + params.mesh_export +
            " writes the reconstructed fragment and "
            "debris surfaces: it needs Render/Shapes = "
            "reconstructed (it is " +
            params.shapes + ")");
      }
    } // namespace

    namespace
    {
      namespace fs = std::filesystem;

      /** The render states of a run's render folder @p rd, in order. */
      std::vector<fs::path>
      list_states(const fs::path &rd)
      {
        std::vector<fs::path> states;
        for (const auto &e : fs::directory_iterator(rd))
          {
            const auto n = e.path().filename().string();
            if (n.rfind("state_", 0) == 0 && e.path().extension() == ".bin")
              states.push_back(e.path());
          }
        std::sort(states.begin(), states.end());
        if (states.empty())
          throw std::runtime_error("no state files in '" + rd.string() + "'");
        return states;
      }

      /** A state of another run than the mesh's (their CRC-32 of the
       *  physics entries differ) is an error. */
      void
      check_scene_hash(const Output::StateFile &state,
                       const RenderMesh        &mesh,
                       const fs::path          &state_file,
                       const fs::path          &rd)
      {
        if (state.has("scene_hash") && !state.u32("scene_hash").empty() &&
            mesh.scene_hash != 0 &&
            state.u32("scene_hash")[0] != mesh.scene_hash)
          throw std::runtime_error(
            "'" + state_file.string() + "' was written by another run than '" +
            (rd / "mesh.bin").string() +
            "' (the CRC-32 of their physics entries differ): a folder holds the "
            "render states of one run; run the scene again with --overwrite");
      }

      /** Contact sheet: the frame @p img at @p time replaces a tile's if it
       *  is nearer to the tile's time. */
      void
      update_sheet(std::vector<SheetTile> &sheet,
                   const Image            &img,
                   const double            time,
                   const RenderParameters &params)
      {
        for (std::size_t k = 0; k < sheet.size(); ++k)
          {
            const double d = std::abs(time - params.contact_sheet_times[k]);
            if (d < sheet[k].distance)
              {
                sheet[k].distance = d;
                sheet[k].tile = downscale(img, params.contact_sheet_columns);
              }
          }
      }

      /** A frame's other files: the POV-Ray scene, the mesh export and the
       *  VTP surface, as the parameters ask. */
      void
      write_frame_files(const std::size_t       f,
                        const Renderer         &renderer,
                        const TriangleSoup     &surface,
                        const Spheres          &spheres,
                        const ExportFrame      &exported,
                        const RenderParameters &params,
                        const fs::path         &output_dir)
      {
        char name[64];
        if (params.povray_interval > 0 && f % params.povray_interval == 0)
          {
            std::snprintf(name, sizeof(name), "frame_%04zu.pov", f);
            renderer.write_povray(surface,
                                  spheres.x,
                                  spheres.r,
                                  spheres.c,
                                  (output_dir / "pov" / name).string());
          }
        if (params.mesh_export != "none")
          {
            std::snprintf(name,
                          sizeof(name),
                          "frame_%04zu.%s",
                          f,
                          params.mesh_export.c_str());
            const std::string file = (output_dir / "meshes" / name).string();
            if (params.mesh_export == "ply")
              write_ply(exported, file);
            else
              write_obj(exported, file);
          }
        if (params.write_vtp)
          {
            std::snprintf(name, sizeof(name), "surface_%04zu.vtp", f);
            write_vtp(surface, (output_dir / "render" / name).string());
          }
      }

      /** Progress bar with ETA after frame @p f of @p n. */
      void
      print_progress(const std::size_t                            f,
                     const std::size_t                            n,
                     const std::chrono::steady_clock::time_point &start)
      {
        const double el = std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - start)
                            .count();
        const double       eta = el / (f + 1) * (n - f - 1);
        const unsigned int bar = static_cast<unsigned int>(30.0 * (f + 1) / n);
        std::cout << "\r[" << std::string(bar, '#')
                  << std::string(30 - bar, ' ') << "] " << f + 1 << "/" << n
                  << " frames, " << static_cast<int>(el / (f + 1) * 1000)
                  << " ms/frame, ETA " << static_cast<int>(eta) << " s   "
                  << std::flush;
      }

      /** The output folder contract (shatter/output/manifest.h): the
       *  renderer's files go into the run's manifest, under its lock. */
      struct Hold
      {
        std::string dir;
        bool        took;
        ~Hold()
        {
          Output::Manifest::close(dir);
          if (took)
            Output::Manifest::release(dir);
        }
      };
    } // namespace

    void
    render_run(const std::string &output_dir, const RenderParameters &params)
    {
      custom_colours     = params.body_colours;
      const fs::path out = output_dir;
      const fs::path rd  = out / "render";
      if (!fs::is_directory(output_dir))
        throw std::runtime_error("'" + output_dir + "' is not a folder");
      const Hold hold{output_dir, Output::Manifest::lock(output_dir)};
      Output::Manifest::open(output_dir, true);
      if (!fs::exists(rd / "mesh.bin"))
        throw std::runtime_error(
          "'" + (rd / "mesh.bin").string() +
          "' does not exist: run the scene with 'set Write "
          "render states = true' in subsection Output");
      const RenderMesh mesh = RenderMesh::read((rd / "mesh.bin").string());
      const std::vector<fs::path> states = list_states(rd);
      fs::create_directories(out / "images");
      Renderer renderer(params);
      Pieces   pieces(params);
      if (params.povray_interval > 0)
        fs::create_directories(out / "pov");
      check_options(params);
      if (params.mesh_export != "none")
        fs::create_directories(out / "meshes");
      double                 seconds_drawing = 0;
      std::vector<SheetTile> sheet(params.contact_sheet_times.size());
      std::future<void>      png_writing;
      // Camera = follow: a pre-pass over the frames' positions.
      const std::vector<CameraPose> follow = params.camera == "follow" ?
                                               follow_poses(states, params) :
                                               std::vector<CameraPose>();
      const bool reconstructed             = params.shapes == "reconstructed";
      const auto start                     = std::chrono::steady_clock::now();
      double     radiograph_k              = 0; // set from the first frame
      for (std::size_t f = 0; f < states.size(); ++f)
        {
          const auto state = Output::StateFile::read(states[f].string());
          check_scene_hash(state, mesh, states[f], rd);
          if (f == 0)
            renderer.frame_camera(state.f64("x"));
          if (!follow.empty())
            renderer.set_camera(follow[f]);
          TriangleSoup surface;
          ExportFrame  exported;
          exported.index = f;
          exported.time = state.f64("time").empty() ? 0. : state.f64("time")[0];
          if (reconstructed)
            pieces.add(mesh, state, f, exported.time, surface, exported);
          else
            surface = boundary_surface(mesh, state, params);
          // The particles as spheres (unless reconstructed).
          const Spheres spheres =
            reconstructed ? Spheres() : particle_spheres(mesh, state, params);
          const auto t_draw = std::chrono::steady_clock::now();
          Image      img    = renderer.render(
            surface, spheres.x, spheres.r, spheres.c, spheres.b);
          if (params.comparison)
            {
              // The paper's Fig. 8: the remaining mesh with the particles
              // as spheres (top) over the reconstructed shapes (bottom).
              const TriangleSoup mesh_surface =
                boundary_surface(mesh, state, params);
              const Spheres all = particle_spheres(mesh, state, params);
              const Image   top =
                renderer.render(mesh_surface, all.x, all.r, all.c, all.b);
              // Rows are bottom-up: the reconstructed image first.
              img.rgb.insert(img.rgb.end(), top.rgb.begin(), top.rgb.end());
              img.height += top.height;
            }
          update_sheet(sheet, img, exported.time, params);
          char name[64];
          std::snprintf(name, sizeof(name), "frame_%04zu.png", f);
          // The PNG is compressed and written while the next frame is
          // reconstructed (one frame in flight; its errors surface here or
          // after the loop).
          if (png_writing.valid())
            png_writing.get();
          png_writing = std::async(std::launch::async,
                                   [image = std::move(img),
                                    file = (out / "images" / name).string()]() {
                                     Renderer::write_png(image, file);
                                   });
          seconds_drawing += std::chrono::duration<double>(
                               std::chrono::steady_clock::now() - t_draw)
                               .count();
          if (params.radiograph)
            write_radiograph(f, mesh, state, follow, params, out, radiograph_k);
          write_frame_files(
            f, renderer, surface, spheres, exported, params, out);
          print_progress(f, states.size(), start);
        }
      if (png_writing.valid())
        png_writing.get();
      std::cout << std::endl;
      if (!sheet.empty())
        write_contact_sheet(sheet,
                            params.contact_sheet_columns,
                            (out / "images" / "contact_sheet.png").string());
      // What the paper reports: the seconds per frame and the triangles
      // a particle brings (about 100 before simplification).
      write_render_summary(rd,
                           params,
                           pieces,
                           states.size(),
                           std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - start)
                             .count(),
                           seconds_drawing);
      make_movie(output_dir);
    }
  } // namespace Render
} // namespace shatter
