#pragma once
// Elastic-plastic rolling springs (granular/rolling_spring.h) on an explicit list of grain pairs,
// for small systems whose contacts are known in advance (the bead chain of vms_chain/). The
// neighbour-list kernels of DemSystem keep their 64-byte contact history, which has no room for
// the spring's torque; this class keeps it per listed pair instead and is called from
// DemSystem::force_hook at every force evaluation (after the contact, wall and fluid forces):
//   DemSystem sys(...); PairRollingSprings springs(pairs);
//   sys.force_hook = [&](DemSystem& s) { springs.apply(s); };
// A pair whose overlap delta = r_i + r_j - |x_i - x_j| is <= 0 carries no torque and its spring is
// reset (a contact that opens forgets its rolling history, as the tangential spring does).
#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "granular/rolling_spring.h"

namespace airgrain {

class DemSystem;

struct RollingSpringPair {
  std::int64_t id_i = -1, id_j = -1; // grain ids
  double stiffness = 0;              // k_r [N m / rad]
  // Cap: M_max = limit when limit > 0; else limit_coefficient a F_n with the Hertz a = sqrt(R*
  // delta) and F_n = (4/3) E* sqrt(R*) delta^(3/2) of the current overlap when limit_coefficient
  // > 0 (1/3: the lift-off of a tilted flat punch, vms_chain/hertz.h); else no cap.
  double limit = 0;
  double limit_coefficient = 0;
  double e_eff = 0; // E* for the Hertz cap [Pa]
};

class PairRollingSprings {
public:
  explicit PairRollingSprings(std::vector<RollingSpringPair> pairs);
  // Advances every spring by sys.history_step() with the current rotation rates and adds the
  // torques to sys.particles.torque (M on i, -M on j). Grains not present are an error.
  void apply(DemSystem& sys);

  const std::vector<RollingSpringPair>& pairs() const { return pairs_; }
  const std::vector<Vec3>& torques() const { return m_; } // on grain i of each pair [N m]
  bool limited(std::size_t k) const { return limited_[k] != 0; }
  bool any_limited() const;
  // Energy held by the springs, sum |M|^2 / (2 k_r) [J].
  double stored_energy() const;

private:
  std::vector<RollingSpringPair> pairs_;
  std::vector<Vec3> m_;
  std::vector<char> limited_;
  std::vector<std::size_t> index_i_, index_j_; // cached grain indices (checked by id)
};

} // namespace airgrain
