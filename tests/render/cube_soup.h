// A unit cube centred at c as an outward-oriented, flat-shaded triangle
// soup (the scenes of tests/render/cube_pixels and povray_cube).
#ifndef shatter_tests_render_cube_soup_h
#define shatter_tests_render_cube_soup_h

#include <cmath>

#include "renderer.h"

inline shatter::Render::TriangleSoup
cube_soup(const double cx = 0, const double cy = 0, const double cz = 0)
{
  const double                  c[3] = {cx, cy, cz};
  shatter::Render::TriangleSoup cube;
  const int                     quads[6][4][3] = {
                        {{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}},
                        {{1, 1, -1}, {-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}},
                        {{-1, 1, -1}, {-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}},
                        {{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}},
                        {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}},
                        {{-1, 1, -1}, {1, 1, -1}, {1, -1, -1}, {-1, -1, -1}}};
  for (const auto &q : quads)
    {
      const double a[3] = {double(q[1][0] - q[0][0]),
                           double(q[1][1] - q[0][1]),
                           double(q[1][2] - q[0][2])};
      const double b[3] = {double(q[2][0] - q[0][0]),
                           double(q[2][1] - q[0][1]),
                           double(q[2][2] - q[0][2])};
      const double n[3] = {a[1] * b[2] - a[2] * b[1],
                           a[2] * b[0] - a[0] * b[2],
                           a[0] * b[1] - a[1] * b[0]};
      const double l    = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (const int v : {0, 1, 2, 0, 2, 3})
        for (unsigned int k = 0; k < 3; ++k)
          {
            cube.position.push_back(static_cast<float>(c[k] + 0.5 * q[v][k]));
            cube.normal.push_back(static_cast<float>(n[k] / l));
            cube.colour.push_back(0.9f);
          }
    }
  return cube;
}

#endif
