/**
 * @file
 * summary.json, the figures of a run for scripts, tests and the paper's
 * Table 1: the run's own figures (RunFigures), then one section per part
 * of the run (fragments, time steps, energy, mesh, bodies, timers; the
 * step components write their own keys into root()), assembled with
 * jsoncpp and written atomically.
 */
#ifndef shatter_time_summary_h
#define shatter_time_summary_h

#include <deal.II/base/timer.h>

#include <shatter/output/writer.h>
#include <shatter/particles/fragments.h>
#include <shatter/state/setup.h>
#include <shatter/state/state.h>
#include <shatter/time/energy.h>
#include <shatter/time/time_step.h>

#include <json/json.h>

#include <string>
#include <vector>

namespace shatter
{
  namespace Time
  {
    /** What a run did and what it cost: the log's last lines and the
     *  summary's top level and Table 1, from one set of numbers. */
    struct RunFigures
    {
      std::string  scene;
      std::string  resolution;
      unsigned int threads = 0;
      unsigned int steps   = 0;
      /** Steps of this run (a restart continues the count). */
      unsigned int steps_this_run = 0;
      double       end_time       = 0;
      /** Wall time of the step loop, and of its outputs and node pass [s]. */
      double wall_seconds = 0, output_seconds = 0, node_pass_seconds = 0;
      /** CPU time of the process (user and system) [s]. */
      double       cpu_seconds = 0;
      unsigned int cells = 0, vertices = 0, particles = 0, frames = 0;
      double       frame_interval = 0;

      /** Element cycles per second of wall time without output. */
      double
      element_cycles_per_second() const;
      /** The paper's Table 1 line. */
      std::string
      table1_line() const;
    };

    class Summary
    {
    public:
      explicit Summary(const RunFigures &run);

      /** The document, for the step components' own keys. */
      Json::Value &
      root()
      {
        return j;
      }

      void
      add_fragments(const Particles::FragmentStatistics &f);
      /** Section debris_cloud: the last frame's measurements of @p cloud
       *  (Output/Debris cloud, bumper @p bumper). */
      void
      add_debris_cloud(const Output::CloudMeter &cloud,
                       const std::string        &bumper);
      void
      add_probes(const std::vector<Output::Probe> &probes);
      /** What limited the steps, the extreme steps, the mass scaling. */
      void
      add_time_steps(const TimeStepControl &time_step,
                     const double           added_mass_fraction);
      /** The energy balance and the mass (initial: the sum of @p mass). */
      void
      add_energy(const EnergyAccount &account, const std::vector<double> &mass);
      /** Mesh quality and the set-up's warnings. */
      void
      add_setup(const State::Setup &setup);
      /** Per body: volume, bounding box, maxima of speed and stresses
       *  (and of the hydrodynamic state when it has one). */
      void
      add_bodies(const State::State &state, const State::Setup &setup);
      void
      add_timers(const dealii::TimerOutput &timer);
      /** Peak resident memory of the process [MB]. */
      void
      add_peak_memory();

      /** @p directory/summary.json, atomically. */
      void
      write(const std::string &directory) const;

    private:
      Json::Value j;
    };

    /** Peak resident memory of the process [MB] (VmHWM), 0 if unknown. */
    double
    peak_memory_mb();

    /** User plus system CPU time of the process so far [s]. */
    double
    process_cpu_seconds();
  } // namespace Time
} // namespace shatter

#endif
