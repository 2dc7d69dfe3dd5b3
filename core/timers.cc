#include "core/timers.h"

#include <cstdio>

namespace airgrain {

int TimerTable::add(const std::string& name, Kind kind, const std::string& description) {
  const int existing = find(name);
  if (existing >= 0) return existing;
  entries_.push_back(Entry{name, description, kind, 0.0, 0});
  return static_cast<int>(entries_.size()) - 1;
}

int TimerTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].name == name) return static_cast<int>(i);
  return -1;
}

void TimerTable::reset_times() {
  for (auto& e : entries_) {
    e.seconds = 0;
    e.calls = 0;
  }
}

std::string TimerTable::report(double wall_seconds) const {
  std::string out;
  char line[256];
  for (Kind kind : {Kind::effect, Kind::phase}) {
    out += kind == Kind::effect ? "active effects (share of wall time):\n"
                                : "phases (share of wall time):\n";
    for (const auto& e : entries_) {
      if (e.kind != kind || e.calls == 0) continue;
      std::snprintf(line, sizeof line, "  %-28s %10.3f s  %6.2f %%\n", e.name.c_str(), e.seconds,
                    wall_seconds > 0 ? 100.0 * e.seconds / wall_seconds : 0.0);
      out += line;
    }
  }
  return out;
}

} // namespace airgrain
