#pragma once
// The static Hertz overlap of a grain of radius r resting on a wall under a normal load F:
//   (4/3) Y* sqrt(r) delta^(3/2) = F  (R* = r on a wall), so tests can start a grain at rest.
#include <cmath>

#include "granular/dem_system.h"

namespace airgrain::testing {
inline double static_wall_overlap(const DemSettings& s, double r, double load) {
  const double y = effective_youngs_modulus(s.grain_material, s.wall_material);
  return std::pow(load / (4.0 / 3.0 * y * std::sqrt(r)), 2.0 / 3.0);
}
} // namespace airgrain::testing
