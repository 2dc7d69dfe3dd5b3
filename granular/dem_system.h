#pragma once
// The DEM engine shared by every simulator: grains, walls, periodic images, neighbour list and the
// velocity-Verlet time loop with the contact laws and friction law chosen at set-up (templates, so
// the inner loops do not branch on options).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/time_function.h"
#include "core/timers.h"
#include "granular/contact_laws.h"
#include "granular/fluid_load.h"
#include "granular/friction_laws.h"
#include "granular/material.h"
#include "granular/neighbor_list.h"
#include "granular/particles.h"
#include "granular/periodic.h"
#include "granular/restitution.h"
#include "granular/walls.h"

namespace airgrain {

// How the Coulomb limit applies to the tangential force: to spring + dashpot together (physical
// Coulomb, as LAMMPS) or to the spring alone (LIGGGHTS 3.x, for side-by-side comparisons).
enum class TangentialCap { total, liggghts };

struct DemSettings {
  double dt = 1e-6;
  Vec3 gravity{0, 0, -9.81};
  // Vertical displacement z_f(t) of the cell frame in the lab: in the cell frame every grain feels
  // g_eff(t) = g - z_f''(t) e_z (for z_f = A sin wt: g + A w^2 sin(wt) e_z, DESIGN.md §3.2).
  TimeFunction frame_motion;
  bool gravity_on = true;
  bool grain_contacts = true; // false: grains do not see each other (no neighbour search)

  NormalModel normal_model = NormalModel::hertz;
  FrictionModel friction_model = FrictionModel::velocity_weakening;
  Material grain_material = Material::glass_beads();
  Material wall_material = Material::glass_beads();
  double linear_kn = 1e4;      // N/m, linear spring-dashpot grain-grain
  double linear_kn_wall = 1e4; // N/m, grain-wall
  double kt_over_kn = 2.0 / 7.0;
  bool limit_normal_force = true;
  bool tangential_damping = true;
  TangentialCap tangential_cap = TangentialCap::total;
  // exact: beta calibrated so a head-on collision rebounds at e; liggghts: Tsuji's formula as in
  // LIGGGHTS (for side-by-side comparisons), see granular/restitution.h.
  RestitutionMapping restitution_mapping = RestitutionMapping::exact;
  CoulombFriction coulomb{};
  VelocityWeakeningFriction velocity_weakening{};
  RateStateFriction rate_state{};
  double new_contact_theta = 1e-3; // s, rate-and-state state of a fresh contact (= Dc/V0 default)
  bool rolling_resistance = false;
  double rolling_friction = 0.0; // mu_r, constant-torque model: |M_r| = mu_r R* F_n
  double skin = 0;               // m; 0: 0.3 * smallest diameter
  // Reorder grains along space at every neighbour build (granular/spatial_sort.h): the fast path.
  // Off reproduces the input order (the plain reference path of the agreement test).
  bool spatial_sort = true;
  // Threads for the force and integration loops (granular/threading.h); 0: all available.
  int threads = 1;
};

// Instantaneous diagnostics, updated every step at negligible cost.
struct DemDiagnostics {
  double max_overlap_ratio = 0; // max delta / (2 min(r_i, r_j)) over contacts this step
  std::int64_t max_overlap_id = -1;
  std::size_t n_contacts = 0;
  std::size_t n_wall_contacts = 0;
};

class DemSystem {
public:
  using ForceFn = void (*)(DemSystem&);
  explicit DemSystem(const DemSettings& s);

  Particles particles;
  std::vector<Wall> walls;
  PeriodicBoundaries periodic;
  NeighborList neighbors;
  // Grain-wall contact candidates of each wall: the grains within r + skin of it at the last
  // neighbour build (sorted by grain index), with their histories. Sparse, so walls cost in
  // proportion to the grains near them, not to all grains.
  struct WallList {
    std::vector<std::uint32_t> grain;
    std::vector<ContactState> state;
    Vec3 offset_at_build{};
  };
  std::vector<WallList> wall_lists;
  DemSettings settings;
  DemDiagnostics diagnostics;
  // Fluid forces on the owned grains (indexed like particles, kept in step with any reordering);
  // set by a fluid solver with fluid.resize(n_local), empty for dry runs.
  FluidLoad fluid;
  // Optional extra loads, called at the end of every force evaluation (set-up included) with the
  // contact, wall, gravity and fluid forces in place; it may add to particles.f and .torque (e.g.
  // granular/pair_rolling_springs.h). Empty by default: nothing is called.
  std::function<void(DemSystem&)> force_hook;

  double time = 0;
  std::int64_t step_count = 0;

  // Optional accounting: when set, each phase/effect adds its wall time.
  void attach_timers(TimerTable* t);

  // Builds neighbours and computes forces at the current state; call once before stepping (or
  // after changing grains/walls). `keep_forces` uses the stored f/torque (restart) instead.
  void setup(bool keep_forces = false);
  void step();
  void run(std::int64_t n) {
    for (std::int64_t k = 0; k < n; ++k) step();
  }
  // Forces a neighbour rebuild at the current state (used at checkpoints for bit-identical
  // restart).
  void rebuild_neighbors();

  Vec3 effective_gravity(double t) const;
  double kinetic_energy() const; // translational
  double rotational_energy() const;
  double gravitational_energy(double z_ref = 0) const; // with the constant g only
  Vec3 momentum() const;
  // Sum of forces grains exert on wall w at the last step (N).
  const std::vector<Vec3>& wall_forces() const { return wall_force_; }
  double cutoff() const;
  double min_radius() const;
  double max_radius() const;

  // Contact history records for checkpoints and their reinstatement.
  std::vector<NeighborList::Record> contact_records() const {
    return neighbors.records(particles, periodic);
  }
  void set_contact_records(std::vector<NeighborList::Record> r) {
    restart_records_ = std::move(r);
    restart_records_set_ = true;
  }

  // Wall histories by grain id (touching contacts only), for checkpoints and reordering.
  struct WallRecord {
    std::uint32_t wall = 0;
    std::int64_t id = -1;
    ContactState state;
  };
  std::vector<WallRecord> wall_records() const;
  void set_wall_records(std::vector<WallRecord> r) {
    restart_wall_records_ = std::move(r);
    restart_wall_records_set_ = true;
  }
  // History of grain i (owned index) on wall w; nullptr when i is not a candidate of w.
  const ContactState* wall_contact(std::size_t w, std::size_t i) const;

  std::string describe_models() const;
  // Time by which contact histories advance in the current force evaluation (dt; 0 at set-up).
  double history_step() const { return history_step_ < 0 ? settings.dt : history_step_; }
  // The damping constant in use (set by setup()).
  double beta() const { return beta_; }

  // Threads in use (settings.threads resolved at set-up).
  int threads() const { return int(thread_blocks_.size()) - 1; }

  // Scratch of the threaded pair and wall kernels (granular/dem_system.cc).
  struct Deferred {
    std::uint32_t j;
    Vec3 f, t;
  };
  struct Tally {
    double max_ratio = 0;
    std::int64_t max_id = -1;
    std::size_t contacts = 0;
  };

private:
  template <class, class, bool, bool> friend struct Kernels;
  void compute_forces();
  void balance_threads();
  void initial_integrate();
  void final_integrate();
  void rebuild();
  void build_list(std::vector<NeighborList::Record> recs, std::vector<WallRecord> wall_recs);
  void build_wall_lists(std::vector<WallRecord> recs);
  void sort_grains();
  bool walls_moved_beyond_skin() const;

  ForceFn pair_kernel_ = nullptr;
  void (*wall_fn_)(DemSystem&, std::vector<Vec3>&) = nullptr;
  TimerTable dummy_timers_;
  std::vector<Vec3> wall_force_;
  std::vector<std::int8_t> wraps_;
  std::vector<NeighborList::Record> restart_records_;
  bool restart_records_set_ = false;
  // Row blocks of the pair list per thread (size threads + 1), balanced by list entries.
  std::vector<std::size_t> thread_blocks_{0, 0};
  std::vector<std::vector<Deferred>> deferred_{1};
  std::vector<Tally> tally_{1};
  std::vector<Vec3> wall_totals_{1};
  std::vector<WallRecord> restart_wall_records_;
  bool restart_wall_records_set_ = false;
  double skin_ = 0;
  double beta_ = 0;
  double history_step_ = -1; // < 0: settings.dt
  TimerTable* timers_ = nullptr;
  int t_neighbor_ = -1, t_pairs_ = -1, t_walls_ = -1, t_integrate_ = -1, t_gravity_ = -1,
      t_periodic_ = -1;
};

} // namespace airgrain
