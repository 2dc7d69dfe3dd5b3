#pragma once
// Elastic-plastic spring rolling resistance (the EPSD type of Iwashita & Oda 1998 and of Ai, Chen,
// Rotter & Ooi, Powder Technol. 206 (2011) 269, "model C", without its dashpot): a torque spring
// on the relative rolling rotation of two grains in contact, capped at a limiting torque,
//   M_r <- P_n(M_r) - k_r (omega_rel - (omega_rel . n) n) dt,     |M_r| <= M_max,
// with omega_rel = omega_i - omega_j, n the contact normal (j to i), P_n the projection on the
// tangent plane (the spring follows the contact as the pair turns; projection only shortens it, so
// it never adds energy), M_r the torque on grain i and -M_r the torque on grain j. While
// |M_r| < M_max the work of the pair torques is stored as M_r^2 / (2 k_r) (k_r constant) and
// given back; at the cap the spring is left holding M_max (as the Coulomb cap of the tangential
// spring), the excess rotation is dissipated. Twisting (omega_rel along n) is not resisted.
#include <cmath>

#include "core/vec3.h"

namespace airgrain {

struct RollingSpringLaw {
  double stiffness = 0; // k_r [N m / rad]
  double limit = 0;     // M_max [N m]; <= 0: no cap (purely elastic)
};

// One step of the spring of one contact; returns the torque on grain i (= the new state m).
// `limited` is set when the cap acted.
inline Vec3 rolling_spring_step(Vec3& m, const Vec3& n, const Vec3& omega_rel, double dt,
                                const RollingSpringLaw& law, bool* limited = nullptr) {
  m -= dot(m, n) * n;
  const Vec3 w_roll = omega_rel - dot(omega_rel, n) * n;
  m -= (law.stiffness * dt) * w_roll;
  const double mm = norm(m);
  const bool cap = law.limit > 0 && mm > law.limit;
  if (cap) m *= law.limit / mm;
  if (limited) *limited = cap;
  return m;
}

} // namespace airgrain
