#include <shatter/base/exceptions.h>
#include <shatter/base/format.h>
#include <shatter/state/diagnostics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

using namespace dealii;

namespace shatter
{
  namespace State
  {
    using Format::number;

    std::string
    describe_element(const State       &state,
                     const Setup       &setup,
                     const unsigned int e)
    {
      if (e >= state.elements.n)
        return "no element (contact, particles or the motion limit)";
      const auto &el   = state.elements;
      const auto &body = setup.bodies[el.body[e]];
      double      c[3] = {0, 0, 0};
      for (const auto n : el.nodes[e])
        for (unsigned int d = 0; d < 3; ++d)
          c[d] += 0.25 * state.nodes.x[3 * n + d];
      const auto cell =
        std::find(body.cell_to_element.begin(), body.cell_to_element.end(), e) -
        body.cell_to_element.begin();
      return "element " + std::to_string(e) + " (body " + body.name +
             ", cell " + std::to_string(cell) + ", at " + number(c[0]) + ", " +
             number(c[1]) + ", " + number(c[2]) + " m)";
    }

    std::string
    hot_spots(const State                     &state,
              const Setup                     &setup,
              const std::vector<std::uint8_t> *is_particle)
    {
      std::ostringstream m;
      const auto        &nodes = state.nodes;
      const auto        &el    = state.elements;
      unsigned int       fast  = 0;
      double             v2    = -1;
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          const double w = nodes.v[3 * i] * nodes.v[3 * i] +
                           nodes.v[3 * i + 1] * nodes.v[3 * i + 1] +
                           nodes.v[3 * i + 2] * nodes.v[3 * i + 2];
          if (w > v2)
            {
              v2   = w;
              fast = i;
            }
        }
      m << " The fastest node is " << fast << " (body "
        << setup.bodies[nodes.body[fast]].name << ", at "
        << number(nodes.x[3 * fast]) << ", " << number(nodes.x[3 * fast + 1])
        << ", " << number(nodes.x[3 * fast + 2]) << " m, speed "
        << number(std::sqrt(v2)) << " m/s"
        << (is_particle && (*is_particle)[fast] ? ", a particle" : "") << ").";
      if (!el.energy.empty())
        {
          unsigned int hot   = 0;
          double       e_max = -1;
          for (unsigned int e = 0; e < el.n; ++e)
            if ((el.failed.empty() || !el.failed[e]) &&
                std::abs(el.energy[e]) > e_max)
              {
                e_max = std::abs(el.energy[e]);
                hot   = e;
              }
          m << " The largest specific internal energy is "
            << number(el.energy[hot]) << " J/kg in "
            << describe_element(state, setup, hot) << ": pressure "
            << number(el.pressure[hot]) << " Pa, volume ratio "
            << number(el.jacobian[hot]) << ".";
        }
      return m.str();
    }

    void
    check_bodies_against_planes(const Scene::SceneParameters &scene,
                                const std::string            &file_name,
                                const State                  &state,
                                Setup                        &setup)
    {
      const auto &nodes = state.nodes;
      for (const auto &plane : scene.rigid_planes)
        for (unsigned int b = 0; b < setup.bodies.size(); ++b)
          {
            const auto  &body    = setup.bodies[b];
            double       highest = -std::numeric_limits<double>::max();
            double       deepest = 0;
            unsigned int behind = 0, deepest_node = body.node_begin;
            for (unsigned int i = body.node_begin; i < body.node_end; ++i)
              {
                double d = 0;
                for (unsigned int k = 0; k < 3; ++k)
                  d += (nodes.x[3 * i + k] - plane.point[k]) * plane.normal[k];
                highest = std::max(highest, d);
                if (d < 0)
                  {
                    ++behind;
                    if (d < deepest)
                      {
                        deepest      = d;
                        deepest_node = i;
                      }
                  }
              }
            if (body.node_end == body.node_begin)
              continue;
            const std::string at = number(nodes.x[3 * deepest_node]) + ", " +
                                   number(nodes.x[3 * deepest_node + 1]) +
                                   ", " +
                                   number(nodes.x[3 * deepest_node + 2]) + " m";
            AssertThrow(highest >= 0,
                        ExcInput(
                          file_name + ": Body " + body.name +
                          " lies wholly behind Rigid plane " + plane.name +
                          " (outside the scene's domain; its node at " + at +
                          " is " + number(-deepest) +
                          " m behind it): check the body's Translation "
                          "and the plane's Point and Normal (which points "
                          "towards the bodies)"));
            if (behind > 0)
              setup.warnings.push_back(
                file_name + ": " + std::to_string(behind) + " nodes of Body " +
                body.name + " start behind Rigid plane " + plane.name +
                " (deepest " + number(-deepest) + " m, at " + at +
                "); that penetration is ignored (the contact acts on its growth)");
          }
    }
  } // namespace State
} // namespace shatter
