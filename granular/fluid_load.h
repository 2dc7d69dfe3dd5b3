#pragma once
// Loads a fluid solver (coupled/, meshfree/) puts on the grains, held constant between its steps.
// Empty arrays mean no coupling: the integrator then runs its plain loops and pays nothing.
//
// Drag F_d = k_i (u_i - v_i) is integrated implicitly in each velocity-Verlet half kick
//   v' = (v + h/m (f + k u)) / (1 + h k/m),   h = dt/2,
// which stays stable for any response time m/k (the Stokes time of a 330 um bead in air is
// ~0.3 s, but dense-bed Ergun drag makes it ~1e-5 s, near the DEM dt). The impulse the drag
// actually delivered, sum of h k (u - v'), is accumulated per grain so the fluid side can take
// back exactly that momentum (two-way coupling conserving total momentum to round-off).
#include <vector>

#include "core/vec3.h"
#include "granular/particles.h"

namespace airgrain {

struct FluidLoad {
  std::vector<Vec3> force;    // N, explicit fluid force (pressure gradient, lift, buoyancy, ...)
  std::vector<Vec3> torque;   // N m, fluid torque
  std::vector<double> drag_k; // N s/m, drag coefficient k_i of F_d = k_i (u_i - v_i)
  std::vector<Vec3> u_fluid;  // m/s, fluid velocity seen by grain i
  std::vector<Vec3> drag_impulse; // N s, drag impulse delivered to grain i since the last reset
  // Added mass (sized only when a fluid solver models it): the fluid and the grain velocity at the
  // grain when the load was last computed (backward differences of the next one), and the
  // added-mass part of `force` (its reaction goes back to the fluid).
  std::vector<Vec3> fluid_velocity_before, grain_velocity_before, added_mass;

  bool active() const { return !force.empty(); }
  bool added_mass_active() const { return !added_mass.empty(); }
  // Sizes every array for n owned grains and zeroes them.
  void resize(std::size_t n) {
    force.assign(n, Vec3{});
    torque.assign(n, Vec3{});
    drag_k.assign(n, 0.0);
    u_fluid.assign(n, Vec3{});
    drag_impulse.assign(n, Vec3{});
  }
  // Sizes the added-mass arrays like the others (call after resize) and zeroes them.
  void enable_added_mass() {
    fluid_velocity_before.assign(force.size(), Vec3{});
    grain_velocity_before.assign(force.size(), Vec3{});
    added_mass.assign(force.size(), Vec3{});
  }
  void clear() { *this = FluidLoad{}; }
  // Follows a reordering of the grains (Particles::permute with the same order).
  void permute(const std::vector<std::size_t>& order) {
    if (!active()) return;
    permute_array(force, order);
    permute_array(torque, order);
    permute_array(drag_k, order);
    permute_array(u_fluid, order);
    permute_array(drag_impulse, order);
    if (added_mass_active()) {
      permute_array(fluid_velocity_before, order);
      permute_array(grain_velocity_before, order);
      permute_array(added_mass, order);
    }
  }
  void reset_impulse() {
    for (auto& j : drag_impulse) j = Vec3{};
  }
};

} // namespace airgrain
