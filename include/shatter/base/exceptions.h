/**
 * @file
 * Exceptions of shatter that are meant for the user: they carry a complete,
 * human-readable message (file, entry, accepted values) and nothing else.
 */
#ifndef shatter_base_exceptions_h
#define shatter_base_exceptions_h

#include <deal.II/base/exceptions.h>

#include <string>

namespace shatter
{
  /**
   * An error in the user's input (parameter file, mesh file, command line).
   * The message is complete; no stack trace or source location is added
   * when it is printed by the driver.
   */
  DeclException1(ExcInput, std::string, << arg1);

  /**
   * The simulation state became unphysical (NaN, inverted element, energy
   * error past its bound).  The message names the element or node, the time
   * and the cause, and which parameter to look at.
   */
  DeclException1(ExcBlowUp, std::string, << arg1);

  /**
   * The run was interrupted (SIGINT, SIGTERM) and stopped after a complete
   * step with a checkpoint; the message says how to resume.
   */
  DeclException1(ExcInterrupted, std::string, << arg1);

  /**
   * Return the user-facing text of an exception: for deal.II exceptions the
   * "additional information" only, for others what().
   */
  std::string
  message_of(const std::exception &e);
} // namespace shatter

#endif
