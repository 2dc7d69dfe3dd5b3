#pragma once
// Half Verlet neighbour list built with linked cells (cell edge >= 2 r_max + skin), in CSR form,
// with the contact history of each listed pair. Rebuilt when a grain moved more than skin/2 since
// the last build; the history of touching pairs is carried across rebuilds by the ids of the two
// grains.
#include <cstdint>
#include <vector>

#include "granular/contact_state.h"
#include "granular/particles.h"
#include "granular/periodic.h"

namespace airgrain {

class NeighborList {
public:
  // Pairs of grain i (owned): partner[first[i]] ... partner[first[i+1]-1] (owned with larger index,
  // or ghosts whose owner has a larger id).
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> partner;
  std::vector<ContactState> state;
  std::vector<Vec3> x_at_build; // owned grains' positions at the last build
  double skin = 0;
  std::int64_t builds = 0;

  struct Record;
  // Builds the list. `old` is the canonical history taken (with records()) before the periodic wrap
  // and the new ghosts; `wraps` the rotation counts the wrap applied to each owned grain (empty
  // when none). `new_contact_theta` initialises the rate-and-state variable of new contacts.
  void build(const Particles& p, const PeriodicBoundaries& pbc, double skin,
             const std::vector<std::int8_t>& wraps, double new_contact_theta,
             std::vector<Record> old);
  bool needs_rebuild(const Particles& p) const;
  std::size_t n_pairs() const { return partner.size(); }

  // Canonical history records (lower id first, shear in that grain's frame) for checkpoints,
  // and their reinstatement before the next build.
  struct Record {
    std::int64_t id_lo, id_hi;
    ContactState state;
  };
  std::vector<Record> records(const Particles& p, const PeriodicBoundaries& pbc) const;
};

} // namespace airgrain
