#include <shatter/output/cloud_meter.h>

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace dealii;

namespace shatter
{
  namespace Output
  {
    namespace
    {
      /** The value below which the fraction @p q of the weight lies. */
      double
      quantile(std::vector<std::pair<double, double>> &value_weight,
               const double                            q)
      {
        if (value_weight.empty())
          return 0;
        std::sort(value_weight.begin(), value_weight.end());
        double total = 0;
        for (const auto &vw : value_weight)
          total += vw.second;
        double sum = 0;
        for (const auto &vw : value_weight)
          {
            sum += vw.second;
            if (sum >= q * total)
              return vw.first;
          }
        return value_weight.back().first;
      }
    } // namespace

    CloudMeter::CloudMeter(const State::State &state,
                           const unsigned int  bumper,
                           const Tensor<1, 3> &point_,
                           const Tensor<1, 3> &direction,
                           std::vector<double> melting)
      : bumper(bumper)
      , melting(std::move(melting))
    {
      const double norm = direction.norm();
      for (unsigned int d = 0; d < 3; ++d)
        {
          point[d] = point_[d];
          dir[d]   = norm > 0 ? direction[d] / norm : 0.;
        }
      const auto &nodes = state.nodes;
      double      m = 0, p = 0;
      s_front = std::numeric_limits<double>::max();
      s_rear  = -std::numeric_limits<double>::max();
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          double s = 0, v = 0;
          for (unsigned int d = 0; d < 3; ++d)
            {
              s += (nodes.x0[3 * i + d] - point[d]) * dir[d];
              v += nodes.v[3 * i + d] * dir[d];
            }
          if (nodes.body[i] == bumper)
            {
              s_front = std::min(s_front, s);
              s_rear  = std::max(s_rear, s);
            }
          else
            {
              m += nodes.mass[i];
              p += nodes.mass[i] * v;
            }
        }
      V = m > 0 ? std::abs(p / m) : 0.;
    }

    CloudMeasurement
    CloudMeter::measure(const State::State              &state,
                        const double                     t,
                        const std::vector<unsigned int> &particle_nodes,
                        const std::vector<double>       &temperatures) const
    {
      const auto      &nodes = state.nodes;
      const auto      &el    = state.elements;
      CloudMeasurement r;
      r.time = t;
      auto axial =
        [&](const double *x, double &s, double &radius, double *radial_dir) {
          double rel[3];
          s = 0;
          for (unsigned int d = 0; d < 3; ++d)
            {
              rel[d] = x[d] - point[d];
              s += rel[d] * dir[d];
            }
          double r2 = 0;
          for (unsigned int d = 0; d < 3; ++d)
            {
              radial_dir[d] = rel[d] - s * dir[d];
              r2 += radial_dir[d] * radial_dir[d];
            }
          radius = std::sqrt(r2);
          for (unsigned int d = 0; d < 3; ++d)
            radial_dir[d] = radius > 0 ? radial_dir[d] / radius : 0.;
        };
      // The cloud: behind the rear face, moving downrange faster than V/10.
      std::vector<std::pair<double, double>> position, axial_velocity,
        radial_velocity;
      std::vector<std::uint8_t> in_cloud(nodes.n, 0);
      double                    m_all = 0, m_fast = 0;
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          double s, radius, e_r[3];
          axial(&nodes.x[3 * i], s, radius, e_r);
          double va = 0, vr = 0, v2 = 0;
          for (unsigned int d = 0; d < 3; ++d)
            {
              const double v = nodes.v[3 * i + d];
              va += v * dir[d];
              vr += v * e_r[d];
              v2 += v * v;
            }
          m_all += nodes.mass[i];
          if (v2 > 1.21 * V * V)
            m_fast += nodes.mass[i];
          if (!(s > s_rear) || !(va > 0.1 * V))
            continue;
          const double m = nodes.mass[i];
          in_cloud[i]    = 1;
          r.mass += m;
          r.kinetic += 0.5 * m * v2;
          position.emplace_back(s - s_rear, m);
          axial_velocity.emplace_back(va, m);
          radial_velocity.emplace_back(vr, m);
        }
      r.fast_fraction   = m_all > 0 ? m_fast / m_all : 0.;
      r.leading_edge    = quantile(position, 0.99);
      r.axial_velocity  = quantile(axial_velocity, 0.99);
      r.radial_velocity = quantile(radial_velocity, 0.99);
      double molten     = 0;
      for (unsigned int k = 0; k < particle_nodes.size(); ++k)
        {
          const unsigned int i = particle_nodes[k];
          if (!in_cloud[i])
            continue;
          ++r.particles;
          const unsigned int b = nodes.body[i];
          if (k < temperatures.size() && b < melting.size() && melting[b] > 0 &&
              temperatures[k] >= melting[b])
            molten += nodes.mass[i];
        }
      r.molten_fraction = r.mass > 0 ? molten / r.mass : 0.;
      // The hole: the innermost node of the bumper's unfailed elements
      // that stay in the plate (within a thickness of it, slower than V/10).
      const double thickness = s_rear - s_front;
      double       r_min     = std::numeric_limits<double>::max();
      for (unsigned int e = 0; e < el.n; ++e)
        {
          if (el.body[e] != bumper || (!el.failed.empty() && el.failed[e]))
            continue;
          double s_c = 0, v_c = 0;
          for (const unsigned int i : el.nodes[e])
            for (unsigned int d = 0; d < 3; ++d)
              {
                s_c += 0.25 * (nodes.x[3 * i + d] - point[d]) * dir[d];
                v_c += 0.25 * nodes.v[3 * i + d] * dir[d];
              }
          if (s_c < s_front - thickness || s_c > s_rear + thickness ||
              std::abs(v_c) > 0.1 * V)
            continue;
          for (const unsigned int i : el.nodes[e])
            {
              double s, radius, e_r[3];
              axial(&nodes.x[3 * i], s, radius, e_r);
              r_min = std::min(r_min, radius);
            }
        }
      r.hole_diameter =
        r_min < std::numeric_limits<double>::max() ? 2 * r_min : 0.;
      return r;
    }

    double
    CloudMeter::leading_edge_speed() const
    {
      std::vector<const CloudMeasurement *> with;
      for (const auto &m : series)
        if (m.mass > 0)
          with.push_back(&m);
      if (with.size() < 4)
        return 0;
      double st = 0, sy = 0, stt = 0, sty = 0, n = 0;
      for (std::size_t k = with.size() / 2; k < with.size(); ++k)
        {
          const double t = with[k]->time, y = with[k]->leading_edge;
          st += t;
          sy += y;
          stt += t * t;
          sty += t * y;
          ++n;
        }
      const double d = n * stt - st * st;
      return d != 0 ? (n * sty - st * sy) / d : 0.;
    }
  } // namespace Output
} // namespace shatter
