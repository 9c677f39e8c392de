#include <shatter/time/simulation_parameters.h>

#include <cmath>
#include <cstdlib>

using namespace dealii;

namespace shatter
{
  namespace Time
  {
    void
    SimulationParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Simulation");
      prm.declare_entry("End time",
                        "",
                        Patterns::Anything(),
                        "Simulated end time [s], > 0. Required.");
      prm.declare_entry("Time step safety factor",
                        "0.9",
                        Patterns::Double(),
                        "Factor on the stable (critical) time step, "
                        "0 < factor <= 1 for a stable run (LS-DYNA TSSFAC).");
      prm.declare_entry("Stable time step",
                        "global",
                        Patterns::Selection("element|global"),
                        "element: the element-by-element bound 2 / max omega_e "
                        "(Irons' theorem; LS-DYNA, OpenRadioss). global: the "
                        "assembled mesh's highest frequency, estimated by "
                        "Lanczos iteration on M^-1 K with the current geometry "
                        "and tangent (Abaqus/Explicit's global estimator), "
                        "repeated every 'Global estimate interval' steps; in "
                        "between it follows the element bound down, and it is "
                        "never below it (doc/theory.md 5).");
      prm.declare_entry("Global estimate interval",
                        "100",
                        Patterns::Integer(1),
                        "Steps between two global estimates of the stable "
                        "step (Stable time step = global) [-].");
      prm.declare_entry("Global step guard",
                        "0.005",
                        Patterns::Double(0),
                        "Stable time step = global: when the relative energy "
                        "error grows by more than this over 100 steps, the "
                        "run falls back to the element bound for good, with "
                        "a line in the log and global_time_step/guard_* in "
                        "summary.json (an instability the estimate did not "
                        "see stops growing instead of stopping the run) [-]. "
                        "0: never.");
      prm.declare_entry("Global step guard rollback",
                        "true",
                        Patterns::Bool(),
                        "When the global step's guard fires, the run goes "
                        "back to a copy of its state taken in memory before "
                        "the energy error began to grow (at least 100 steps "
                        "earlier) and continues from there on the element "
                        "bound, so that the mode the estimate missed is not "
                        "carried on (csv files, frames and the log are cut "
                        "back with it).  The copies cost the memory of two "
                        "states and at most 0.5 % of the run time; false: fall "
                        "back from where the guard fired.");
      prm.declare_entry("Maximum time step",
                        "0",
                        Patterns::Double(0),
                        "Upper bound on the time step [s]; 0: none.");
      prm.declare_entry("Erosion time step ratio",
                        "0",
                        Patterns::Double(0, 1),
                        "Erosion by time step (LS-DYNA ERODE with DTMIN): an "
                        "element of a material that can fail (hydrodynamic "
                        "model) whose stable step falls below this fraction "
                        "of the initial stable step fails and is removed, as "
                        "by its damage (crushed elements of a hypervelocity "
                        "impact). 0: off [-].");
      prm.declare_entry("Erosion volume ratio",
                        "0",
                        Patterns::Double(0, 1),
                        "Erosion by compression: an element of a material "
                        "that can fail compressed below this volume ratio J = "
                        "V/V0 fails (a crushed element near the singularity "
                        "of the linear Hugoniot, J = (s-1)/s). 0: off [-].");
      prm.declare_entry("Mass scaling time step",
                        "0",
                        Patterns::Double(0),
                        "Selective mass scaling (LS-DYNA DT2MS < 0): at the "
                        "start, the density of every element whose stable "
                        "step times 'Time step safety factor' is below this "
                        "[s] is raised until it reaches it (slivers, small "
                        "elements of a curved rim); the added mass is "
                        "reported. 0: none.");
      prm.declare_entry("Maximum number of steps",
                        "0",
                        Patterns::Integer(0),
                        "Stop after this many steps; 0: no limit.");
      prm.declare_entry("Output directory",
                        "output",
                        Patterns::FileName(),
                        "Directory for frames, history, probes and summary.");
      prm.declare_entry(
        "Memory limit",
        "0",
        Patterns::Double(0),
        "Refuse, before meshing, a scene whose meshes are "
        "estimated to need more memory than this [bytes]; 0: the "
        "memory available on this machine (MemAvailable in "
        "/proc/meminfo).");
      prm.declare_entry("Maximum energy error",
                        "0.5",
                        Patterns::Double(0),
                        "Stop with a diagnostic when the relative energy "
                        "error (see doc/user-guide.md) exceeds this [-].");
      prm.leave_subsection();
    }

    void
    SimulationParameters::parse_parameters(ParameterHandler            &prm,
                                           const Parameters::InputFile &input)
    {
      prm.enter_subsection("Simulation");
      const std::string e = prm.get("End time");
      try
        {
          end_time = e.empty() ? -1 : Utilities::string_to_double(e);
        }
      catch (...)
        {
          end_time = -1;
        }
      if (!(end_time > 0) || !std::isfinite(end_time))
        Parameters::throw_entry_error(
          input,
          "Simulation",
          "End time",
          "required; accepted: a finite time > 0 [s]");
      time_step_factor = prm.get_double("Time step safety factor");
      if (!(time_step_factor > 0))
        Parameters::throw_entry_error(input,
                                      "Simulation",
                                      "Time step safety factor",
                                      "must be > 0 (accepted: 0 < factor <= "
                                      "1; above 1 the run is unstable)");
      global_stable_step         = prm.get("Stable time step") == "global";
      global_estimate_interval   = prm.get_integer("Global estimate interval");
      global_step_guard          = prm.get_double("Global step guard");
      global_step_guard_rollback = prm.get_bool("Global step guard rollback");
      maximum_time_step          = prm.get_double("Maximum time step");
      mass_scaling_time_step     = prm.get_double("Mass scaling time step");
      erosion_time_step_ratio    = prm.get_double("Erosion time step ratio");
      erosion_volume_ratio       = prm.get_double("Erosion volume ratio");
      maximum_steps              = prm.get_integer("Maximum number of steps");
      output_directory           = Utilities::trim(prm.get("Output directory"));
      // An empty name wrote history.csv, log.txt and probes.csv into '/'.
      {
        std::string d = output_directory;
        while (d.size() > 1 && d.back() == '/')
          d.pop_back();
        const char *home = std::getenv("HOME");
        if (d.empty() || d == "/" ||
            (home && (d == home || d == std::string(home) + "/")))
          Parameters::throw_entry_error(
            input,
            "Simulation",
            "Output directory",
            "'" + output_directory +
              "' is empty, the root or the home folder; "
              "accepted: a folder of its own for this run's "
              "outputs, e.g. output/NAME");
      }
      maximum_energy_error = prm.get_double("Maximum energy error");
      memory_limit         = prm.get_double("Memory limit");
      prm.leave_subsection();
    }
  } // namespace Time
} // namespace shatter
