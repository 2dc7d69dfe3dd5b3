#pragma once
// The checkpoint and snapshot files of a run directory (DESIGN.md §5): a run writes
// checkpoints/checkpoint_<counter>.h5 (zero-padded, so that the name orders them) and keeps the
// latest few; `--restart DIR` continues from the newest one, keeps the snapshots written up to
// its time and removes later ones, so that the continued run writes the same files as an
// uninterrupted one.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace airgrain {

// The newest checkpoints/checkpoint_*.h5 under `dir` (a checkpoints folder); "" if none.
std::string latest_checkpoint(const std::string& dir);

// Removes all but the `keep` newest checkpoint_*.h5 of the folder `dir`.
void keep_latest_checkpoints(const std::string& dir, std::size_t keep);

// The snapshot files `prefix`*.h5 of the folder `dir` whose attribute `time` is at most t_ck, as
// (time, file name) in name order; the later ones (beyond the checkpoint a restart continues
// from) are removed.
std::vector<std::pair<double, std::string>> snapshots_up_to(const std::string& dir,
                                                            const std::string& prefix, double t_ck);

} // namespace airgrain
