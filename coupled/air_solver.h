#pragma once
// The coarse air model: volume-averaged incompressible Navier-Stokes, paper Eqs. (8)-(9), in the
// form of Anderson & Jackson (1967) / "model A" of Zhou et al. (2010, J. Fluid Mech. 661, 482),
// written in conservation form so that the discrete air momentum changes only by the face fluxes
// at the boundary and the volume forces:
//   d(phi)/dt + div(phi u) = 0                                                          (8)
//   rho (d(phi u)/dt + div(phi u u)) = -phi grad p + div(phi mu_eff grad u)
//                                      + beta (u_g - u) + f + rho phi g_eff(t)          (9)
// (with (8) the same as rho phi (du/dt + u.grad u) = ...), phi the air fraction, beta (u_g - u)
// the drag of the grains (beta and beta u_g per unit volume, spread from the grains), f the other
// reaction forces of the grains (lifts) per unit volume and mu_eff = mu + rho (C_s Delta)^2 |S|
// (Smagorinsky 1963, Delta = cube root of the cell volume). The viscous term keeps
// div(phi mu_eff grad u) and drops the transposed gradient (exact for constant phi mu_eff, a
// documented simplification otherwise).
// In cylindrical coordinates (air_grid.h, components (u_theta, u_r, u_z)) the divergences carry the
// metric of the finite volumes and the momentum equations get the curvature terms of the vector
// equations (e.g. Bird, Stewart & Lightfoot, Transport Phenomena, Table B.6; Batchelor 1967,
// App. 2), with kappa = phi mu_eff:
//   theta: ... + rho phi u_r u_theta / r  = ... + kappa (-u_theta/r^2 + (2/r^2) du_r/dtheta)
//   r:     ... - rho phi u_theta^2 / r    = ... + kappa (-u_r/r^2     - (2/r^2) du_theta/dtheta)
// Discretization (DESIGN.md §3.4): finite volumes on the staggered grid of air_grid.h, central
// differences, fluxes through the control-volume faces (mass fluxes averaged from the pressure-cell
// faces, convected velocity the mean of the two nodes, viscous flux kappa_f A_f du/dist), so that
// the fluxes telescope and a periodic box conserves momentum; BDF2 in time on phi u (BDF1 on the
// first step), convection linearized about the extrapolated velocity 2u^n - u^(n-1) and treated
// implicitly together with viscosity and drag (so a step with a Courant number above 1 stays
// stable), the curvature sources with the extrapolated velocity (u_theta/r and viscous 1/r^2 parts
// implicit), then an incremental pressure correction with the variable air fraction:
// -div(phi^2/D grad dp) = -(div(phi u*) + d(phi)/dt), u = u* - phi/D grad dp,
// D = 3 rho phi/(2 dt) + beta  (Guermond, Minev & Shen 2006 for the incremental scheme; the drag
// in D keeps dense beds Darcy-like). p is the gauge pressure p - p_atm.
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
  // the air fraction on the faces at the last two steps (the d(phi u)/dt history) and the
  // momentum ledger of bdf_momentum()
  FaceFields phi_face_now, phi_face_old;
  Vec3 momentum_now{}, momentum_old{}, momentum_ledger{};
  bool ledger_started = false;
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
  // Takes phi_cell and phi_face as the air fraction of the past steps too (at start-up: no
  // d(phi)/dt source).
  void reset_air_fraction_history() {
    phi_cell_now_ = phi_cell_old_ = phi_cell;
    phi_face_now_ = phi_face_old_ = phi_face;
  }

  // Velocity component c at a face node, with the ghost rules of the boundaries (indices may lie
  // one node outside the grid).
  double velocity(int c, int i, int j, int k) const { return ghost_value(u, c, i, j, k); }
  // Gauge pressure gradient component c on the faces of component c (walls: 0).
  void pressure_gradient(FaceFields& grad) const;
  // Cell-centred velocity (average of the two faces of each component).
  Vec3 cell_velocity(int i, int j, int k) const;
  // Cell-centred vorticity curl u (grid components).
  Vec3 cell_vorticity(int i, int j, int k) const;
  // Air momentum: sum over the velocity nodes of rho phi u V (N s, grid components; Cartesian
  // momentum only on the cartesian grid), with the phi of the last step.
  Vec3 momentum() const;
  // The momentum BDF2 conserves: the first momentum plus, for every step, its discrete time
  // derivative times dt (BDF2: 1.5 M^(n+1) - 2 M^n + 0.5 M^(n-1), BDF1: M^(n+1) - M^n). The
  // conservative form makes its change equal to the impulse of the volume forces and boundary
  // fluxes exactly; momentum() differs from it by 0.5 (M^n - M^(n-1)) - the start-up term.
  Vec3 bdf_momentum() const { return ledger_started_ ? momentum_ledger_ : momentum(); }
  // Momentum the implicit drag gave the air in the last step, per face: beta (u_g - u) (N/m^3).
  const FaceFields& last_drag() const { return last_drag_; }
  int steps() const { return steps_; }
  PressurePoisson& pressure_solver() { return poisson_; }
  // Restart: the state of the past steps; set_state checks the sizes against the grid.
  AirSolverState state() const;
  void set_state(const AirSolverState& s);

private:
  double ghost_value(const FaceFields& f, int c, int i, int j, int k) const;
  // velocity gradient tensor G[c][d] = (e_d . grad) u . e_c at a cell centre, with the metric
  void cell_gradient(const FaceFields& vel, int i, int j, int k, double G[3][3]) const;
  Vec3 momentum_of(const FaceFields& vel, const FaceFields& phi) const;
  void mass_fluxes();
  void curvature_terms(int c, std::vector<double>& rhs);
  void compute_eddy_viscosity(const FaceFields& vel);
  void apply_momentum(int c, const std::vector<double>& x, std::vector<double>& y) const;
  int solve_momentum(int c, const std::vector<double>& rhs, std::vector<double>& x);
  void advecting_velocity(const FaceFields& vel);

  AirGrid grid_;
  AirProperties props_;
  PressurePoisson poisson_;
  FaceFields u_old_, ext_, last_drag_;
  FaceFields phi_face_now_, phi_face_old_;
  std::vector<double> phi_cell_now_, phi_cell_old_;
  Vec3 momentum_now_{}, momentum_old_{}, momentum_ledger_{};
  bool ledger_started_ = false;
  std::vector<double> mu_eff_cell_;
  // per component: D of the projection, the operator's diagonal (D plus the implicit curvature
  // terms), viscous coefficient phi mu_eff on the nodes, advecting velocity, and the mass fluxes
  // rho phi u~ A through the pressure-cell faces (flux_) and the control-volume faces
  // (cv_flux_[c][2 d + s], positive along +d)
  std::array<std::vector<double>, 3> diag_, op_diag_, visc_;
  FaceFields flux_;
  std::array<std::array<std::vector<double>, 6>, 3> cv_flux_;
  std::array<std::array<std::vector<double>, 3>, 3> adv_; // adv_[c][d]: u_d at the nodes of c
  double dt_ = 0, gamma0_ = 1;
  int steps_ = 0;
};

} // namespace airgrain
