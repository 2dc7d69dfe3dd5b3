#pragma once
// The floating chain under an air pressure difference (paper Sec. III, Fig. 4 a, e): the reduced
// model of the breakage stage. Each bead is a rigid sphere (translation and rotation); the
// contacts are the Hertz normal law and the Mindlin tangential spring of granular/ capped by
// mu_c of Eq. (1), with the contact modulus either the Hertz one or the one measured on the
// Galerkin bead (BeadContactModel); time stepping is granular/'s velocity Verlet at the paper's
// dt = 5e-8 s. Gravity is off. The air acts as a prescribed pressure load: the lower half of each
// bead sees Delta p above ambient, the upper half ambient, so each bead carries the net force
//   F_air = Delta p * pi R^2  (the projection of the lower hemisphere) along +y.
// The chain axis is x; the ends are supported by rigid flat walls or by two immobile beads.
// Detected: the yield (slip) condition |F_t| = mu_c F_n at any contact, and the breach, the first
// contact that opens (overlap <= 0): its time is the chain lifetime t_chain.
#include <string>
#include <vector>

#include "core/vec3.h"
#include "granular/friction_laws.h"
#include "granular/material.h"

namespace airgrain::chain {

enum class EndSupport { walls, fixed_beads };

struct ChainDynamicsSettings {
  int n_beads = 11;
  double diameter = 330e-6;
  double overlap = 6.6e-8; // delta, the initial overlap of neighbours [m]
  Material material = Material::glass_beads();
  EndSupport supports = EndSupport::fixed_beads;
  double pressure_difference = 20; // Delta p [Pa]
  // Per-bead air force [N] (chain frame, x along the chain); empty: the prescribed load
  // Delta p pi R^2 along +y on every bead. Set from the air flow solved around the chain.
  std::vector<Vec3> air_forces;
  // A time-dependent air load instead (from the time-dependent cross flow): per-bead forces
  // air_force_history[k][bead] at the times air_force_times[k] (ascending), linear in between, the
  // first before and the last after them. Empty: air_forces (constant).
  std::vector<double> air_force_times;
  std::vector<std::vector<Vec3>> air_force_history;
  double dt = 5e-8;
  double end_time = 1e-2;
  double output_interval = 2e-5;
  FrictionModel friction = FrictionModel::velocity_weakening;
  VelocityWeakeningFriction velocity_weakening{};
  CoulombFriction coulomb{};
  double rolling_friction = 0; // mu_r of granular/'s constant-torque rolling resistance
  // Bead rotation: free (rigid spheres, rolling costs nothing) or locked (the limit of contacts
  // whose finite patch resists rolling: the beads only translate, the contacts stick or slip).
  bool lock_rotation = false;
  // Elastic patch (Friction/bead rotation = elastic patch): an elastic-plastic rolling spring
  // (granular/rolling_spring.h) at every bead-bead contact, supports included,
  //   M_r <- M_r - k_r (omega_i - omega_j)_t dt,  |M_r| <= M_max = c a F_n,
  // with k_r = rolling_stiffness_factor (4/3) E* a^3 at the initial overlap (the tilted flat punch
  // held in place, = F_n R* for Hertz; vms_chain/hertz.h, docs/chain.md Sec. 4) and the cap from
  // the current overlap, c = rolling_limit_coefficient (1/3: lift-off of the tilted flat punch;
  // 0: no cap). Not applied to wall supports.
  bool rolling_springs = false;
  double rolling_stiffness_factor = 1;
  double rolling_limit_coefficient = 1.0 / 3.0;
  // Contact modulus relative to Hertz: F_n = modulus_scale (4/3) E* sqrt(R* delta) delta (1 for
  // the rigid-bead Hertz chain; F_FE/F_Hertz at the overlap for the FE-informed chain).
  double modulus_scale = 1.0;
  bool stop_at_breach = true;
  double after_breach = 2e-4; // s simulated past the breach (to see the breach open)
};

struct ChainDynamicsResult {
  bool yielded = false;
  double yield_time = -1; // first time any contact slips [s]
  int yield_contact = -1; // contact k between bead k-1 and k (0: left support, n: right support)
  bool breached = false;
  double chain_lifetime = -1; // t_chain: first time a contact opens [s]
  int breach_contact = -1;
  bool unstable = false; // non-finite state or an overlap above 5 % of sigma
  // elastic patch: the rolling stiffness in use and the first time a rolling spring reached its
  // cap (-1: never)
  double rolling_stiffness = 0;   // k_r [N m / rad]
  double rolling_limit = 0;       // M_max at the initial overlap [N m]
  double rolling_limit_time = -1; // [s]
  double wall_seconds = 0;
  long long steps = 0;
  double dt = 0;
  double initial_contact_force = 0;
  std::vector<double> time;                    // output times [s]
  std::vector<std::vector<Vec3>> displacement; // [output][bead] from the initial position [m]
};

ChainDynamicsResult run_chain_dynamics(const ChainDynamicsSettings& s);

// Stability limit of velocity Verlet for the prestressed chain: the fastest mode of a chain of
// masses m joined by springs k is omega_max = 2 sqrt(k / m) (alternating mode), with k the larger
// of the Hertz normal stiffness k_n = 2 E* a and the Mindlin spring acting on translation and
// rotation together, k_t (1/m + R^2/I) m = 3.5 k_t (I = 2/5 m R^2); Verlet is stable for
// dt < 2 / omega_max = 1 / sqrt(k / m). Evaluated at the initial overlap (the static contacts).
// With rolling springs also the rotational chain of inertias I joined by k_r: dt < 1 / sqrt(k_r/I).
double chain_time_step_limit(const ChainDynamicsSettings& s);

// k_r = rolling_stiffness_factor (4/3) E* a^3 of the elastic patch at the initial overlap, with the
// modulus scale applied [N m / rad].
double chain_rolling_stiffness(const ChainDynamicsSettings& s);

} // namespace airgrain::chain
