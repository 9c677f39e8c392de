/**
 * @file
 * The verification cases (../shared/reference/validation-cases.md, cases
 * 1-4, and the energy balance of the integrator) as functions of the mesh
 * resolution and the time-step safety factor.  Each returns what it measured
 * against its independent reference (an analytic solution, a Hugoniot, a
 * published simulation), with the tolerance the test suite asserts at the
 * default resolution, and the cost of the run.  The ctest cases call them at
 * the default resolution; `shatter-validate` (doc/validation.md) runs them at
 * several resolutions and safety factors for the error against run time.
 */
#ifndef shatter_verification_cases_h
#define shatter_verification_cases_h

#include <string>
#include <vector>

namespace shatter
{
  namespace Verification
  {
    /** How to run a case. */
    struct Settings
    {
      /**
       * Factor on every element size of the case (as Scene/Resolutions):
       * 1 is the resolution of the test suite, 0.5 halves the element size.
       */
      double size_factor = 1;
      /** Simulation/Time step safety factor; 0: the case's own (0.9). */
      double time_step_factor = 0;
      /** Simulation/Stable time step (element, global); empty: the
       *  case's own. */
      std::string stable_time_step;
      /** Prefix of the output directories of the runs. */
      std::string directory = "out";
      /** Print the simulator's log. */
      bool verbose = false;
    };

    /** One measured figure against its reference. */
    struct Quantity
    {
      std::string name;
      double      value = 0;
      /** The reference value; for a bound (relative = false) unused. */
      double reference = 0;
      /**
       * Tolerance of the test suite: on the relative error, or the bound
       * on |value| when relative is false.
       */
      double tolerance = 0;
      bool   relative  = true;

      /** |value - reference| / |reference|, or |value| for a bound. */
      double
      error() const;
    };

    /** What a case measured and what it cost. */
    struct Result
    {
      /** Name of the case (elastic_wave, ...). */
      std::string case_name;
      /** Element size of the mesh, (6 V / N)^(1/3): the edge of a cube of
       *  six mean elements [m]. */
      double element_size = 0;
      /** Time-step safety factor used. */
      double       time_step_factor = 0;
      unsigned int elements = 0, nodes = 0, steps = 0;
      /** Wall time of setup (meshing) and time steps [s]. */
      double wall_seconds = 0;
      /** Smallest time step of the run [s]. */
      double min_time_step = 0;
      /** Largest |relative energy error| seen over the run. */
      double max_energy_error = 0;
      /** Lines of context for the log (reference values, sizes). */
      std::vector<std::string> notes;
      std::vector<Quantity>    quantities;
    };

    /**
     * Case 1: elastic wave in a laterally confined steel bar moving at
     * 10 m/s onto a fixed end: plateau stress rho c_p v0, arrival of the
     * front at mid-length (L/2c_p) and reversal of the free end (L/c_p).
     */
    Result
    elastic_wave(const Settings &settings);

    /**
     * Case 2: Hertz impact of a glass sphere at 10 m/s on a rigid plane
     * (@p variant "plane"), the same with the soft penalty ("soft"), or on
     * a deformable block of the same glass ("block"), or two such spheres
     * head-on at -+10 m/s ("spheres", mesh contact between two curved
     * surfaces): contact time and peak force against Hertz, energy
     * error, for the block the balance of the contact forces, for the
     * spheres the restitution (at most 1) and the energy the contact
     * created (below 0.1 % of the impact energy).
     */
    Result
    hertz(const Settings &settings, const std::string &variant);

    /**
     * Case 3: symmetric copper flyer plate at 1000 m/s (strength-free,
     * Mie-Gruneisen): plateau pressure and shock speed against the linear
     * U_s-u_p Hugoniot.
     */
    Result
    flyer_plate(const Settings &settings);

    /**
     * Case 4: Taylor bar, 42CrMo4 at 287 m/s (prm/examples/taylor_bar.prm):
     * final length, impact-face diameter, maximum plastic strain and
     * temperature rise against DynELA / Abaqus.
     */
    Result
    taylor_bar(const Settings &settings);

    /**
     * Energy balance of the explicit integrator: the free vibration of an
     * unsupported elastic steel block (bending velocity field, 3 ms): the
     * largest relative energy error and the change of linear momentum.
     */
    Result
    free_vibration(const Settings &settings);

    /** The names run_case() accepts. */
    std::vector<std::string>
    case_names();

    /**
     * Run the case @p name (elastic_wave, hertz_plane, hertz_soft,
     * hertz_block, flyer_plate, taylor_bar, free_vibration).
     */
    Result
    run_case(const std::string &name, const Settings &settings);
  } // namespace Verification
} // namespace shatter

#endif
