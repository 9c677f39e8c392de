// A thin wall meshed without notches (issue 21 item 1): a tube of radius
// R = 30 mm (mid-surface), wall t = 5 mm, length L = 60 mm (Shape =
// revolution), asked for 10 mm elements, twice the wall.  The mesher keeps
// the elements at most as large as the wall (MeshParameters::
// element_size_used), so the wall is at least one element thick; a wall
// thinner than its elements meshed with notches, boundary facets reaching
// from one face of the wall towards the other, which smooth shading shows
// as pits.  Checked against the analytic surface: every boundary facet on
// the straight part (its centroid 10 mm or more from the half-round ends)
// lies on the inner or the outer cylinder, within 0.3 t of it, and its
// normal is within 35 degrees of that cylinder's radial normal (a 5 mm
// facet on the 27.5 mm inner cylinder turns by 10 degrees; a notch's wall
// by 60 or more).  The longest edge is at most 2.2 times the wall.
#include <shatter/state/setup.h>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const double R = 0.03, t = 0.005, L = 0.06;
  State::State state;
  State::Setup setup;
  State::build(test_scene("revolution_wall.prm").scene,
               "test.prm",
               state,
               setup);
  const auto &x  = state.nodes.x0;
  const auto &el = state.elements;

  // Boundary facets: faces of one element only.
  std::map<std::array<unsigned int, 3>, std::pair<unsigned int, unsigned int>>
    faces;
  for (unsigned int e = 0; e < el.n; ++e)
    for (unsigned int f = 0; f < 4; ++f)
      {
        std::array<unsigned int, 3> k = {
          el.nodes[e][State::face_vertices[f][0]],
          el.nodes[e][State::face_vertices[f][1]],
          el.nodes[e][State::face_vertices[f][2]]};
        std::array<unsigned int, 3> s = k;
        std::sort(s.begin(), s.end());
        auto &entry = faces[s];
        if (entry.second++ == 0)
          entry.first = 4 * e + f;
      }
  unsigned int n_straight = 0, off_surface = 0, tilted = 0;
  double       worst_angle = 0, worst_distance = 0;
  for (const auto &[key, entry] : faces)
    {
      if (entry.second != 1)
        continue;
      const unsigned int e = entry.first / 4, f = entry.first % 4;
      const unsigned int a = el.nodes[e][State::face_vertices[f][0]],
                         b = el.nodes[e][State::face_vertices[f][1]],
                         c = el.nodes[e][State::face_vertices[f][2]];
      double g[3], u[3], v[3];
      for (unsigned int d = 0; d < 3; ++d)
        {
          g[d] = (x[3 * a + d] + x[3 * b + d] + x[3 * c + d]) / 3;
          u[d] = x[3 * b + d] - x[3 * a + d];
          v[d] = x[3 * c + d] - x[3 * a + d];
        }
      if (g[2] < 0.01 || g[2] > L - 0.01)
        continue;
      ++n_straight;
      const double n[3] = {u[1] * v[2] - u[2] * v[1],
                           u[2] * v[0] - u[0] * v[2],
                           u[0] * v[1] - u[1] * v[0]};
      const double nn   = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      const double r    = std::sqrt(g[0] * g[0] + g[1] * g[1]);
      // The nearer cylinder and its outward normal (inwards on the inner).
      const bool   outer    = r > R;
      const double distance = std::abs(r - (outer ? R + t / 2 : R - t / 2));
      const double sign     = outer ? 1 : -1;
      const double cosine   = sign * (n[0] * g[0] + n[1] * g[1]) / (nn * r);
      const double angle = std::acos(std::clamp(cosine, -1., 1.)) * 180 / M_PI;
      worst_angle        = std::max(worst_angle, angle);
      worst_distance     = std::max(worst_distance, distance);
      off_surface += distance > 0.3 * t;
      tilted += angle > 35;
    }
  deallog << "boundary facets on the straight part: " << n_straight
          << std::endl;
  AssertThrow(n_straight > 100, ExcMessage("too few boundary facets"));
  deallog << "largest facet normal against the cylinder's: "
          << std::setprecision(3) << worst_angle
          << " deg; largest distance from it: " << worst_distance / t << " t"
          << std::endl;
  check_below("facets more than 0.3 t from either cylinder", off_surface, 0.5);
  check_below("facets whose normal is more than 35 degrees off the cylinder's",
              tilted,
              0.5);
  double longest = 0;
  for (unsigned int e = 0; e < el.n; ++e)
    for (unsigned int i = 0; i < 4; ++i)
      for (unsigned int j = i + 1; j < 4; ++j)
        {
          double l2 = 0;
          for (unsigned int d = 0; d < 3; ++d)
            {
              const double dx =
                x[3 * el.nodes[e][i] + d] - x[3 * el.nodes[e][j] + d];
              l2 += dx * dx;
            }
          longest = std::max(longest, std::sqrt(l2));
        }
  deallog << "longest edge " << longest / t
          << " t, at most 2.2 t: " << (longest <= 2.2 * t ? "yes" : "NO")
          << std::endl;
  AssertThrow(longest <= 2.2 * t, ExcMessage("elements larger than the wall"));
  deallog << "OK" << std::endl;
}
