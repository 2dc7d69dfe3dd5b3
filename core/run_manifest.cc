#include "core/run_manifest.h"

#include <unistd.h>

namespace airgrain {

std::string host_name() {
  char buf[256] = "unknown";
  gethostname(buf, sizeof buf - 1);
  buf[sizeof buf - 1] = '\0';
  return buf;
}

void write_time_shares(JsonWriter& j, const TimerTable& timers, double wall) {
  for (const auto kind : {TimerTable::Kind::effect, TimerTable::Kind::phase}) {
    j.begin_array(kind == TimerTable::Kind::effect ? "effects" : "phases");
    for (const auto& e : timers.entries())
      if (e.kind == kind && e.calls > 0) {
        j.begin_object();
        j.value("name", e.name);
        if (kind == TimerTable::Kind::effect) j.value("detail", e.description);
        j.value("seconds", e.seconds);
        j.value("share_of_wall_time", wall > 0 ? e.seconds / wall : 0.0);
        j.end_object();
      }
    j.end_array();
  }
}

} // namespace airgrain
