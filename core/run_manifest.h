#pragma once
// Pieces every run.json shares (DESIGN.md §5): the host name and the active effects and phases
// with their share of the wall time (entries never timed are left out: a disabled effect does
// not appear and costs nothing).
#include <string>

#include "core/json_writer.h"
#include "core/timers.h"

namespace airgrain {

std::string host_name();
// Writes the arrays "effects" and "phases": {name, detail (effects), seconds, share_of_wall_time}.
void write_time_shares(JsonWriter& j, const TimerTable& timers, double wall_seconds);

} // namespace airgrain
