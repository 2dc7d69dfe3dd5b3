#pragma once
// The coarse air model: volume-averaged incompressible Navier-Stokes, paper Eqs. (8)-(9), in the
// form of Anderson & Jackson (1967) / "model A" of Zhou et al. (2010, J. Fluid Mech. 661, 482):
//   d(phi)/dt + div(phi u) = 0                                                          (8)
//   rho phi (du/dt + u.grad u) = -phi grad p + div(phi mu_eff grad u)
//                                + beta (u_g - u) + f + rho phi g_eff(t)                (9)
// with phi the air fraction, beta (u_g - u) the drag of the grains (beta and beta u_g per unit
// volume, spread from the grains), f the other reaction forces of the grains (lifts) per unit
// volume and mu_eff = mu + rho (C_s Delta)^2 |S| (Smagorinsky 1963, Delta = cube root of the cell
// volume). The viscous term keeps div(phi mu_eff grad u) and drops the transposed gradient (exact
// for constant phi mu_eff, a documented simplification otherwise).
// Discretization (DESIGN.md §3.4): finite volumes on the staggered grid of air_grid.h, central
// differences, BDF2 in time (BDF1 on the first step), convection linearized about the extrapolated
// velocity 2u^n - u^(n-1) and treated implicitly together with viscosity and drag (so a step with
// a Courant number above 1 stays stable), then an incremental pressure correction with the
// variable air fraction:  -div(phi^2/D grad dp) = -(div(phi u*) + d(phi)/dt),
// u = u* - phi/D grad dp,  D = 3 rho phi/(2 dt) + beta  (Guermond, Minev & Shen 2006 for the
// incremental scheme; the drag in D keeps dense beds Darcy-like). p is the gauge pressure p -
// p_atm.
#include <vector>

#include "core/vec3.h"
#include "coupled/air_grid.h"
#include "coupled/air_pressure_poisson.h"

namespace airgrain {

struct AirProperties {
  double density = 1.2;          // kg/m^3 (paper Table II)
  double viscosity = 1.82e-5;    // Pa s (paper Table II)
  double smagorinsky = 0.0;      // C_s; 0: no LES (0.1-0.2 usual, Lilly 1967: 0.17)
  double min_air_fraction = 0.3; // floor on phi keeping close packing well posed
  bool convection = true;
};

struct AirStepInfo {
  int momentum_iterations = 0;
  int pressure_iterations = 0;
  double max_courant = 0;
  double max_divergence_residual = 0; // max |div(phi u) + dphi/dt| after the step, 1/s
};

// Everything a step takes from the past steps besides the coupling input: what a checkpoint stores
// so that a restarted run continues bit for bit (coupled/air_checkpoint.h).
struct AirSolverState {
  FaceFields u, u_old, phi_face, last_drag;
  std::vector<double> p, phi_cell, phi_cell_now, phi_cell_old;
  double dt = 0;
  int steps = 0;
};

class AirSolver {
public:
  AirSolver(const AirGrid& grid, const AirProperties& props);

  const AirGrid& grid() const { return grid_; }
  const AirProperties& properties() const { return props_; }

  // State: velocity on faces (m/s), gauge pressure at centres (Pa).
  FaceFields u;
  std::vector<double> p;
  // Coupling input for the next step (set by the coupling, default: no grains):
  // air fraction at the new time on cell centres and on the faces of each component,
  FaceFields phi_face;
  std::vector<double> phi_cell;
  // drag beta (kg/m^3/s) and beta u_g (N/m^3) on faces, explicit force density f (N/m^3).
  FaceFields beta, beta_ug, force;
  // A constant driving pressure gradient -G applied as the body force phi G (N/m^3), used to drive
  // flow through periodic boxes.
  Vec3 driving_gradient{};

  // Advances by dt with the effective gravity g_eff at the new time.
  AirStepInfo step(double dt, const Vec3& g_eff);
  // Restarts the BDF2 history (next step is BDF1), e.g. after dt changes.
  void reset_history() { steps_ = 0; }
  // Takes phi_cell as the air fraction of the past steps too (at start-up: no d(phi)/dt source).
  void reset_air_fraction_history() { phi_cell_now_ = phi_cell_old_ = phi_cell; }

  // Velocity component c at a face node, with the ghost rules of the boundaries (indices may lie
  // one node outside the grid).
  double velocity(int c, int i, int j, int k) const { return ghost_value(u, c, i, j, k); }
  // Gauge pressure gradient component c on the faces of component c (walls: 0).
  void pressure_gradient(FaceFields& grad) const;
  // Cell-centred velocity (average of the two faces of each component).
  Vec3 cell_velocity(int i, int j, int k) const;
  // Cell-centred vorticity curl u.
  Vec3 cell_vorticity(int i, int j, int k) const;
  // Air momentum sum over faces of rho phi u V (N s).
  Vec3 momentum() const;
  // Momentum the implicit drag gave the air in the last step, per face: beta (u_g - u) (N/m^3).
  const FaceFields& last_drag() const { return last_drag_; }
  int steps() const { return steps_; }
  PressurePoisson& pressure_solver() { return poisson_; }
  // Restart: the state of the past steps; set_state checks the sizes against the grid.
  AirSolverState state() const;
  void set_state(const AirSolverState& s);

private:
  double ghost_value(const FaceFields& f, int c, int i, int j, int k) const;
  void compute_eddy_viscosity(const FaceFields& vel);
  void apply_momentum(int c, const std::vector<double>& x, std::vector<double>& y) const;
  int solve_momentum(int c, const std::vector<double>& rhs, std::vector<double>& x);
  void advecting_velocity(const FaceFields& vel);

  AirGrid grid_;
  AirProperties props_;
  PressurePoisson poisson_;
  FaceFields u_old_, ext_, last_drag_;
  std::vector<double> phi_cell_now_, phi_cell_old_;
  std::vector<double> mu_eff_cell_;
  // per component: diagonal D, viscous coefficient phi mu_eff on the nodes, advecting velocity
  std::array<std::vector<double>, 3> diag_, visc_;
  std::array<std::array<std::vector<double>, 3>, 3> adv_; // adv_[c][d]: u_d at the nodes of c
  double dt_ = 0, gamma0_ = 1;
  int steps_ = 0;
};

} // namespace airgrain
