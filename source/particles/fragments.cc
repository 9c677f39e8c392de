#include <shatter/particles/fragments.h>
#include <shatter/state/setup.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

using namespace dealii;

namespace shatter
{
  namespace Particles
  {
    FragmentAnalysis::FragmentAnalysis(const State::State &state)
      : face_neighbour(State::face_neighbours(state.elements))
    {}

    FragmentStatistics
    FragmentAnalysis::compute(const State::State              &state,
                              const std::vector<std::uint8_t> &particle) const
    {
      const auto &el     = state.elements;
      const auto &nodes  = state.nodes;
      auto        active = [&](const unsigned int e) { return !el.broken(e); };
      // Union-find over the unfailed elements through shared faces.
      std::vector<unsigned int> parent(el.n);
      std::iota(parent.begin(), parent.end(), 0u);
      auto find = [&](unsigned int a) {
        while (parent[a] != a)
          a = parent[a] = parent[parent[a]];
        return a;
      };
      for (unsigned int e = 0; e < el.n; ++e)
        if (active(e))
          for (unsigned int f = 0; f < 4; ++f)
            {
              const int nb = face_neighbour[4 * e + f];
              if (nb >= 0 && active(nb))
                {
                  const unsigned int a = find(e), b = find(nb);
                  if (a != b)
                    parent[std::max(a, b)] = std::min(a, b);
                }
            }
      FragmentStatistics s;
      s.n_nodes = nodes.n;
      std::vector<double> mass_of_root(el.n, 0.);
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          const double m = nodes.mass[i];
          s.total_mass += m;
          if (!particle.empty() && particle[i])
            {
              s.masses.push_back(m);
              s.kinds.push_back('p');
              ++s.n_particles;
              continue;
            }
          unsigned int owner = el.n;
          for (unsigned int q = nodes.slot_offset[i];
               q < nodes.slot_offset[i + 1];
               ++q)
            {
              const unsigned int e = nodes.slots[q] / 4;
              if (active(e))
                owner = std::min(owner, e);
            }
          if (owner < el.n)
            mass_of_root[find(owner)] += m;
          else if (m > 0)
            {
              // A node whose elements are all broken (or without elements):
              // its own piece.
              s.masses.push_back(m);
              s.kinds.push_back('n');
              ++s.n_loose_nodes;
            }
        }
      for (unsigned int e = 0; e < el.n; ++e)
        if (active(e) && find(e) == e)
          {
            s.masses.push_back(mass_of_root[e]);
            s.kinds.push_back('m');
            ++s.n_mesh_fragments;
          }
      s.n_fragments = s.masses.size();
      {
        std::vector<unsigned int> order(s.masses.size());
        std::iota(order.begin(), order.end(), 0u);
        std::stable_sort(order.begin(),
                         order.end(),
                         [&](unsigned int a, unsigned int b) {
                           return s.masses[a] > s.masses[b];
                         });
        std::vector<double> masses(order.size());
        std::vector<char>   kinds(order.size());
        for (unsigned int k = 0; k < order.size(); ++k)
          {
            masses[k] = s.masses[order[k]];
            kinds[k]  = s.kinds[order[k]];
          }
        s.masses.swap(masses);
        s.kinds.swap(kinds);
      }
      if (!s.masses.empty() && s.total_mass > 0)
        s.largest_fraction = s.masses.front() / s.total_mass;
      // Least-squares slope of log N(>= m) against log m.
      double       sx = 0, sy = 0, sxx = 0, sxy = 0;
      unsigned int n = 0;
      for (unsigned int k = 0; k < s.masses.size(); ++k)
        if (s.masses[k] > 0 &&
            (k + 1 == s.masses.size() || s.masses[k + 1] < s.masses[k]))
          {
            const double x = std::log(s.masses[k]), y = std::log(k + 1.);
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            ++n;
          }
      if (n >= 3 && n * sxx - sx * sx > 0)
        s.exponent = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
      return s;
    }
  } // namespace Particles
} // namespace shatter
