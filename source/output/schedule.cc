#include <shatter/output/schedule.h>

#include <utility>

namespace shatter
{
  namespace Output
  {
    Observer::Observer(std::string    name,
                       const Phase    phase,
                       const Interval every,
                       Work           work,
                       std::string    timer_section)
      : name_(std::move(name))
      , phase_(phase)
      , every(every)
      , work(std::move(work))
      , timer_section_(std::move(timer_section))
      , next_time_(every.time)
    {}

    bool
    Observer::due(const Moment &m)
    {
      bool fire = every.steps > 0 && m.step % every.steps == 0;
      if (every.time > 0 && m.time >= next_time_)
        {
          // The grid k * time: a step over several points runs it once.
          while (next_time_ <= m.time)
            next_time_ += every.time;
          fire = true;
        }
      if (every.wall > 0 && m.wall - last_wall > every.wall)
        fire = true;
      if (fire)
        last_wall = m.wall;
      return fire;
    }

    Interval
    Schedule::interval_of(const std::string &name, const OutputParameters &p)
    {
      Interval i;
      if (name == "frames")
        i.time = p.frame_interval;
      else if (name == "history" || name == "probes")
        i.steps = p.history_interval;
      else if (name == "checkpoint")
        {
          i.steps = p.checkpoint_interval;
          i.wall  = p.checkpoint_wall_interval;
        }
      else if (name == "progress")
        i.wall = p.progress_interval;
      return i;
    }

    void
    Schedule::add(const std::string      &name,
                  const OutputParameters &params,
                  const Phase             phase,
                  Observer::Work          work,
                  const std::string      &timer_section)
    {
      const Interval i = interval_of(name, params);
      if (i.steps > 0 || i.time > 0 || i.wall > 0)
        add(Observer(name, phase, i, std::move(work), timer_section));
    }

    void
    Schedule::add(Observer observer)
    {
      observers.push_back(std::move(observer));
    }

    double
    Schedule::run(const Phase                    phase,
                  const Moment                  &m,
                  const Timing                  &timing,
                  const std::function<double()> &clock)
    {
      double spent = 0;
      for (auto &o : observers)
        if (o.phase() == phase && o.due(m))
          {
            const double start = clock();
            if (o.timer_section().empty())
              o.observe(m);
            else
              timing(o.timer_section(), [&]() { o.observe(m); });
            spent += clock() - start;
          }
      return spent;
    }

    void
    Schedule::start(const double wall)
    {
      for (auto &o : observers)
        o.start(wall);
    }

    Observer *
    Schedule::find(const std::string &name)
    {
      for (auto &o : observers)
        if (o.name() == name)
          return &o;
      return nullptr;
    }
  } // namespace Output
} // namespace shatter
