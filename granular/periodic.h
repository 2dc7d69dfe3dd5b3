#pragma once
// Periodic boundaries by ghost copies (the halo mechanism a distributed run uses): translational
// along any of x, y, z (box [lo, hi)), or rotational about the z axis (an annular sector of angle
// Theta, polar angle in [0, Theta)). Ghosts are rebuilt with the neighbour list and moved with
// their owners every step; forces on ghosts are folded back onto the owners.
#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "granular/particles.h"

namespace airgrain {

class PeriodicBoundaries {
public:
  bool periodic[3] = {false, false, false};
  Vec3 lo{}, hi{};
  bool rotational = false;
  double sector_angle = 0; // Theta [rad]

  bool any() const { return periodic[0] || periodic[1] || periodic[2] || rotational; }

  // Transform codes: translation shifts s_d in {-1, 0, 1}, rotation count m in {-1, 0, 1}.
  static std::int32_t encode(int sx, int sy, int sz, int m) {
    return (sx + 1) + 3 * (sy + 1) + 9 * (sz + 1) + 27 * (m + 1);
  }
  static void decode(std::int32_t c, int& sx, int& sy, int& sz, int& m) {
    sx = c % 3 - 1;
    sy = (c / 3) % 3 - 1;
    sz = (c / 9) % 3 - 1;
    m = (c / 27) % 3 - 1;
  }
  static int rotation_count(std::int32_t c) { return (c / 27) % 3 - 1; }

  Vec3 apply_position(std::int32_t code, const Vec3& x) const;
  Vec3 apply_vector(std::int32_t code, const Vec3& v) const; // velocities, forces
  Vec3 inverse_vector(std::int32_t code, const Vec3& v) const;
  Vec3 rotate(const Vec3& v, int m) const; // by m Theta about z

  // Brings owned grains back into the primary domain; wraps[i] gets the rotation count applied
  // (velocities and spins are rotated with the positions).
  void wrap(Particles& p, std::vector<std::int8_t>& wraps) const;
  // Appends ghost copies of every grain within `cutoff` of a periodic boundary.
  void make_ghosts(Particles& p, double cutoff) const;
  // Moves ghosts with their owners.
  void update_ghosts(Particles& p) const;
  // Adds ghost forces and torques to their owners.
  void fold_ghost_forces(Particles& p) const;
};

} // namespace airgrain
