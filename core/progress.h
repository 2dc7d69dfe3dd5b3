#pragma once
// Progress on a terminal: fraction done, simulated time, steps/s, particle-steps/s and time left.
// Silent when stderr is not a terminal (logs, CI) or when --quiet is given.
#include <cstdint>
#include <string>

#include "core/timers.h"

namespace airgrain {

class ProgressDisplay {
public:
  ProgressDisplay(bool enabled, std::int64_t total_steps, std::int64_t first_step = 0);
  // Cheap to call every step: redraws at most every `interval` seconds.
  void update(std::int64_t step, double sim_time, std::size_t n_particles);
  void finish();
  bool enabled() const { return enabled_; }
  static bool stderr_is_terminal();

private:
  bool enabled_;
  std::int64_t total_, first_;
  Stopwatch clock_;
  double last_draw_ = -1.0;
  double interval_ = 0.5;
};

std::string format_duration(double seconds);

} // namespace airgrain
