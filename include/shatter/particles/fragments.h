/**
 * @file
 * Fragment statistics (issue 5): fragments are the connected components of
 * the remaining mesh (elements joined through shared faces of unfailed
 * elements) plus the single particles.  A mesh node belongs to the
 * fragment of its lowest-numbered unfailed element, so the fragment masses
 * add up to the total mass exactly.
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
      double       total_mass       = 0; ///< [kg]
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

      /** Checkpoints (shatter/base/archive.h). */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        ar &n_fragments &n_mesh_fragments &n_particles &total_mass &largest_fraction &
          exponent &masses;
      }
    };

    class FragmentAnalysis
    {
    public:
      explicit FragmentAnalysis(const State::State &state);

      /** Statistics of the current state; @p particle flags per node. */
      FragmentStatistics
      compute(const State::State &state, const std::vector<std::uint8_t> &particle) const;

    private:
      /** Per element face (4 e + f): the element across it, or -1. */
      std::vector<int> face_neighbour;
    };
  } // namespace Particles
} // namespace shatter

#endif
