#pragma once
// One particle snapshot of a run directory, RUN_DIR/snapshots/particles_NNNNNN.h5 (DESIGN.md §5):
// attribute `time`; datasets /id (int64), /position, /velocity, /angular_velocity, /force (N × 3),
// /radius, optionally /mass; the contact network under /contacts/ (granular/contact_network.h).
// Reading checks every dataset the analyses need and names the one that is missing or
// inconsistent (InputError → exit 2).
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/vec3.h"
#include "granular/contact_network.h"

namespace airgrain::analysis {

struct Snapshot {
  std::string path;
  double time = 0;
  std::vector<std::int64_t> id;
  std::vector<Vec3> position, velocity, angular_velocity, force;
  std::vector<double> radius;
  std::vector<double> mass; // empty unless the file has /mass
  bool has_contacts = false;
  ContactNetwork contacts;
  std::unordered_map<std::int64_t, std::size_t> row; // id → index

  std::size_t size() const { return id.size(); }
  // Rebuilds `row` from `id`; throws InputError on a repeated id.
  void index_ids();
  // m_i: /mass when present, else ρ (4/3) π r³.
  std::vector<double> masses(double density) const;
};

// Throws InputError(path, dataset, ...) on an unreadable file or a missing/mismatched dataset.
Snapshot read_snapshot(const std::string& path, bool need_contacts = false);

// Writes the same layout (used by tests and by tools that make synthetic runs).
void write_snapshot(const Snapshot& s, const std::string& path);

} // namespace airgrain::analysis
