/**
 * @file
 * Numbers in messages and logs: one formatting rule for the simulator's
 * lines, its error messages and the summary's text.
 */
#ifndef shatter_base_format_h
#define shatter_base_format_h

#include <iomanip>
#include <sstream>
#include <string>

namespace shatter
{
  namespace Format
  {
    /** @p x with @p digits significant digits (the stream's default
     *  notation: 0.0015, 2.5e+07). */
    inline std::string
    number(const double x, const int digits = 4)
    {
      std::ostringstream s;
      s << std::setprecision(digits) << x;
      return s.str();
    }
  } // namespace Format
} // namespace shatter

#endif
