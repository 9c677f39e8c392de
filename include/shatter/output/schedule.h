/**
 * @file
 * The one schedule of a run's outputs: frames, history rows, probes,
 * checkpoints and the progress line are observers, each with its own
 * interval and its place in the step, run by one Schedule.  The intervals
 * are read here from the Output subsection (OutputParameters); the work is
 * attached by whoever owns it (the simulator, a component), as LAMMPS's
 * fixes attach to the phases of its Verlet loop (src/fix.h, src/verlet.cpp).
 */
#ifndef shatter_output_schedule_h
#define shatter_output_schedule_h

#include <shatter/output/output_parameters.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace shatter
{
  namespace Output
  {
    /** The moment of the run an observer sees. */
    struct Moment
    {
      /** Simulated time [s]. */
      double time = 0;
      /** Steps done. */
      unsigned int step = 0;
      /** Wall clock [s] (any origin; only differences are used). */
      double wall = 0;
    };

    /**
     * Where in a step an observer runs: before the step's node pass (the
     * state at t, velocities at t - dt/2), after its node pass (the step's
     * energy balance, before t moves on), after the whole step (the state
     * at t + dt).
     */
    enum class Phase
    {
      before_step,
      after_kick,
      after_step
    };

    /**
     * How often an observer runs: every @p steps steps (step % steps ==
     * 0), every @p time seconds of simulated time (the first at @p time,
     * then on the grid k time, a step that jumps over grid points runs it
     * once), every @p wall seconds of wall time since it last ran.  Zero:
     * not by that clock; an observer with several clocks runs when any is
     * due.
     */
    struct Interval
    {
      unsigned int steps = 0;
      double       time  = 0;
      double       wall  = 0;
    };

    /** One output with its interval and its work. */
    class Observer
    {
    public:
      using Work = std::function<void(const Moment &)>;

      /** @p timer_section: the TimerOutput section its work is timed in
       *  (empty: the step's own). */
      Observer(std::string name,
               Phase       phase,
               Interval    every,
               Work        work,
               std::string timer_section = "");

      const std::string &
      name() const
      {
        return name_;
      }
      Phase
      phase() const
      {
        return phase_;
      }
      const std::string &
      timer_section() const
      {
        return timer_section_;
      }
      const Interval &
      interval() const
      {
        return every;
      }

      /** Whether it is due at @p m; a due observer's time and wall clocks
       *  move on. */
      bool
      due(const Moment &m);

      /** Run its work (whether due or not). */
      void
      observe(const Moment &m) const
      {
        work(m);
      }

      /** Start the wall clock at @p wall (the start of a run's loop). */
      void
      start(const double wall)
      {
        last_wall = wall;
      }

      /** The wall clock restarts when the work ran for another reason
       *  (a checkpoint written on a signal). */
      void
      ran_at(const double wall)
      {
        last_wall = wall;
      }

      /** The next time the time clock is due [s]. */
      double
      next_time() const
      {
        return next_time_;
      }

      /** Set the time clock's next time (a restart) [s]. */
      void
      set_next_time(const double t)
      {
        next_time_ = t;
      }

    private:
      std::string name_;
      Phase       phase_;
      Interval    every;
      Work        work;
      std::string timer_section_;
      double      next_time_ = 0;
      double      last_wall  = 0;
    };

    /**
     * The observers of a run, in the order they were added (within a
     * phase they run in that order).
     */
    class Schedule
    {
    public:
      /** Times a piece of work in a timer section: (section, work). */
      using Timing =
        std::function<void(const std::string &, const std::function<void()> &)>;

      /** The intervals of the outputs the Output subsection schedules:
       *  "frames" (Frame interval), "history" and "probes" (History
       *  interval), "checkpoint" (Checkpoint interval and Checkpoint wall
       *  interval), "progress" (Progress interval). */
      static Interval
      interval_of(const std::string &name, const OutputParameters &params);

      /** Add an observer named as in interval_of() with the interval the
       *  Output subsection gives it; an interval with no clock set adds
       *  nothing. */
      void
      add(const std::string      &name,
          const OutputParameters &params,
          Phase                   phase,
          Observer::Work          work,
          const std::string      &timer_section = "");

      /** Add an observer with its own interval. */
      void
      add(Observer observer);

      /** Run the observers of @p phase due at @p m; @p timing times those
       *  with a timer section.  Returns the wall seconds their work took
       *  (measured by @p clock). */
      double
      run(Phase                          phase,
          const Moment                  &m,
          const Timing                  &timing,
          const std::function<double()> &clock);

      /** Start every wall clock at @p wall. */
      void
      start(const double wall);

      /** The observer @p name, or nullptr. */
      Observer *
      find(const std::string &name);

      /** The checkpoint's part: the frames' next time only.  The other
       *  clocks count steps or wall time, and a restart may change the
       *  Output subsection (and with it the list of observers). */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        Observer *frames = find("frames");
        double    next   = frames ? frames->next_time() : 0.;
        ar       &next;
        if (frames)
          frames->set_next_time(next);
      }

    private:
      std::vector<Observer> observers;
    };
  } // namespace Output
} // namespace shatter

#endif
