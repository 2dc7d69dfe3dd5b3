#pragma once
// The 3D air flow across a chain of beads (paper Fig. 4 a: air crossing the chain from its lower
// side): steady incompressible Stokes or Navier–Stokes flow on the tetrahedral mesh of
// vms_chain/cross_flow_mesh.h, Taylor–Hood P2–P1 elements (FE_SimplexP, inf-sup stable, no
// stabilization), continuation on the load with one Picard (Oseen) step then Newton steps, FGMRES
// with the block upper-triangular preconditioner of deal.II step-22/step-57: one Trilinos ML AMG
// V-cycle on the velocity block A and the pressure mass matrix scaled by 1/mu (ILU) for the Schur
// complement S = B A^-1 B^T ≈ M_p / mu (Silvester & Wathen 1994; Elman, Silvester & Wathen 2014,
// ch. 9).
//
// Weak form, u the velocity, p the pressure, w the previous Picard iterate (w = 0: Stokes):
//   ∫ 2 mu eps(u):eps(v) + rho (w·∇u)·v - p div v - q div u dV = ∫_inlet p_in v_y dA
// (symmetric-gradient form: the natural boundary condition is the traction sigma n).
//
// Time-dependent Navier–Stokes (`time_scheme = bdf2`, for loads where no steady solve converges):
// BDF2 in time (BDF1 for the first step) with the advecting velocity extrapolated,
// w = 2u^n - u^(n-1), so that every step is one linear Oseen problem (semi-implicit, second order;
// Elman, Silvester & Wathen 2014 §9.4; the scheme of deal.II step-35's convection term):
//   ∫ rho (alpha u - h)·v dV + [the steady form with w],   du/dt ≈ alpha u - h,
//   BDF1: alpha = 1/dt, h = u^n/dt;  BDF2: alpha = 3/(2dt), h = (4u^n - u^(n-1))/(2dt).
// Residual-based stabilization (SUPG; Brooks & Hughes 1982; Tezduyar 1991), added to the
// Galerkin form with the test function tau (w·∇)v:
//   ∫ tau (w·∇v)·[rho (alpha u - h) + rho (w·∇)u - div(2 mu eps(u)) + ∇p] dV,
//   tau = [(2/dt)^2 + (2|w|/h_K)^2 + 9 (4 nu/h_K^2)^2]^(-1/2),  h_K = (6|K|/pi)^(1/3) / 2
// (the cell's equivalent-sphere diameter over the velocity degree); the residual's viscous term is
// included (below). Taylor–Hood needs no pressure stabilization (PSPG).
// The Schur complement of the time-dependent system is approximated after Cahouet & Chabard
// (1988): S^-1 ≈ mu M_p^-1 + rho alpha L_p^-1, L_p the pressure Laplacian with p = 0 on the
// traction (inlet/outlet) boundaries, one ML AMG V-cycle for L_p^-1; the velocity block gets the
// non-symmetric smoothed-aggregation AMG.
// Boundary conditions: beads no-slip; drive `pressure_drop` (the chain): normal traction -p_in n
// with zero tangential velocity on the inlet y = y_lo, traction 0 with zero tangential velocity on
// the outlet y = y_hi; side walls z = ±W and end walls x = x_lo, x_hi: slip (u·n = 0, zero
// tangential traction; the mirror images make a sheet of parallel chains spaced 2W) or no-slip.
// Drive `uniform_stream` (validation): u = (0, U, 0) on the inlet and on the side walls (the frame
// of a sphere moving at U along a tube at rest), traction-free outlet.
// Outlet backflow stabilization (Navier–Stokes; Bazilevs, Gohean, Hughes, Moser & Zhang 2009;
// Esmaily-Moghadam, Bazilevs, Hsia, Vignon-Clementel & Marsden 2011): where the air re-enters
// through the traction-free outlet (w·n < 0) the advection term brings kinetic energy in,
// ∫ rho (u·∇u)·u dV = ∮ (rho/2)(u·n)|u|^2 dA, and a wake reaching the outlet can blow up. Added to
// the left-hand side:
//   ∮_outlet (beta rho / 2) |min(w·n, 0)| u·v dA,
// which for beta >= 1 removes the inflowing part of that energy flux (beta = 1 cancels it); the
// term is zero wherever the air leaves, so an outflow boundary is unchanged.
// Skew-symmetric advection (time steps, optional: `advection form = skew-symmetric`; Temam 1968;
// on the 3-bead case of docs/chain.md §7c it blows up sooner, at the inlet corner): the
// extrapolated w is only weakly
// divergence-free, and the convective form then does work on the air, ∫ rho (w·∇u)·u dV =
// ∮ (rho/2)(w·n)|u|^2 dA - ∫ (rho/2)(div w)|u|^2 dV. Adding (rho/2)(div w) u·v to the left-hand
// side removes the volume part (consistent: div u = 0), so only the boundary flux remains, which
// the backflow term controls on the outlet. The y momentum balance counts it with the advection.
// Total-pressure inlet (`inlet pressure = total`): the same face term with beta = 1 on the inlet
// makes p_in the total pressure of the entering air, -(p_in - (rho/2) u_n^2) n, and removes the
// kinetic energy the traction inlet otherwise lets in; the static inlet (default) keeps the
// static pressure difference of the paper.
// SUPG residual: the full strong form of the symmetric-gradient operator,
//   -div(2 mu eps(u)) = -mu (Δu + ∇ div u)  (second derivatives of the P2 velocity, constant
// per affine cell).
//
// Steady Navier–Stokes by pseudo-transient continuation (`steady_method = pseudo_transient`;
// Kelley & Keyes 1998; the switched evolution relaxation of Mulder & van Leer 1985): steps of
// backward Euler in a pseudo time tau, each linearized by Newton about the current state u^k,
//   ∫ rho (u - u^k)/dtau_k·v dV + [the steady form, Newton about w = u^k] = 0,
// with the SUPG tau of the steady flow (no 2/dt term), so that a fixed point u = u^k is the
// steady discrete Navier–Stokes solution whatever the dtau_k; dtau_k grows as the steady residual
// R_k = ||K(u^k) u^k - f(u^k)|| falls: dtau_k = dtau_0 (R_0/R_k) c (c quartered after a failed
// FGMRES, whose step is redone), rounded down to dtau_0 2^n so that the velocity-block AMG is kept
// while dtau is, and at most max_pseudo_time_step; large dtau makes the steps Newton's. The
// Cahouet–Chabard preconditioner keeps its rho/dtau part. Converged when R_k < tol R_0 (R_0 of
// the initial state: the air at rest, or the Stokes flow). Unlike the continuation, it does not
// need the steady Oseen system without the mass term to be solvable by the block preconditioner,
// and it converges to the steady state even where the time-dependent march of the same flow is
// unstable (Newton's fixed point does not need to be stable in time).
//
// Forces on bead b (on it, by the air) [N]: `total`, the consistent reaction
//   F_k = -R(u, p; e_k phi_b),  phi_b = sum of the velocity shape functions of b's surface nodes,
// R the momentum residual above (the discrete analogue of ∮ sigma n_b dA; exact momentum balance
// of the discrete solution), and the surface integrals ∮ -p n_b dA (`pressure`) and
// ∮ 2 mu eps(u) n_b dA (`viscous`), n_b the bead's outward normal.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vms_chain/cross_flow_mesh.h"

namespace airgrain::chain {

enum class CrossFlowDrive { pressure_drop, uniform_stream };
// steady: Stokes, or Navier–Stokes by continuation + Picard/Newton; bdf2: time-dependent (Stokes or
// Navier–Stokes) from `initial_state` to `end_time`, the bead forces averaged over the window
// [average_from * end_time, end_time].
enum class CrossFlowTimeScheme { steady, bdf2 };
// The steady Navier–Stokes solve: continuation on the load with Picard then Newton steps (up to
// ~1 Pa on the paper's chain), or pseudo-transient continuation (header; reaches 20 Pa).
enum class CrossFlowSteadyMethod { continuation, pseudo_transient };

struct CrossFlowSettings {
  CrossFlowGeometry geometry;
  double density = 1.2;       // rho [kg/m^3]
  double viscosity = 1.82e-5; // mu [Pa s]
  bool stokes = true;         // false: Navier–Stokes by Picard iteration
  CrossFlowDrive drive = CrossFlowDrive::pressure_drop;
  double inlet_pressure = 20;  // p_in [Pa] (pressure_drop; the outlet is at 0)
  double stream_velocity = 1;  // U [m/s] (uniform_stream)
  bool slip_side_walls = true; // z walls (box) / the mantle is always u = U in uniform_stream
  bool slip_end_walls = true;  // x walls
  unsigned max_picard_iterations = 40; // per load level: one Picard step, then Newton
  double picard_tolerance = 1e-6;      // on the relative change of u between iterates
  unsigned continuation_steps = 3; // load levels (Navier–Stokes): Delta p r^-(K-1), ..., Delta p
  double continuation_ratio = 5;   // r
  bool verbose = false;            // one line per nonlinear iteration on stderr
  double linear_tolerance = 1e-9;  // FGMRES, relative residual (Stokes)
  double nonlinear_linear_tolerance = 1e-7; // FGMRES in the Picard/Newton steps
  unsigned max_linear_iterations = 1500;
  // time-dependent solve (time_scheme = bdf2)
  CrossFlowTimeScheme time_scheme = CrossFlowTimeScheme::steady;
  double time_step = 2e-6;        // dt [s]
  double end_time = 1e-3;         // [s]
  double average_from = 0.5;      // the force window starts at average_from * end_time
  bool supg = true;               // the streamline-upwind stabilization (Navier–Stokes)
  bool start_from_stokes = false; // initial state: the Stokes solution (else the air at rest:
                                  // the pressure difference switched on at t = 0)
  // beta of the outlet backflow stabilization (header; 0: off; energy-stable for beta >= 1)
  double backflow_stabilization = 1;
  // time steps: Temam's skew-symmetric advection (header); false (default): the convective form
  bool skew_symmetric_advection = false;
  // pressure_drop: p_in is the total pressure p + (rho/2)|u|^2 of the air entering (a plenum at
  // rest below the inlet): (rho/2)|min(w·n,0)| u·v on the inlet too (header); false: static
  bool inlet_total_pressure = false;
  // Navier–Stokes march: stop as unstable when max |u| exceeds this many reference speeds,
  // sqrt(2 p_in / rho) (pressure_drop) or U (uniform_stream); 0: never
  double blow_up_speed = 20;
  // steady Navier–Stokes (time_scheme = steady, stokes = false): the method (header)
  CrossFlowSteadyMethod steady_method = CrossFlowSteadyMethod::continuation;
  // pseudo-transient: the first pseudo time step is time_step; converged when the steady
  // residual is below steady_tolerance x that of the initial state; at most max_pseudo_steps
  // steps, the pseudo time step at most max_pseudo_time_step [s]
  double steady_tolerance = 1e-8;
  unsigned max_pseudo_steps = 200;
  double max_pseudo_time_step = 1e-2;
};

// One time step of the time-dependent solve: the y components (flow direction) of the air force
// on all the beads and on the walls (consistent reactions), the y momentum of the air, the flow;
// the y momentum balance of a step: Delta p A = beads + walls + inertia + convective + backflow.
struct CrossFlowSample {
  double time = 0;                // [s]
  double bead_force_y = 0;        // sum over the beads [N]
  double first_bead_force_y = 0;  // bead 0 [N]
  double middle_bead_force_y = 0; // bead N/2 [N]
  double wall_force_y = 0;        // [N]
  double inertia_y = 0;           // ∫ rho (du/dt)_y dV of the step [N]
  double convective_flux = 0;     // ∫ rho ((w·∇)u)_y dV [N]
  double outlet_backflow_y = 0;   // ∮_outlet (beta rho/2)|min(w·n,0)| u_y dA (header) [N]
  double inlet_dynamic_y = 0;     // total-pressure inlet: ∮_inlet (rho/2)|min(w·n,0)| u_y dA [N]
  double time_step = 0;           // of this step (pseudo-transient: the pseudo time step) [s]
  double steady_residual = 0;     // pseudo-transient: of the state before the step, relative
  double flow_rate = 0;           // through the outlet [m^3/s]
  double max_velocity = 0;        // [m/s]
  std::array<double, 3> max_velocity_at{}; // centre of the cell with max |u| [m]
  double max_courant = 0;                  // max over the cells of |u| dt / h_K
  unsigned linear_iterations = 0;
  std::vector<std::array<double, 3>> bead_force; // every bead's force (consistent reaction) [N]
};

struct CrossFlowForce {
  std::array<double, 3> total{}, pressure{}, viscous{}; // [N]
};

// The air's traction on a bead at one face quadrature point of its surface mesh:
// t = sigma n_b = -p n_b + 2 mu eps(u) n_b [Pa], n_b the bead's outward normal, at `position`
// [m], carrying the face area `area` [m^2] of that point (JxW); the surface integral of t is
// CrossFlowForce::pressure + viscous.
struct BeadTractionSample {
  std::array<double, 3> position{}, traction{};
  double area = 0;
};

struct CrossFlowResult {
  bool converged = false;
  std::string message;
  unsigned picard_iterations = 0, linear_iterations = 0;
  unsigned n_cells = 0, n_dofs = 0, n_bead_faces = 0;
  double mesh_seconds = 0, wall_seconds = 0;
  double picard_change = 0; // last relative change of u
  std::vector<CrossFlowForce> bead_force;
  // every bead's traction samples (the face quadrature points of its surface); bdf2: the mean
  // over the averaging window, like bead_force
  std::vector<std::vector<BeadTractionSample>> bead_traction;
  std::array<double, 3> wall_force{};                // surface integral over side + end walls [N]
  std::array<double, 3> wall_reaction{};             // consistent reaction on the walls [N]
  double max_velocity = 0, mean_outlet_velocity = 0; // [m/s]
  std::array<double, 3> max_velocity_at{};           // centre of the cell with max |u| [m]
  double flow_rate = 0;                              // through the outlet [m^3/s]
  double inlet_area = 0;                             // [m^2]
  double convective_flux = 0; // ∫ rho (u·∇u)_y dV = net y-momentum outflow [N]
  double inertia = 0;         // ∫ rho (du/dt)_y dV of the last step (bdf2) [N]
  double outlet_backflow = 0; // the backflow stabilization's y traction on the outlet [N]
  double inlet_dynamic = 0;   // total-pressure inlet: the inlet face term's y traction [N]
  // pseudo-transient steady solve: the relative steady residual of the result (the history holds
  // one sample per pseudo step; bead_force is the converged state's, not a mean)
  double steady_residual = 0;
  unsigned pseudo_steps = 0;
  // bdf2: one sample per step; bead_force is then the mean over the averaging window
  std::vector<CrossFlowSample> history;
  unsigned time_steps = 0, averaged_steps = 0;
  unsigned amg_builds = 0; // velocity-block AMG hierarchies built (bdf2 keeps one over steps)
  // wall time of the parts [s]: assembly, AMG set-up, FGMRES, the reactions and flow figures
  double assembly_seconds = 0, amg_seconds = 0, krylov_seconds = 0, force_seconds = 0;
  double max_courant = 0; // over all steps
};

class CrossFlow {
public:
  explicit CrossFlow(const CrossFlowSettings& s);
  ~CrossFlow();
  CrossFlow(const CrossFlow&) = delete;
  CrossFlow& operator=(const CrossFlow&) = delete;

  const CrossFlowResult& solve();
  const CrossFlowResult& result() const;
  // |u| and p at the centres of an nx x ny pixel grid on the plane z = z0 over [x_lo, x_hi] x
  // [y_lo, y_hi] (index iy * nx + ix), NaN outside the air.
  struct Raster {
    std::vector<double> speed, pressure;
  };
  Raster raster(int nx, int ny, double x_lo, double x_hi, double y_lo, double y_hi,
                double z0 = 0) const;
  void write_vtu(const std::string& path) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes <prefix>cross_flow_speed.png and <prefix>cross_flow_pressure.png: |u| and p on the
// plane z = 0 through the chain axis; returns the file names.
std::vector<std::string> write_cross_flow_pictures(const CrossFlow& flow,
                                                   const CrossFlowGeometry& g,
                                                   const std::string& prefix);

// Time-dependent solve: writes <prefix>cross_flow_history.csv (one row per step) and
// <prefix>cross_flow_force_history.png (the y force on the beads over time against the channel's
// Delta p A); returns the file names (none for a steady solve).
std::vector<std::string> write_cross_flow_history(const CrossFlowResult& r,
                                                  const std::string& prefix);

} // namespace airgrain::chain
