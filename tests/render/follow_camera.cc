// Camera = follow keeps the mass in the picture over a debris-cloud run
// (issue 21): a glass sphere (R 20 mm, library glass) dropped at 30 m/s onto
// the ground shatters, and its debris spreads over 3 ms (render states every
// 0.15 ms).  For every frame the poses of follow_camera() (the robust
// extents of the written states) are checked against the nodes' lumped
// masses of the run: the mass whose position projects inside the image
// (1280 x 720, 35 degrees vertical, in front of the near plane) is at least
// 95 % of the total in every frame (the reference: the issue's goal).  The
// camera framed once on the first frame (Camera = auto) is measured the
// same way and recorded.  Also: the follow camera's radius never jumps by
// more than 30 % between frames (smooth), and the near plane lies between
// the eye and the framed ball.

#include <algorithm>
#include <filesystem>

#include "../tests.h"

#include "renderer.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  /** Fraction of @p mass at @p x inside the view of @p pose. */
  double
  mass_in_view(const Render::CameraPose  &pose,
               const std::vector<double> &x,
               const std::vector<double> &mass,
               const double               fov,
               const double               aspect)
  {
    std::array<double, 3> f, r, u;
    double                nf = 0;
    for (unsigned int d = 0; d < 3; ++d)
      {
        f[d] = pose.target[d] - pose.eye[d];
        nf += f[d] * f[d];
      }
    nf = std::sqrt(nf);
    for (auto &c : f)
      c /= nf;
    // right = f x z, up = r x f
    r         = {{f[1], -f[0], 0}};
    double nr = std::sqrt(r[0] * r[0] + r[1] * r[1]);
    for (auto &c : r)
      c /= nr;
    u               = {{r[1] * f[2] - r[2] * f[1],
                        r[2] * f[0] - r[0] * f[2],
                        r[0] * f[1] - r[1] * f[0]}};
    const double t  = std::tan(0.5 * fov * M_PI / 180);
    double       in = 0, all = 0;
    for (std::size_t i = 0; i < mass.size(); ++i)
      {
        double p[3];
        for (unsigned int d = 0; d < 3; ++d)
          p[d] = x[3 * i + d] - pose.eye[d];
        const double depth = p[0] * f[0] + p[1] * f[1] + p[2] * f[2];
        const double sx    = p[0] * r[0] + p[1] * r[1] + p[2] * r[2];
        const double sy    = p[0] * u[0] + p[1] * u[1] + p[2] * u[2];
        all += mass[i];
        if (depth > std::max(pose.near, 0.) && std::abs(sy) <= t * depth &&
            std::abs(sx) <= aspect * t * depth)
          in += mass[i];
      }
    return in / all;
  }
} // namespace

int
main()
{
  initlog();
  namespace fs               = std::filesystem;
  const std::string   prm    = R"(
subsection Simulation
  set End time = 3e-3
  set Output directory = run
end
subsection Output
  set Write frames = false
  set Write render states = true
  set Frame interval = 1.5e-4
end
subsection Scene
  set Bodies = ball
  set Materials = glass
  set Rigid planes = ground
end
subsection Material glass
  set Library = glass
end
subsection Body ball
  set Material = glass
  set Translation = 0, 0, 0.0202
  set Initial velocity = 0, 0, -30
  subsection Mesh
    set Shape = sphere
    set Radius = 0.02
    set Element size = 0.004
  end
end
)" + soft_ground(0.3, true);
  const AllParameters params = parameters(prm);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  sim.run();
  const auto &mass = sim.state().nodes.mass;

  std::vector<fs::path> states;
  for (const auto &e : fs::directory_iterator("run/render"))
    if (e.path().filename().string().rfind("state_", 0) == 0)
      states.push_back(e.path());
  std::sort(states.begin(), states.end());
  AssertThrow(states.size() >= 15, ExcMessage("too few render states"));

  std::vector<std::vector<double>>   xs;
  std::vector<std::array<double, 3>> centres;
  std::vector<double>                radii;
  for (const auto &s : states)
    {
      xs.push_back(Output::StateFile::read(s.string()).f64("x"));
      const auto [c, r] = Render::robust_extent(xs.back());
      centres.push_back(c);
      radii.push_back(r);
    }
  const double fov = 35, aspect = 1280. / 720;
  const auto   follow = Render::follow_camera(centres, radii, -60, 25, fov);

  // Camera = auto: the first frame's bounding box, once.
  std::array<double, 3> lo{{1e300, 1e300, 1e300}}, hi{{-1e300, -1e300, -1e300}};
  for (std::size_t i = 0; i + 2 < xs[0].size(); i += 3)
    for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::min(lo[d], xs[0][i + d]);
        hi[d] = std::max(hi[d], xs[0][i + d]);
      }
  Render::CameraPose fixed;
  {
    double R = 0;
    for (unsigned int d = 0; d < 3; ++d)
      {
        fixed.target[d] = 0.5 * (lo[d] + hi[d]);
        R += (hi[d] - lo[d]) * (hi[d] - lo[d]);
      }
    R                 = 0.5 * std::sqrt(R);
    const double dist = 1.15 * R / std::sin(0.5 * fov * M_PI / 180);
    const double a = -60 * M_PI / 180, e = 25 * M_PI / 180;
    fixed.eye = {{fixed.target[0] + dist * std::cos(e) * std::cos(a),
                  fixed.target[1] + dist * std::cos(e) * std::sin(a),
                  fixed.target[2] + dist * std::sin(e)}};
  }

  double worst_follow = 1, worst_auto = 1, largest_jump = 0, spread = 0;
  bool   near_ok = true;
  for (std::size_t f = 0; f < xs.size(); ++f)
    {
      worst_follow =
        std::min(worst_follow,
                 mass_in_view(follow[f], xs[f], mass, fov, aspect));
      worst_auto =
        std::min(worst_auto, mass_in_view(fixed, xs[f], mass, fov, aspect));
      if (f > 0)
        largest_jump =
          std::max(largest_jump,
                   std::abs(follow[f].radius / follow[f - 1].radius - 1));
      double dist = 0;
      for (unsigned int d = 0; d < 3; ++d)
        dist += (follow[f].eye[d] - follow[f].target[d]) *
                (follow[f].eye[d] - follow[f].target[d]);
      dist    = std::sqrt(dist);
      near_ok = near_ok && follow[f].near > 0 &&
                follow[f].near < dist - follow[f].radius;
      spread = std::max(spread, radii[f] / radii[0]);
    }
  deallog << "frames: " << xs.size() << ", the debris' robust radius grows "
          << fmt(spread, 2) << " x" << std::endl;
  AssertThrow(spread > 1.5, ExcMessage("the debris did not spread"));
  deallog << "Camera = auto: least mass in view over the frames: "
          << fmt(worst_auto, 2) << std::endl;
  deallog << "Camera = follow: least mass in view over the frames >= 0.95: "
          << (worst_follow >= 0.95 ? "yes" : "NO") << " ("
          << fmt(worst_follow, 3) << ")" << std::endl;
  AssertThrow(worst_follow >= 0.95,
              ExcMessage("the follow camera lost mass from the view"));
  check_below("largest change of the framed radius between frames",
              largest_jump,
              0.3);
  deallog << "near plane between the eye and the framed ball: "
          << (near_ok ? "yes" : "NO") << std::endl;
  AssertThrow(near_ok, ExcInternalError());
  deallog << "OK" << std::endl;
}
