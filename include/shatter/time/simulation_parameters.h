/**
 * @file
 * Subsection "Simulation": end time, time step control, output directory.
 */
#ifndef shatter_time_simulation_parameters_h
#define shatter_time_simulation_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <shatter/base/parameters.h>

namespace shatter
{
  namespace Time
  {
    struct SimulationParameters
    {
      /** End time [s]. */
      double end_time;
      /** Safety factor on the stable time step (LS-DYNA's TSSFAC). */
      double time_step_factor;
      /** Upper bound on the time step [s]; 0: none. */
      double maximum_time_step;
      /** Stable time step = global: the Lanczos estimate of the mesh's
       *  highest frequency (time/global_step.h), else the element bound. */
      bool         global_stable_step       = true;
      unsigned int global_estimate_interval = 100;
      /** Growth of the energy error over 100 steps that makes a run on the
       *  global step fall back to the element bound; 0: never. */
      double global_step_guard = 0.005;
      /** Go back to a copy of the state from before the growth when the
       *  guard fires (in memory). */
      bool global_step_guard_rollback = true;
      /** Selective mass scaling target step [s]; 0: none. */
      double mass_scaling_time_step = 0;
      /** Erosion by time step: fraction of the initial step; 0: off. */
      double erosion_time_step_ratio = 0;
      /** Erosion by compression: volume ratio; 0: off. */
      double erosion_volume_ratio = 0;
      /** Stop after this many steps; 0: no limit. */
      unsigned int maximum_steps;
      /** Output directory, relative to the working directory. */
      std::string output_directory;
      /** Largest relative energy error before the run is stopped. */
      double maximum_energy_error;
      /** Pre-flight memory limit [bytes]; 0: MemAvailable. */
      double memory_limit = 0;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input);
    };
  } // namespace Time
} // namespace shatter

#endif
