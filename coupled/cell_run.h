#pragma once
// airgrain-cell's run: parameters -> scene -> settling -> vibrated time loop with series,
// snapshots, front views, checkpoints, watchdog and progress -> run.json. Returns the process exit
// code.
#include "core/command_line.h"

namespace airgrain {

int run_cell(const CommandLine& cl);

} // namespace airgrain
