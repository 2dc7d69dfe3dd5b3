#pragma once
// The 3D lifetime march's checkpoints (issue #6; docs/chain.md Sec. 8d): a Chain3dMarchState in
// one HDF5 file, written by the run every `checkpoint interval` steps, at the march's end and on
// SIGINT/SIGTERM, and read by `airgrain-chain --restart DIR` to go on where it stopped.
// Layout: attributes for the scalars (the step, the fingerprint, the result's figures),
// datasets for the vectors; the result's per-output series flattened row-major
// ([output][bead][x, y], [output][bead], [output][contact]).
#include <string>

#include "vms_chain/chain_3d_dynamics.h"

namespace airgrain::chain {

// Writes `state` to `path` (created or replaced; the run writes a temporary file and renames it).
void write_march_checkpoint(const std::string& path, const Chain3dMarchState& state);
// Reads a file of write_march_checkpoint; throws std::runtime_error if it is not one (missing
// entries, inconsistent sizes).
Chain3dMarchState read_march_checkpoint(const std::string& path);

} // namespace airgrain::chain
