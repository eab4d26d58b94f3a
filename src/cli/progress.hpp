// One updating status line on stderr while a simulation runs:
//   t = 123.5 / 300 s   41.2%   8,214 steps/s   ETA 0:14
// At most ~10 redraws per second; the wall clock is read only every `check_every` steps so that
// a fast simulation does not pay for it. clear() erases the line (call it before printing
// anything else to stderr, and at the end).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>

namespace iapf::cli {

class Progress {
 public:
  /// enabled = false makes every call a no-op. duration: the scenario's time.duration [s].
  Progress(bool enabled, double duration, std::FILE* out = stderr);

  /// Called after every simulated step; cheap unless a redraw is due.
  void update(double sim_time, std::size_t steps) {
    if (!enabled_ || ++since_check_ < check_every_) return;
    since_check_ = 0;
    redraw_if_due(sim_time, steps);
  }
  void clear();

  /// True when stderr is a terminal (the default for showing progress).
  static bool stderr_is_terminal();

 private:
  using Clock = std::chrono::steady_clock;
  void redraw_if_due(double sim_time, std::size_t steps);

  bool enabled_;
  double duration_;
  std::FILE* out_;
  Clock::time_point start_, last_draw_;
  std::size_t check_every_ = 16;
  std::size_t since_check_ = 0;
  std::size_t last_steps_ = 0;
  bool drawn_ = false;
};

}  // namespace iapf::cli
