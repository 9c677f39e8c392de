// The output schedule (output/schedule.h): frames, history rows and
// checkpoints as observers with their own clocks, run by one schedule.
// References, counted independently of the schedule: a run of steps of
// irregular length (dt_k = 1e-6 (1 + 0.9 sin k)) over [0, 1e-3] s, with
// a frame every 5e-5 s, a history row every 7 steps and a checkpoint every
// 0.25 s of a fake wall clock that advances 0.01 s per step:
// - frames: one after each step that reaches or passes a point of the
//   grid k 5e-5 s not yet passed (a step over two points runs it once);
// - history: the steps n (counted before the step moves on) with n % 7 == 0;
// - checkpoints: one each time more than 0.25 s of wall time passed since
//   the last (a checkpoint written for another reason restarts that clock);
// - order within a phase: the order of adding; an observer with no clock
//   is not added; the frames' clock survives a checkpoint (serialize).

#include <shatter/base/archive.h>
#include <shatter/output/schedule.h>

#include <algorithm>
#include <cmath>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  Output::OutputParameters p;
  p.frame_interval           = 5e-5;
  p.history_interval         = 7;
  p.checkpoint_interval      = 0;
  p.checkpoint_wall_interval = 0.25;
  p.progress_interval        = 0;

  Output::Schedule         schedule;
  std::vector<std::string> order;
  unsigned int             frames = 0, rows = 0, checkpoints = 0;
  schedule.add("history",
               p,
               Output::Phase::after_kick,
               [&](const Output::Moment &) {
                 ++rows;
                 order.push_back("history");
               });
  schedule.add("frames",
               p,
               Output::Phase::after_step,
               [&](const Output::Moment &) {
                 ++frames;
                 order.push_back("frames");
               });
  schedule.add("checkpoint",
               p,
               Output::Phase::after_step,
               [&](const Output::Moment &) {
                 ++checkpoints;
                 order.push_back("checkpoint");
               });
  // An observer of its own, on the frames' clock, added last.
  Output::Interval every_frame;
  every_frame.time = 5e-5;
  schedule.add(Output::Observer("second frame output",
                                Output::Phase::after_step,
                                every_frame,
                                [&](const Output::Moment &) {
                                  order.push_back("second");
                                }));
  schedule.add("progress", p, Output::Phase::after_step, [](auto &) {});
  AssertThrow(schedule.find("progress") == nullptr,
              ExcMessage("an observer with no clock was added"));

  const auto timing = [](const std::string &, const std::function<void()> &w) {
    w();
  };
  double     wall  = 0;
  const auto clock = [&wall]() { return wall; };
  schedule.start(0);

  // The independent count.
  unsigned int ref_frames = 0, ref_rows = 0, ref_checkpoints = 0;
  double       next_grid = 5e-5, last_checkpoint = 0;
  double       t        = 0;
  unsigned int n        = 0;
  bool         ordered  = true;
  unsigned int both_due = 0;
  while (t < 1e-3)
    {
      const double dt = 1e-6 * (1 + 0.9 * std::sin(n));
      order.clear();
      schedule.run(Output::Phase::after_kick, {t, n, wall}, timing, clock);
      ref_rows += (n % 7 == 0);
      t += dt;
      ++n;
      wall += 0.01;
      schedule.run(Output::Phase::after_step, {t, n, wall}, timing, clock);
      if (t >= next_grid)
        {
          ++ref_frames;
          while (next_grid <= t)
            next_grid += 5e-5;
        }
      const bool checkpoint = wall - last_checkpoint > 0.25;
      if (checkpoint)
        {
          ++ref_checkpoints;
          last_checkpoint = wall;
        }
      // Frames before the checkpoint when both are due (the adding order).
      const auto f = std::find(order.begin(), order.end(), "frames");
      const auto c = std::find(order.begin(), order.end(), "second");
      if (f != order.end() && c != order.end())
        {
          ++both_due;
          ordered = ordered && f < c;
        }
      // A checkpoint for another reason at step 500 restarts its clock.
      if (n == 500)
        {
          schedule.find("checkpoint")->ran_at(wall);
          last_checkpoint = wall;
        }
    }
  deallog << "steps: " << n << std::endl;
  check_relative("frames", frames, ref_frames, 1e-12);
  check_relative("history rows", rows, ref_rows, 1e-12);
  check_relative("checkpoints", checkpoints, ref_checkpoints, 1e-12);
  AssertThrow(ordered && both_due > 0,
              ExcMessage("observers ran out of order"));
  deallog << "steps with both frame outputs: " << both_due
          << ", in the order of adding: yes" << std::endl;
  // A frame for every grid point up to t, less the ones a step jumped.
  check_below("frames / (t_end / interval)",
              std::abs(frames / (t / 5e-5) - 1),
              0.05);

  // The frames' clock survives a checkpoint.
  Checkpoint::OArchive out;
  schedule.serialize(out);
  Output::Schedule restored;
  restored.add("frames", p, Output::Phase::after_step, [](auto &) {});
  Checkpoint::IArchive in(out.bytes(), "schedule");
  restored.serialize(in);
  check_relative("frames' next time after a restart",
                 restored.find("frames")->next_time(),
                 schedule.find("frames")->next_time(),
                 1e-15);
}
