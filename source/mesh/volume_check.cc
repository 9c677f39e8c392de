#include <shatter/mesh/volume_check.h>

#include <cmath>
#include <cstdint>

using namespace dealii;

namespace shatter
{
  namespace Mesh
  {
    SampledVolume
    sampled_volume(const Function<3> &f,
                   const Point<3>    &lower,
                   const Point<3>    &upper,
                   const double       relative_tolerance)
    {
      SampledVolume result;
      for (unsigned int n = 64; n <= 256; n *= 2)
        {
          const Tensor<1, 3> size = upper - lower;
          const double cell = size[0] * size[1] * size[2] / (double(n) * n * n);
          // A small linear congruential generator: the same samples on
          // every machine.
          std::uint64_t state  = 0x9E3779B97F4A7C15ull;
          auto          random = [&state]() {
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            return double(state >> 11) * (1.0 / 9007199254740992.0);
          };
          double inside = 0, differ = 0;
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < n; ++j)
              for (unsigned int k = 0; k < n; ++k)
                {
                  int s[2];
                  for (unsigned int q = 0; q < 2; ++q)
                    {
                      const Point<3> p(lower[0] + (i + random()) * size[0] / n,
                                       lower[1] + (j + random()) * size[1] / n,
                                       lower[2] + (k + random()) * size[2] / n);
                      s[q] = f.value(p) < 0;
                    }
                  inside += 0.5 * (s[0] + s[1]);
                  differ += s[0] != s[1];
                }
          result.volume         = inside * cell;
          result.standard_error = 0.5 * std::sqrt(differ) * cell;
          result.cells_per_axis = n;
          if (result.standard_error < relative_tolerance * result.volume)
            break;
        }
      return result;
    }
  } // namespace Mesh
} // namespace shatter
