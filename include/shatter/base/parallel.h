/**
 * @file
 * Deterministic parallel loops: the index range is cut into fixed chunks
 * (independent of the thread count), each chunk reduces into its own
 * partial result, and the partials are merged in chunk order.  The result
 * is therefore bitwise the same for any number of threads.
 */
#ifndef shatter_base_parallel_h
#define shatter_base_parallel_h

#include <deal.II/base/parallel.h>

#include <algorithm>
#include <vector>

namespace shatter
{
  namespace Parallel
  {
    /** Items per chunk of the hot loops. */
    constexpr unsigned int chunk_size = 2048;

    /**
     * Run f(begin, end, partial) over [begin, end) in chunks on all threads
     * and return the partials merged in order with Result::merge.
     */
    template <typename Result, typename Function>
    Result
    chunked_reduce(const unsigned int   begin,
                   const unsigned int   end,
                   const Function      &f,
                   std::vector<Result> &partials)
    {
      const unsigned int n_chunks =
        end > begin ? (end - begin + chunk_size - 1) / chunk_size : 0;
      partials.assign(n_chunks, Result());
      dealii::parallel::apply_to_subranges(
        0u,
        n_chunks,
        [&](const unsigned int c_begin, const unsigned int c_end) {
          for (unsigned int c = c_begin; c < c_end; ++c)
            f(begin + c * chunk_size,
              std::min(end, begin + (c + 1) * chunk_size),
              partials[c]);
        },
        1);
      Result r;
      for (const auto &p : partials)
        r.merge(p);
      return r;
    }
  } // namespace Parallel
} // namespace shatter

#endif
