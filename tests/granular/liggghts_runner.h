#pragma once
// Running LIGGGHTS (Debian `liggghts`, LIGGGHTS-PUBLIC 3.8.0) on the scene an airgrain DemSystem
// holds, for cross-checks (tests/granular/liggghts_crosscheck_test.cc) and side-by-side benchmarks
// (DESIGN.md §7). The scene is translated, not approximated: anything LIGGGHTS cannot express the
// same way (another contact or friction law, airgrain's calibrated restitution mapping, moving
// walls, a vibrating frame, rolling resistance, a wall material other than the grains') is refused
// with std::invalid_argument naming the setting. The mapping of every setting is in
// docs/liggghts_crosscheck.md.
//
// Use:
//   if (!liggghts_available()) GTEST_SKIP() << "liggghts is not installed";
//   LiggghtsResult r = run_liggghts(sys, 500);     // sys set up or not; its grains are the input
//   r.final_state().grains ...                      // LIGGGHTS's state after 500 steps, sorted by
//   id r.loop_seconds                                  // LIGGGHTS's own "Loop time" (for
//   benchmarks)
#include <cstdint>
#include <string>
#include <vector>

#include "granular/dem_system.h"
#include "granular/dump_io.h"

namespace airgrain::testing {

struct LiggghtsOptions {
  // Writes a dump every `dump_every` steps (0: only the first and the last step).
  std::int64_t dump_every = 0;
  // Box in the non-periodic directions: the grains' bounding box grown by this many largest
  // diameters on each side (LIGGGHTS shrink-wraps with this as the minimum, boundary 'm').
  double box_padding_diameters = 20;
  // Neighbour skin (m); 0: the skin the DemSystem uses (its setting, or 0.3 * smallest diameter).
  double skin = 0;
  // Commands inserted just before `run` (extra fixes, computes, thermo output).
  std::string extra_commands;
  // Keep the temporary directory (script, data, dumps, log) and report it in LiggghtsResult::dir.
  bool keep_directory = false;
  // The liggghts executable; empty: $AIRGRAIN_LIGGGHTS, else `liggghts` on PATH.
  std::string executable;
  // Parent of the temporary directory; empty: $TMPDIR or /tmp.
  std::string temp_parent;
};

struct LiggghtsResult {
  int exit_code = -1;
  std::string dir;               // the run directory (removed afterwards unless keep_directory)
  std::string script;            // the input script that was run
  std::string log;               // LIGGGHTS's log (log.liggghts)
  double loop_seconds = 0;       // "Loop time of X on 1 procs for N steps"
  std::vector<DumpFrame> frames; // every dump frame in time order, grains sorted by id
  const DumpFrame& final_state() const { return frames.back(); }
};

// Path of the liggghts executable ($AIRGRAIN_LIGGGHTS or `liggghts` on PATH), empty if none.
std::string find_liggghts(const std::string& executable = "");
inline bool liggghts_available() {
  return !find_liggghts().empty();
}

// The LIGGGHTS input script for `sys` run for `steps` steps, reading `data_file` and writing the
// dump `dump_file` (dump every `dump_every` steps; 0 = steps). Throws std::invalid_argument for a
// setting LIGGGHTS cannot reproduce.
std::string liggghts_script(const DemSystem& sys, std::int64_t steps, const std::string& data_file,
                            const std::string& dump_file, const LiggghtsOptions& opt = {});

// Writes the grains of `sys` (positions, velocities, spins, radii, density) as a read_data file and
// the script above into a fresh temporary directory, runs LIGGGHTS there for `steps` steps and
// reads its dumps back. Throws std::runtime_error when LIGGGHTS fails (with the log's tail).
LiggghtsResult run_liggghts(const DemSystem& sys, std::int64_t steps,
                            const LiggghtsOptions& opt = {});

} // namespace airgrain::testing
