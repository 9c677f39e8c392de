/**
 * @file
 * Wall-clock seconds for the timings a run reports (summary.json, the log):
 * one monotonic clock for every part that times itself.
 */
#ifndef shatter_base_wall_clock_h
#define shatter_base_wall_clock_h

#include <chrono>

namespace shatter
{
  namespace WallClock
  {
    /** Seconds of a monotonic clock (differences are wall time) [s]. */
    inline double
    now()
    {
      return std::chrono::duration<double>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
    }
  } // namespace WallClock
} // namespace shatter

#endif
