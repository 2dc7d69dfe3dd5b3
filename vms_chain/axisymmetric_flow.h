#pragma once
// The air around beads on the axis of a tube: steady incompressible Navier–Stokes in the meridian
// plane (r, z) of an axisymmetric (swirl-free) flow, equal-order Q_k/Q_k finite elements stabilized
// by SUPG/PSPG (Tezduyar 1991) and LSIC (grad-div), Newton iteration, GMRES with Trilinos ILU or
// AMG through deal.II's TrilinosWrappers (direct Amesos solve as the fallback). DESIGN.md §3.6.
//
// Geometry: a circular tube r <= R_t, z in [z_in, z_out], with N spheres of radius R centred on the
// axis (one sphere for the drag validation; the prestressed chain for the air load). Neighbouring
// beads are joined by a solid neck cylinder of radius r_neck that fills the cusp between them (the
// fluid there is near stagnant; see docs/chain.md for the sensitivity). The mesh is one structured
// O-type block around the bead outline out to the box r <= R_t, z in [z_first - R_t, z_last + R_t],
// plus rectangular blocks up- and downstream, geometrically graded toward the beads.
//
// Weak form (measure r dr dz; the 2 pi is restored in the forces), u = (u_r, u_z):
//   ∫ rho (u·∇u)·v + 2 mu eps(u):eps(v) - p div v + q div u
//   + Σ_K ∫ tau_M (rho u·∇v + ∇q) · R_M + Σ_K ∫ rho tau_C div u div v = boundary terms,
// with eps:eps including the hoop strain (u_r/r)(v_r/r), div u = ∂r u_r + u_r/r + ∂z u_z, and the
// strong residual R_M = rho u·∇u + ∇p - mu (Δu_r - u_r/r², Δu_z), Δ = ∂rr + (1/r)∂r + ∂zz.
#include <memory>
#include <string>
#include <vector>

namespace airgrain::chain {

enum class FlowLinearSolver { gmres_ilu, gmres_amg, direct };

// Boundary conditions of the tube. uniform_stream: the frame of a sphere moving at U along the
// axis of a tube at rest (Haberman & Sayre 1958): u = (0, U) at the inlet and on the tube wall,
// traction-free outlet. pressure_drop: traction -p_in n at the inlet, 0 at the outlet, no-slip
// wall (the flow driven through the tube by the pressure difference).
enum class FlowDrive { uniform_stream, pressure_drop };

struct AxisymmetricFlowSettings {
  // Geometry [m]
  std::vector<double> bead_centres{0.0}; // z of each bead centre, ascending
  double bead_radius = 0.5;
  double neck_radius = 0.0; // radius of the solid neck joining neighbours (needed when N > 1)
  double tube_radius = 2.0;
  double upstream_length = 4.0;   // z_first - z_in (>= tube_radius)
  double downstream_length = 4.0; // z_out - z_last (>= tube_radius)
  // Mesh: cells along a half circle of a bead (a multiple of 4; a bead between necks gets the
  // share of its arc), cells across the O-block, grading.
  unsigned cells_per_half_circle = 32;
  unsigned radial_cells = 0; // 0: chosen so that the cells near the beads are square
  unsigned degree = 2;       // Q_k for velocity and pressure
  // Fluid
  double density = 1.2;      // rho [kg/m^3]
  double viscosity = 1.8e-5; // mu [Pa s]
  bool stokes = false;       // drop the convective term (Re = 0)
  FlowDrive drive = FlowDrive::uniform_stream;
  double stream_velocity = 1.0; // U for uniform_stream [m/s]
  double inlet_pressure = 0.0;  // p_in for pressure_drop [Pa]
  // Nonlinear solver
  unsigned max_newton_iterations = 30;
  double newton_tolerance = 1e-9;  // on ||R|| / ||R_0||
  unsigned continuation_steps = 1; // load steps on U or p_in (hard cases: more)
  unsigned max_step_halvings = 6;  // retries of a failed load step with half the increment
  // Linear solver
  FlowLinearSolver linear_solver = FlowLinearSolver::gmres_ilu;
  double linear_tolerance = 1e-10; // relative
  unsigned max_linear_iterations = 2000;
  unsigned direct_below_dofs = 0; // use the direct solver when n_dofs is below this
};

struct BodyForce {
  double axial = 0;          // F_z on the bead from the weak residual (consistent reaction) [N]
  double axial_pressure = 0; // pressure part of the surface integral ∮ -p n_z dA [N]
  double axial_viscous = 0;  // viscous part ∮ 2 mu (eps n)_z dA [N]
};

struct AxisymmetricFlowResult {
  bool converged = false;
  std::string message; // why it failed, when it did
  unsigned newton_iterations = 0;
  unsigned linear_iterations = 0; // total
  unsigned direct_solves = 0;
  double final_residual = 0; // ||R|| / ||R_0|| of the last load step
  unsigned n_cells = 0, n_dofs = 0;
  double wall_seconds = 0;
  std::vector<BodyForce> bead_force;                        // per bead
  double max_velocity = 0;                                  // max |u| [m/s]
  double inlet_mean_pressure = 0, outlet_mean_pressure = 0; // area-weighted [Pa]
  double flow_rate = 0;                                     // through the outlet [m^3/s]
  double wall_axial_force = 0; // F_z of the air on the tube wall (surface integral) [N]
};

// One steady solve. Construct, solve(), then query or write the field.
class AxisymmetricFlow {
public:
  explicit AxisymmetricFlow(const AxisymmetricFlowSettings& s);
  ~AxisymmetricFlow();
  AxisymmetricFlow(const AxisymmetricFlow&) = delete;
  AxisymmetricFlow& operator=(const AxisymmetricFlow&) = delete;

  const AxisymmetricFlowResult& solve();
  const AxisymmetricFlowResult& result() const;
  // |u| and p on an nr x nz grid of pixel centres over [r_lo, r_hi] x [z_lo, z_hi] (index
  // iz * nr + ir), NaN outside the fluid.
  struct Raster {
    std::vector<double> speed, pressure;
  };
  Raster raster(int nr, int nz, double r_lo, double r_hi, double z_lo, double z_hi) const;
  void write_vtu(const std::string& path) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reference formulas for the drag validation.
// Haberman & Sayre (1958), sphere moving along the axis of a cylinder, lambda = d/D:
//   K = (1 - 0.75857 l^5) / (1 - 2.1050 l + 2.0865 l^3 - 1.7068 l^5 + 0.72603 l^6),
//   F = 6 pi mu a U K.
inline double haberman_sayre_wall_factor(double l) {
  const double l3 = l * l * l, l5 = l3 * l * l, l6 = l5 * l;
  return (1 - 0.75857 * l5) / (1 - 2.1050 * l + 2.0865 * l3 - 1.7068 * l5 + 0.72603 * l6);
}
// Bohlin (1960), same configuration (Happel & Brenner 1965, Eq. 7-4.28 form):
//   K = 1 / (1 - 2.10444 l + 2.08877 l^3 - 0.94813 l^5 - 1.372 l^6 + 3.87 l^8 - 4.19 l^10).
inline double bohlin_wall_factor(double l) {
  const double l2 = l * l, l3 = l2 * l, l5 = l3 * l2, l6 = l5 * l, l8 = l6 * l2, l10 = l8 * l2;
  return 1 / (1 - 2.10444 * l + 2.08877 * l3 - 0.94813 * l5 - 1.372 * l6 + 3.87 * l8 - 4.19 * l10);
}
// Clift, Grace & Weber (1978), Table 5.2, 0.01 < Re <= 20:
//   C_D = 24/Re [1 + 0.1315 Re^(0.82 - 0.05 w)], w = log10 Re.
double clift_grace_weber_drag_coefficient(double reynolds);
// Schiller & Naumann (1933): C_D = 24/Re (1 + 0.15 Re^0.687), Re < 800.
double schiller_naumann_drag_coefficient(double reynolds);

} // namespace airgrain::chain
