#pragma once
// Two-way coupling of the coarse air (air_solver.h) with the DEM grains (DESIGN.md §3.4):
//  - the air fraction phi_a of Eq. (7) from the grains through a smooth weighting Psi: a Gaussian
//    of standard deviation `kernel_width` (cut at 3 widths, at least one cell), normalized on the
//    grid nodes so that each grain's weights sum to one (solid volume and momentum are conserved
//    exactly); the same weights interpolate the air velocity, pressure gradient and vorticity to
//    the grain and spread the grain's reaction back;
//  - drag semi-implicit on both sides: the DEM integrates F = k (u - v) implicitly
//    (granular/fluid_load.h); the air step carries beta (u_g - u) implicitly, and the difference
//    between the impulse the DEM actually delivered and the air's implicit estimate is given to the
//    air at the next step, so the exchanged momentum balances to round-off;
//  - the air steps every K DEM steps (the caller runs dem.run(K) between air steps);
//  - on the cylindrical grid (sector, annulus) each grain sits at (theta, r, z) = (atan2(y, x)
//    wrapped into the periodic range, sqrt(x^2 + y^2), z); Psi is the same Gaussian in physical
//    distance (arc length r dtheta along theta), normalized per direction on the nodes; the weights
//    are divided by each node's own control volume r dtheta dr dz, so that the solid volume and
//    the exchanged momentum stay exact; vectors are converted between Cartesian and (theta, r, z)
//    components with the grain's own polar angle (air_grid.h).
// Forces follow "model A" (Zhou et al. 2010): the grains feel -V_p grad p (which contains buoyancy
// through the hydrostatic part of p) plus drag and lifts; the air feels -phi grad p plus the
// reactions of drag and lifts.
#include <array>
#include <vector>

#include "coupled/air_forces.h"
#include "coupled/air_solver.h"
#include "granular/dem_system.h"

namespace airgrain {

struct AirCouplingSettings {
  DragModel drag = DragModel::gidaspow;
  bool two_way = true;           // false: the air drives the grains, the grains do not act back
  bool pressure_gradient = true; // -V_p grad p
  bool saffman_lift = false;
  bool magnus_lift = false;
  bool air_torque = false;
  bool buoyancy = false;   // -V_p rho_a g_eff, only without the pressure-gradient force
  bool added_mass = false; // C_m rho_a V_p (Du/Dt - dv/dt), explicit (coupled/added_mass.h)
  double kernel_width = 0; // m, Gaussian width of Psi; 0: half the largest cell size
  int interval = 1;        // K: DEM steps per air step
};

// Totals in grid components (Cartesian for the slab; for the cylindrical grid each grain's share in
// the (theta, r, z) components of its own position, which the Psi weights conserve exactly).
struct AirCouplingTotals {
  Vec3 to_air{};    // momentum given to the air by the coupling (N s), all steps
  Vec3 to_grains{}; // drag impulses the DEM delivered plus lift impulses (N s)
  Vec3 pending{};   // the air's implicit drag of the last step, balanced at the next step
};

class AirCoupling {
public:
  AirCoupling(const AirGrid& grid, const AirProperties& props, const AirCouplingSettings& s);

  // Sizes the DEM's fluid load, computes phi from the grains and the first loads.
  void initialize(DemSystem& dem);
  // Restart instead of initialize(): the air's past steps and the totals from a checkpoint
  // (coupled/air_checkpoint.h); the DEM's fluid load is the one its checkpoint restored.
  void resume(DemSystem& dem, const AirSolverState& state, const AirCouplingTotals& totals);
  // One air step of length dt_air = K dt_DEM; the caller then runs K DEM steps.
  AirStepInfo step(DemSystem& dem, double dt_air);

  AirSolver& air() { return air_; }
  const AirSolver& air() const { return air_; }
  const AirCouplingSettings& settings() const { return settings_; }
  const AirCouplingTotals& totals() const { return totals_; }
  // Air fraction interpolated at grain i (after the last step).
  double air_fraction_at(std::size_t i) const { return phi_grain_[i]; }
  // Timers for the phases "air" and "coupling" (optional).
  void attach_timers(TimerTable* t);

private:
  struct Stencil1D {
    int count = 0;
    int index[24];
    double weight[24];
  };
  // stencils_[i * 6 + 2 d + s]: grain i, direction d, s = 0 centres, 1 faces
  void build_stencils(const Particles& p);
  template <class F> void for_nodes(std::size_t i, int c, F&& f) const; // c = -1: cell centres
  // The grain loops run on the DEM's threads (granular/threading.h): gathers per grain block;
  // spreading into `out` through per-block copies added in block order (deterministic for a
  // given thread count). f(i, dst) adds grain i's share into dst[0 .. out.size() - 1].
  template <class F> void for_grains(std::size_t n, F&& f) const;
  template <class F>
  void spread(std::size_t n, const std::vector<std::vector<double>*>& out, F&& f) const;
  void compute_air_fraction(const Particles& p);
  void compute_loads(DemSystem& dem, bool before_step);
  // grid components (cylindrical: theta, r, z at grain i's polar angle) <-> Cartesian
  Vec3 to_grid(std::size_t i, const Vec3& v) const;
  Vec3 to_cartesian(std::size_t i, const Vec3& v) const;
  // sum over the velocity nodes of f V (control volumes with the metric)
  Vec3 volume_integral(const FaceFields& f) const;

  AirSolver air_;
  AirCouplingSettings settings_;
  double kernel_width_ = 0;
  std::vector<Stencil1D> stencils_;
  std::vector<std::array<double, 2>> basis_; // (cos, sin) of each grain's polar angle
  std::vector<double> phi_grain_, k_grain_;
  std::vector<Vec3> lift_, torque_new_;
  FaceFields reaction_;
  AirCouplingTotals totals_;
  TimerTable* timers_ = nullptr;
  int t_air_ = -1, t_coupling_ = -1;
  bool initialized_ = false;
  int threads_ = 1;                 // the DEM's threads
  double dt_air_ = 0;               // the air step of the step in progress
  bool added_mass_history_ = false; // the fluid load holds the velocities of the last air step
};

} // namespace airgrain
