#pragma once
// Incompressible Navier-Stokes on a node cloud with a residual-based variational multiscale
// fine-scale model (Hughes 1995; Bazilevs et al. 2007), written for strong-form collocation:
//   u = u_h + u',   u' = -(tau / rho) R_m,
//   R_m = rho (du_h/dt + a.grad u_h) - mu Lap u_h + grad p_h - f,   a = u_h + u',
// momentum collocated at every pore node with the advecting velocity a (the cross-stress term),
// continuity as div(u_h + u') = 0. At a collocation node the discrete R_m vanishes except for the
// pressure part of div R_m: div grad p is taken with the compact GMLS Laplacian in the fine scale
// while the momentum equation holds with the wide div(grad), so continuity becomes
//   div u_h - (tau/rho) (Lap p_h - div grad p_h) = 0,
// an O(h^m)-consistent term that stabilizes equal-order velocity-pressure collocation (no
// checkerboard modes; next to no-slip nodes FlowSettings::pressure_stabilization may replace it
// by f (tau/rho) Lap p_h, which narrow throats need, docs/meshfree.md §7f). Because R_m is zero
// at converged pore nodes, u' (and its advection) acts only during the Picard iterations; it is
// no subgrid model at convergence (see docs/meshfree.md).
//   tau = [ (2 beta_0/max(dt, dt_floor))^2 + (2 |u_h + u'| / h)^2 + (C_tau nu / h^2)^2 ]^(-1/2)
// (dt_floor = FlowSettings::tau_dt_floor, 0 by default: the classic tau).
// Time: BDF2 (BDF1 on the first step), or the steady equations (dt = 0). Nonlinearity: Picard
// iterations (Oseen linearization). Boundaries: grain surfaces no-slip with the grain's rigid
// motion u = U + omega x (x - X) and the normal momentum equation for p; walls no-slip; pressure
// planes p = p_in (inlet, axis low side) / p_out (outlet, high side) with du/dn = 0; periodic
// axes through the stencils. Sparse solves: UMFPACK (SuiteSparse, a deal.II dependency) through
// Eigen, Eigen's BiCGSTAB + ILUT, or Trilinos GMRES (Ifpack ILU or ML AMG).
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>

#include "meshfree/block_preconditioner.h"
#include "meshfree/gmls.h"
#include "meshfree/node_cloud.h"

namespace airgrain::meshfree {

// direct: UMFPACK LU; bicgstab_ilut: Eigen BiCGSTAB + ILUT; trilinos_ilu / trilinos_amg: GMRES
// with Ifpack ILU(2) / ML AMG on the monolithic system (meshfree/trilinos_solver.h);
// trilinos_block: FGMRES with the block-triangular preconditioner of
// meshfree/block_preconditioner.h (ML AMG on the velocity block and on an approximate pressure
// Schur complement)
enum class LinearSolver { direct, bicgstab_ilut, trilinos_ilu, trilinos_amg, trilinos_block };
enum class FlowModel { stokes, navier_stokes };
// Pressure equation at no-slip nodes (grain surfaces, walls):
//  normal_momentum: n.(grad p - mu Lap u - f) = 0 with the node's one-sided stencil;
//  extrapolation:   p = the order-m GMLS fit of the pore-node pressures around it (no pressure
//                   boundary condition, as in equal-order finite elements).
enum class WallPressure { normal_momentum, extrapolation };
// The pressure level of a box without pressure planes (p is defined up to a constant):
//  pinned_node: p = 0 at the first pore node, whose continuity equation is dropped (a point mass
//               source there; in the dense bed a slowly growing mode lives next to it,
//               docs/meshfree.md §7b);
//  zero_mean:   every continuity equation is kept with a Lagrange multiplier m added to all of
//               them (div(u_h + u') + m = 0: a uniform source of the size of the discrete
//               incompatibility) and sum_pore p = 0.
enum class PressureLevel { pinned_node, zero_mean };
// The pressure-stabilization term of the continuity equation at a pore node:
//  consistent:              div u_h - (tau/rho)(Lap p_h - div grad p_h) = 0 at every pore node
//                           (the header's derivation);
//  laplacian_near_surfaces: the same in the bulk; at a pore node whose stencil holds a no-slip
//                           node (grain surface or wall) the div grad p_h part, the discrete
//                           div R_m of the fine scale, is dropped and the rest scaled by
//                           f = near_surface_stabilization:
//                             div u_h - f (tau/rho) Lap p_h = 0,
//                           Brezzi-Pitkaranta's form, consistent as far as the exact Lap p is
//                           zero (Stokes: Lap p = div f = 0; Navier-Stokes: Lap p =
//                           -rho grad u : grad u^T, an O(tau |grad u|^2) source). With the
//                           one-sided stencils of the first pore layer, div grad p_h there
//                           makes the term anti-dissipative at throats narrower than ~1.5 h:
//                           measured on settled beds of 240 and 960 grains, every cloud had a
//                           growing mode of the step map with consistent (x17 .. x4e5 over 20
//                           steps), none with this (docs/meshfree.md §7f).
enum class PressureStabilization { consistent, laplacian_near_surfaces };

struct FlowSettings {
  double density = 1.2;                      // kg/m^3 (air, Table II)
  double viscosity = 1.82e-5;                // Pa s
  double dt = 0;                             // s; 0: steady equations
  std::array<double, 3> body_force{0, 0, 0}; // N/m^3, e.g. a mean pressure gradient -<grad p>
  double p_inlet = 0, p_outlet = 0;          // Pa, on pressure planes
  FlowModel model = FlowModel::navier_stokes;
  bool fine_scale_advection = true; // advect with u_h + u' (VMS cross term)
  double c_tau = 12;                // C_tau of tau
  // Floor on the time step in tau's inertial term, s: t_dt = 2 beta0 / max(dt, tau_dt_floor).
  // 0 (the default): the classic t_dt = 2 beta0 / dt, so tau -> dt / (2 beta0) and the pressure
  // stabilization (tau/rho)(L - div grad) p vanishes as dt -> 0 (the small-time-step weakness of
  // residual-based stabilization, Hsu, Bazilevs, Calo, Tezduyar & Hughes, CMAME 199 (2010) 828).
  // Measured in the dense bed of the chain scene (Arnoldi on the step map, docs/meshfree.md §7b):
  // below tau ~ 2.1e-6 s = 0.0105 h^2/nu a real mode lambda ~ +1 nu/h^2 grows (classic tau:
  // |mu| 1.024 per BDF2 step at dt 4.5e-6 s, 1.053 at 1.1e-6 s); for any fixed tau the operator
  // also has a complex pair lambda ~ (0.42 +- 1.8 i) / tau, which a BDF step damps only while
  // dt / tau >= 0.8 (BDF2) or 0.25 (BDF1). The classic tau keeps dt / tau = 2 beta0 (damped); a
  // floor keeps tau above the slow mode's limit but brings the pair back for dt < 0.27 floor
  // (BDF2). The chain scene uses 0.0375 h^2/nu (scene_parameters.cc). Stokes runs keep one LU
  // per (dt, beta0) as before.
  double tau_dt_floor = 0;
  int max_iterations = 40;
  double tolerance = 1e-9; // Picard: max |du| / max |u|
  // Picard under-relaxation: u <- u + omega (u_solved - u) (same for p); 1 = plain Picard. Steady
  // runs at pore Reynolds numbers of order 10 need omega < 1 (docs/meshfree.md §6)
  double relaxation = 1;
  // direct solver, Navier-Stokes: refactorize the Oseen matrix every this many Picard iterations;
  // in between, defect correction x += LU^-1 (b - A(x) x) with the last factorization (1: every
  // iteration, plain Picard)
  int refactorization_interval = 1;
  LinearSolver solver = LinearSolver::direct;
  // the block solver's Schur approximation for steady systems (dt = 0; time steps use SIMPLE,
  // right where the mass term dominates): block_preconditioner.h, measured in docs/meshfree.md §5
  SchurApproximation steady_schur = SchurApproximation::least_squares_commutator;
  WallPressure wall_pressure = WallPressure::normal_momentum;
  // polynomial order of the surface-pressure extrapolation (WallPressure::extrapolation); 0: the
  // stencil order m. In the dense bed of the chain scene order 2 gives the discrete unsteady
  // operator an eigenvalue lambda ~ 1/tau (a mode at the pore nodes next to the surfaces, growing
  // x1.6 per BDF2 step); order 1 (linear) removes it (docs/meshfree.md §7b)
  int wall_pressure_order = 0;
  // the surface-pressure extrapolation fits this many x stencil_size(dim, order) nearest pore
  // nodes (1: as many as a pore stencil). 2 removes the growing modes that the order-2 fit leaves
  // at the near-surface pore nodes of the simple cubic array together with the near-surface
  // stencils of find_neighbours (docs/meshfree.md §5b: +65 nu/h^2 -> none)
  double wall_pressure_stencil_factor = 1;
  PressureLevel pressure_level = PressureLevel::pinned_node;
  PressureStabilization pressure_stabilization = PressureStabilization::consistent;
  // f of laplacian_near_surfaces: div u_h - f (tau/rho) Lap p_h = 0 next to no-slip nodes.
  // Measured (docs/meshfree.md §7f): 1 removes the growing modes of the 240-grain bed's clouds
  // but leaves x1.06 over the check's window on one of two clouds of the 960-grain bed; 2 none
  double near_surface_stabilization = 2;
  // Navier-Stokes: Picard iterations before Newton's in every advance() (-1: Picard only). It
  // acts in the steady solve (dt = 0) and in each unsteady BDF step alike (the nonlinear
  // iterations of a step restart at 0: its first newton_after iterations are Picard), e.g. the
  // BDF2 pseudo-time march of periodic_cell.h with newton_after >= 0; Stokes ignores it. Newton
  // adds the derivative of the advection, rho (du.grad) u_k, with u' and tau frozen at the
  // iterate (docs/meshfree.md §5b: 6 iterations instead of 20 at Re 5 in the steady solve, and
  // converged at Re 10.7; in unsteady steps not measured)
  int newton_after = -1;
};

// BDF2 with the tau floor: below the floor tau = floor / (2 beta0) = floor / 3, and the complex
// pair lambda ~ (0.42 +- 1.8 i) / tau of the semi-discrete operator is damped only while
// dt / tau >= 0.8 (docs/meshfree.md §7b, measured), i.e. dt >= 0.8 / 3 floor = 0.27 floor. Air
// steps below this fraction of FlowSettings::tau_dt_floor are unstable (measured: floor 5e-6 s at
// dt 1.13e-6 s grows x1.043 per step); the scene refuses a largest step below it and warns when
// its adaptive step drops below it (meshfree/scene_parameters.cc, scene_run.cc). All this with
// PressureStabilization::consistent; with laplacian_near_surfaces the pair is not there
// (measured down to 0.015 x the floor, docs/meshfree.md §7f).
constexpr double bdf2_min_step_over_tau_floor = 0.27;

template <int dim> class VmsFlow {
public:
  VmsFlow(const NodeCloud<dim>& cloud, const DifferentialOperators<dim>& ops,
          FlowSettings settings);

  // Rigid motion of the grains for the no-slip condition (set before advance()).
  std::vector<Grain<dim>> grains;

  // One BDF step of dt (or the steady solution when dt = 0). Returns the Picard iterations used;
  // -1 if they did not converge.
  int advance();

  std::array<Eigen::VectorXd, dim> u;          // m/s, at the nodes
  Eigen::VectorXd p;                           // Pa
  std::array<Eigen::VectorXd, dim> fine_scale; // u' at the nodes (zero off pore nodes)
  Eigen::VectorXd tau;                         // s
  double time = 0;
  int steps = 0;
  // FGMRES iterations of all linear solves of the last advance() or perturbation_growth() with
  // LinearSolver::trilinos_block (0 otherwise)
  int krylov_iterations() const { return last_krylov_iterations_; }

  const NodeCloud<dim>& cloud() const { return cloud_; }
  const DifferentialOperators<dim>& operators() const { return ops_; }
  const FlowSettings& settings() const { return settings_; }
  // e.g. a new density for a Reynolds-number sweep; takes effect at the next advance()
  void set_settings(const FlowSettings& s) {
    settings_ = s;
    for (auto& lu : stokes_lu_) lu.reset();
    for (auto& block : stokes_block_) block.reset();
  }
  // Growth of a random perturbation of the homogeneous problem (no drive, grains at rest) under
  // this flow's unsteady Stokes step map on this cloud: a random velocity at the pore nodes
  // (std::mt19937(seed), standard normal), `steps` steps of dt (BDF1, then BDF2, as a run after a
  // regeneration), returns |u|_2 (pore nodes) after the last step over |u|_2 `window` steps
  // earlier. Below 1: every mode the window sees decays; a growing mode of the step map (largest
  // |mu| > 1) makes it exceed 1 once steps - window steps have let the decaying part go.
  // Costs two LU factorizations (or block preconditioners) and `steps` solves (the block
  // solver's to a relative residual of 1e-6, docs/meshfree.md §7e); the flow's state is not
  // changed. Stokes with the direct or the block solver and dt > 0 only (std::logic_error
  // otherwise). moving_grains.h uses it to check a regenerated cloud (docs/meshfree.md §7b).
  // mode (optional): |u| per node after the last step, over its largest value; where it is near
  // 1 after a growth above 1, the growing mode lives.
  double perturbation_growth(int steps, int window, unsigned seed, Eigen::VectorXd* mode = nullptr);

  // The fastest growth rate of the semi-discrete Stokes operator on this cloud, in units nu/h^2:
  // max over the generalized eigenvalues of M du/dt = -A u (A the steady Stokes matrix with
  // the steady tau, M = rho at the pore-node momentum rows, the other rows algebraic) of
  // -Re(lambda). Negative: every mode decays; positive: a mode grows in time, and the steady
  // Navier-Stokes iterations lose it as the Reynolds number rises (docs/meshfree.md §5b).
  // Dense: O((dim x pore nodes)^3), for clouds of a few thousand nodes (657: 16 s). Grains at
  // rest; the flow's state is not changed.
  double stokes_growth_rate() const;

  // The BDF2 history u^{n-1} (checkpoint and restart: with u, p, time, steps and it restored,
  // the next advance() is the one an uninterrupted run takes).
  const std::array<Eigen::VectorXd, dim>& previous_velocity() const { return u_old_; }
  void set_previous_velocity(const std::array<Eigen::VectorXd, dim>& u_old) { u_old_ = u_old; }

private:
  int last_krylov_iterations_ = 0;
  Point<dim> boundary_velocity(int node) const;
  void update_fine_scale(const std::array<Eigen::VectorXd, dim>& history, double beta0);
  // b of the system that assemble() builds, without its Newton terms (which only Navier-Stokes
  // has): all of a Stokes step's right-hand side, for the kept matrix of prepare_stokes
  // (history: the BDF levels, e.g. 2 u^n - u^{n-1} / 2; beta0 enters the matrix only)
  void right_hand_side(const std::array<Eigen::VectorXd, dim>& history, Eigen::VectorXd& b) const;
  void assemble(const std::array<Eigen::VectorXd, dim>& history, double beta0,
                Eigen::SparseMatrix<double>& a, Eigen::VectorXd& b, bool newton = false) const;

  const NodeCloud<dim>& cloud_;
  const DifferentialOperators<dim>& ops_;
  FlowSettings settings_;
  std::array<Eigen::VectorXd, dim> u_old_;    // u^{n-1} for BDF2
  std::array<Eigen::VectorXd, dim> residual_; // r_h (momentum residual without grad p)
  SparseRows div_grad_;                       // sum_c G_c G_c: the wide Laplacian
  // nodes whose Laplacian stencil holds a no-slip node (PressureStabilization)
  std::vector<char> near_surface_;
  int pinned_ = -1;        // PressureLevel::pinned_node: the node; -1: none
  bool mean_zero_ = false; // PressureLevel::zero_mean with no pressure planes: one multiplier
  // Stokes with the direct or the block solver: the matrix depends only on dt and beta0 (tau is
  // fixed by them), so its LU (or block preconditioner) is kept while they stay; UMFPACK's solve
  // and FGMRES read the matrix again, so it is kept too (one per BDF order: slot 0 BDF1,
  // beta0 = 1; slot 1 BDF2, beta0 = 3/2; each valid for its dt), so that perturbation_growth's
  // factorizations serve the steps after it
  std::array<std::unique_ptr<Eigen::UmfPackLU<Eigen::SparseMatrix<double>>>, 2> stokes_lu_;
  std::array<std::unique_ptr<BlockSchurKrylov>, 2> stokes_block_;
  std::array<Eigen::SparseMatrix<double>, 2> stokes_matrix_;
  std::array<double, 2> stokes_dt_{0, 0};
  bool stokes_slot_valid(int k) const {
    return (stokes_lu_[k] || stokes_block_[k]) && stokes_dt_[k] == settings_.dt;
  }
  // slot k's matrix for the current dt with its LU (direct) or block preconditioner
  // (trilinos_block), assembled and factorized if it is not there (Stokes)
  void prepare_stokes(int k);
  // the block solver of this flow's settings (mass: rho beta0 / dt, 0 if steady)
  std::unique_ptr<BlockSchurKrylov> make_block_solver(double beta0) const;
  // x = slot k's matrix^-1 b (prepare_stokes(k) first); x holds the guess for the block solver,
  // which stops at the relative residual `tolerance` (0: its setting, 1e-10)
  void stokes_solve(int k, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance = 0);
  // extrapolation rows of the wall pressure: pore neighbours and their weights
  std::vector<std::vector<std::pair<int, double>>> wall_extrapolation_;
};

} // namespace airgrain::meshfree
