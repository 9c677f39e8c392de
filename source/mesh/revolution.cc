#include <deal.II/base/exceptions.h>

#include <shatter/base/exceptions.h>
#include <shatter/mesh/revolution.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace dealii;

namespace shatter
{
  namespace Mesh
  {
    namespace
    {
      using P2 = std::array<double, 2>;

      double
      norm(const P2 &a)
      {
        return std::sqrt(a[0] * a[0] + a[1] * a[1]);
      }

      /** Squared distance of q to the segment a-b. */
      double
      segment_distance2(const P2 &q, const P2 &a, const P2 &b)
      {
        const double ex = b[0] - a[0], ez = b[1] - a[1];
        const double l2 = ex * ex + ez * ez;
        double       s  = 0;
        if (l2 > 0)
          s =
            std::clamp(((q[0] - a[0]) * ex + (q[1] - a[1]) * ez) / l2, 0., 1.);
        const double dx = q[0] - a[0] - s * ex, dz = q[1] - a[1] - s * ez;
        return dx * dx + dz * dz;
      }

      /**
       * Centripetal Catmull-Rom spline through @p p (Barry-Goldman form),
       * @p n samples per span; the end tangents from mirrored end points.
       */
      std::vector<P2>
      catmull_rom(const std::vector<P2> &p, const unsigned int n)
      {
        std::vector<P2> q;
        q.reserve(p.size() + 2);
        auto mirror = [](const P2 &a, const P2 &b) {
          return P2{{2 * a[0] - b[0], 2 * a[1] - b[1]}};
        };
        q.push_back(mirror(p[0], p[1]));
        q.insert(q.end(), p.begin(), p.end());
        q.push_back(mirror(p[p.size() - 1], p[p.size() - 2]));

        std::vector<P2> out;
        for (unsigned int k = 1; k + 2 < q.size(); ++k)
          {
            const P2 &P0 = q[k - 1], &P1 = q[k], &P2_ = q[k + 1],
                     &P3 = q[k + 2];
            auto knot    = [](const P2 &a, const P2 &b) {
              return std::sqrt(
                std::max(norm(P2{{b[0] - a[0], b[1] - a[1]}}), 1e-30));
            };
            const double t0 = 0, t1 = t0 + knot(P0, P1),
                         t2 = t1 + knot(P1, P2_), t3 = t2 + knot(P2_, P3);
            auto lerp = [](const P2    &a,
                           const P2    &b,
                           const double ta,
                           const double tb,
                           const double t) {
              const double w = (t - ta) / (tb - ta);
              return P2{{(1 - w) * a[0] + w * b[0], (1 - w) * a[1] + w * b[1]}};
            };
            for (unsigned int i = 0; i < n; ++i)
              {
                const double t  = t1 + (t2 - t1) * i / n;
                const P2     A1 = lerp(P0, P1, t0, t1, t);
                const P2     A2 = lerp(P1, P2_, t1, t2, t);
                const P2     A3 = lerp(P2_, P3, t2, t3, t);
                const P2     B1 = lerp(A1, A2, t0, t2, t);
                const P2     B2 = lerp(A2, A3, t1, t3, t);
                out.push_back(lerp(B1, B2, t1, t2, t));
              }
          }
        out.push_back(p.back());
        // The axis is a mirror plane: keep the curve in r >= 0.
        for (auto &s : out)
          s[0] = std::max(s[0], 0.);
        return out;
      }
    } // namespace

    RevolutionShell::RevolutionShell(const std::vector<P2> &profile,
                                     const double           thickness)
      : Function<3>(1)
      , thickness(thickness)
    {
      AssertThrow(profile.size() >= 2,
                  ExcInput("a revolution profile needs at least two points"));
      AssertThrow(thickness > 0,
                  ExcInput("a revolution needs a positive wall thickness"));
      for (unsigned int k = 0; k < profile.size(); ++k)
        {
          AssertThrow(profile[k][0] >= 0,
                      ExcInput("profile point " + std::to_string(k + 1) +
                               " has r < 0"));
          if (k > 0)
            AssertThrow(norm(P2{{profile[k][0] - profile[k - 1][0],
                                 profile[k][1] - profile[k - 1][1]}}) >
                          1e-3 * thickness,
                        ExcInput("profile points " + std::to_string(k) +
                                 " and " + std::to_string(k + 1) +
                                 " coincide"));
        }
      samples = catmull_rom(profile, 64);

      double rmax = 0, zmin = std::numeric_limits<double>::max(), zmax = -zmin;
      for (const auto &s : samples)
        {
          rmax = std::max(rmax, s[0]);
          zmin = std::min(zmin, s[1]);
          zmax = std::max(zmax, s[1]);
        }
      // The table covers the wall with a margin of one thickness; its
      // spacing resolves the wall with 10 points, at most 2^22 entries.
      spacing             = thickness / 10;
      const double margin = thickness;
      r0                  = 0;
      z0                  = zmin - margin;
      while ((rmax + margin) / spacing * (zmax - zmin + 2 * margin) / spacing >
             4.0e6)
        spacing *= 1.25;
      nr = static_cast<unsigned int>(std::ceil((rmax + margin) / spacing)) + 2;
      nz = static_cast<unsigned int>(
             std::ceil((zmax - zmin + 2 * margin) / spacing)) +
           2;
      table.resize(static_cast<std::size_t>(nr) * nz);
      for (unsigned int j = 0; j < nz; ++j)
        for (unsigned int i = 0; i < nr; ++i)
          table[static_cast<std::size_t>(j) * nr + i] =
            curve_distance(r0 + i * spacing, z0 + j * spacing);
    }

    double
    RevolutionShell::curve_distance(const double r, const double z) const
    {
      const P2 q{{r, z}};
      double   d2 = std::numeric_limits<double>::max();
      for (unsigned int k = 0; k + 1 < samples.size(); ++k)
        d2 = std::min(d2, segment_distance2(q, samples[k], samples[k + 1]));
      return std::sqrt(d2);
    }

    double
    RevolutionShell::value(const Point<3> &p, const unsigned int) const
    {
      const double r = std::sqrt(p[0] * p[0] + p[1] * p[1]);
      const double u = (r - r0) / spacing, v = (p[2] - z0) / spacing;
      if (u < 0 || v < 0 || u >= nr - 1 || v >= nz - 1)
        {
          // Outside the table: at least a thickness from the wall.
          const double du = std::max({-u, u - (nr - 1), 0.}) * spacing;
          const double dv = std::max({-v, v - (nz - 1), 0.}) * spacing;
          return std::sqrt(du * du + dv * dv) + thickness / 2;
        }
      const unsigned int i = static_cast<unsigned int>(u),
                         j = static_cast<unsigned int>(v);
      const double a = u - i, b = v - j;
      const float *t = table.data() + static_cast<std::size_t>(j) * nr + i;
      const double d = (1 - a) * (1 - b) * t[0] + a * (1 - b) * t[1] +
                       (1 - a) * b * t[nr] + a * b * t[nr + 1];
      return d - thickness / 2;
    }

    std::vector<std::vector<Point<3>>>
    RevolutionShell::rims(const double spacing) const
    {
      std::vector<std::vector<Point<3>>> result;
      const unsigned int                 n = samples.size();
      for (const bool last : {false, true})
        {
          const P2    &end  = last ? samples[n - 1] : samples[0];
          const P2    &prev = last ? samples[n - 2] : samples[1];
          const P2     d{{end[0] - prev[0], end[1] - prev[1]}};
          const double l = norm(d);
          const double r = end[0] + 0.5 * thickness * d[0] / l,
                       z = end[1] + 0.5 * thickness * d[1] / l;
          // On (or within a wall of) the axis the wall is closed there.
          if (end[0] < 1e-9 || r < thickness)
            continue;
          const unsigned int m = std::max(
            12u, static_cast<unsigned int>(std::ceil(2 * M_PI * r / spacing)));
          std::vector<Point<3>> circle;
          for (unsigned int k = 0; k <= m; ++k)
            {
              const double phi = 2 * M_PI * (k % m) / m;
              circle.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
            }
          result.push_back(std::move(circle));
        }
      return result;
    }

    Point<3>
    RevolutionShell::interior_point() const
    {
      const auto &s = samples[samples.size() / 2];
      return Point<3>(s[0], 0, s[1]);
    }

    double
    RevolutionShell::bounding_radius() const
    {
      const Point<3> c = interior_point();
      double         R = 0;
      for (const auto &s : samples)
        for (const double sign : {-1., 1.})
          R = std::max(R,
                       std::hypot(sign * s[0] - c[0], s[1] - c[2]) + thickness);
      return 1.1 * R;
    }
  } // namespace Mesh
} // namespace shatter
