#pragma once
// What a contact remembers between steps (its history) and what it reports to the analysis tools.
#include "core/vec3.h"

namespace airgrain {

struct ContactState {
  Vec3 shear{};   // accumulated tangential displacement (Mindlin spring), frame of the first grain
  double age = 0; // time in contact [s]; 0 while apart
  double theta = 0;   // rate-and-state variable [s] (unused by the other friction laws)
  double fn = 0;      // last normal force magnitude [N]
  double ft = 0;      // last tangential force magnitude [N]
  Vec3 ft_vec{};      // last tangential force on the first grain [N]
  double overlap = 0; // last overlap [m]
  int sliding = 0;    // 1 when |F_t| reached mu_c |F_n| in the last step
  bool touching() const { return age > 0; }
};

} // namespace airgrain
