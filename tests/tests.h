// Helpers of the shatter test suite (deal.II style): the test writes its
// figures to deallog, attached to the file "output" that numdiff compares
// with NAME.output, and asserts its tolerances itself with AssertThrow.
#ifndef shatter_tests_tests_h
#define shatter_tests_tests_h

#include <deal.II/base/logstream.h>

#include <shatter/base/exceptions.h>
#include <shatter/base/parameters.h>
#include <shatter/scene/all_parameters.h>
#include <shatter/time/simulator.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

namespace shatter_tests
{
  inline std::ofstream logfile;

  inline void
  initlog()
  {
    logfile.open("output");
    dealii::deallog.attach(logfile, false);
    dealii::deallog.depth_console(0);
  }

  /** A number with three significant digits (robust in the .output). */
  inline std::string
  fmt(const double x, const int digits = 3)
  {
    std::ostringstream s;
    s << std::setprecision(digits) << x;
    return s.str();
  }

  /**
   * Log "what: computed X, reference Y, relative error < tol" and fail
   * the test if it is not.
   */
  inline void
  check_relative(const std::string &what,
                 const double       value,
                 const double       reference,
                 const double       tolerance)
  {
    const double error = std::abs(value - reference) / std::abs(reference);
    dealii::deallog << what << ": computed " << fmt(value) << ", reference "
                    << fmt(reference) << ", relative error < " << tolerance
                    << ": " << (error < tolerance ? "yes" : "NO") << std::endl;
    AssertThrow(error < tolerance,
                dealii::ExcMessage(what + ": relative error " +
                                   std::to_string(error) + " exceeds " +
                                   std::to_string(tolerance)));
  }

  /** Log "what < bound" for a small quantity and fail if it is not. */
  inline void
  check_below(const std::string &what, const double value, const double bound)
  {
    dealii::deallog << what << " < " << bound << ": "
                    << (std::abs(value) < bound ? "yes" : "NO") << std::endl;
    AssertThrow(std::abs(value) < bound,
                dealii::ExcMessage(what + " = " + std::to_string(value) +
                                   " is not below " + std::to_string(bound)));
  }

  /**
   * The boundary conditions of a box-shaped bar in uniaxial strain on a wall:
   * fixed at z = 0 (boundary id 4), rollers on the four sides (named wall,
   * sides_x, sides_y; list them in Scene/Boundary conditions).
   */
  inline std::string
  confined_bar_on_wall(const std::string &body)
  {
    return "subsection Boundary condition wall\n  set Body = " + body +
           "\n  set Type = fixed\n  set Boundary ids = 4\nend\n"
           "subsection Boundary condition sides_x\n  set Body = " + body +
           "\n  set Type = roller\n  set Boundary ids = 0, 1\n  set Normal = 1, 0, 0\nend\n"
           "subsection Boundary condition sides_y\n  set Body = " + body +
           "\n  set Type = roller\n  set Boundary ids = 2, 3\n  set Normal = 0, 1, 0\nend\n";
  }

  /** Run options of the tests: overwrite the output, print nothing. */
  inline shatter::Time::RunOptions
  quiet_run()
  {
    shatter::Time::RunOptions options;
    options.overwrite = true;
    options.verbose   = false;
    return options;
  }

  /** Parameters from a parameter text (kept alive by the caller). */
  inline shatter::AllParameters
  parameters(const std::string &text, const std::string &name = "test.prm")
  {
    return shatter::AllParameters::read(
      shatter::Parameters::InputFile::from_string(text, name));
  }
} // namespace shatter_tests

#endif
