#include "core/progress.h"

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace airgrain {

bool ProgressDisplay::stderr_is_terminal() {
  return isatty(fileno(stderr)) != 0;
}

ProgressDisplay::ProgressDisplay(bool enabled, std::int64_t total_steps, std::int64_t first_step)
    : enabled_(enabled && stderr_is_terminal()), total_(total_steps), first_(first_step) {}

std::string format_duration(double s) {
  char buf[64];
  if (s < 0 || !std::isfinite(s)) return "--"; // int(inf) below would be undefined
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(s / 60), int(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", int(s / 3600), (int(s) % 3600) / 60);
  return buf;
}

void ProgressDisplay::update(std::int64_t step, double sim_time, std::size_t n_particles) {
  if (!enabled_) return;
  if (step % 64 != 0 && step != total_) return; // keep the clock query rare
  const double now = clock_.seconds();
  if (now - last_draw_ < interval_ && step != total_) return;
  last_draw_ = now;
  const double done = static_cast<double>(step - first_);
  const double rate = now > 0 ? done / now : 0.0;
  const double left = rate > 0 ? (total_ - step) / rate : -1.0;
  const double frac = total_ > 0 ? double(step) / double(total_) : 1.0;
  std::fprintf(stderr,
               "\r[%5.1f%%] t = %.6e s  step %lld/%lld  %.3g steps/s  %.3g particle-steps/s  "
               "left %s   ",
               100.0 * frac, sim_time, static_cast<long long>(step), static_cast<long long>(total_),
               rate, rate * double(n_particles), format_duration(left).c_str());
  std::fflush(stderr);
}

void ProgressDisplay::finish() {
  if (enabled_) std::fprintf(stderr, "\n");
}

} // namespace airgrain
