/**
 * @file
 * Fragment statistics: fragments are the connected components of the
 * remaining mesh (elements joined through shared faces of elements that are
 * neither failed nor fully cracked, State::Elements::broken) plus the single
 * particles and the loose nodes (every element around them broken, but not
 * all eroded: debris still held by cracked material).  A mesh node belongs
 * to the fragment of its lowest-numbered unbroken element, so the fragment
 * masses add up to the total mass exactly.
 */
#ifndef shatter_particles_fragments_h
#define shatter_particles_fragments_h

#include <shatter/state/state.h>

#include <cstdint>
#include <vector>

namespace shatter
{
  namespace Particles
  {
    struct FragmentStatistics
    {
      unsigned int n_fragments      = 0; ///< mesh pieces + particles
      unsigned int n_mesh_fragments = 0;
      unsigned int n_particles      = 0;
      /** Nodes whose elements are all broken, not (yet) particles. */
      unsigned int n_loose_nodes = 0;
      /** Nodes of the scene (particles included). */
      unsigned int n_nodes    = 0;
      double       total_mass = 0; ///< [kg]
      /** Mass of the largest fragment over the total mass [-]. */
      double largest_fraction = 0;
      /**
       * Exponent b of the cumulative distribution N(>= m) ~ m^-b, fitted by
       * least squares in log-log over all fragments (0 with fewer than 3
       * distinct masses).
       */
      double exponent = 0;
      /** Fragment masses, largest first [kg]. */
      std::vector<double> masses;
      /** What each of @p masses is: 'm' a mesh fragment, 'p' a particle,
       *  'n' a loose node (its elements all broken). */
      std::vector<char> kinds;

      /** Mass fraction of the k-th largest fragment (0 past the last). */
      double
      fraction(const unsigned int k) const
      {
        return k < masses.size() && total_mass > 0 ? masses[k] / total_mass :
                                                     0.;
      }
      /** Fraction of the nodes that are particles [-]. */
      double
      particle_fraction() const
      {
        return n_nodes > 0 ? double(n_particles) / n_nodes : 0.;
      }
      /** Mass fraction in the fragments of at least @p f of the total
       *  mass [-]. */
      double
      mass_fraction_above(const double f) const
      {
        double m_above = 0;
        for (const double m : masses)
          if (m >= f * total_mass)
            m_above += m;
        return total_mass > 0 ? m_above / total_mass : 0.;
      }
      /** Fragments of at least @p f of the total mass. */
      unsigned int
      count_above(const double f) const
      {
        unsigned int n = 0;
        for (const double m : masses)
          n += (m >= f * total_mass);
        return n;
      }

      /** Checkpoints (shatter/base/archive.h). */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &n_fragments &n_mesh_fragments &n_particles &n_loose_nodes &n_nodes
          &total_mass &largest_fraction &exponent &masses &kinds;
      }
    };

    class FragmentAnalysis
    {
    public:
      explicit FragmentAnalysis(const State::State &state);

      /** Statistics of the current state; @p particle flags per node. */
      FragmentStatistics
      compute(const State::State              &state,
              const std::vector<std::uint8_t> &particle) const;

    private:
      /** Per element face (4 e + f): the element across it, or -1. */
      std::vector<int> face_neighbour;
    };
  } // namespace Particles
} // namespace shatter

#endif
