#pragma once
// Flow through a simple cubic array of fixed spheres: one sphere in a periodic cube driven by a
// uniform body force f (the mean pressure gradient). Measures the drag factor
//   K = F / (6 pi mu a U),
// U the superficial (Darcy) velocity = the cell average of u_x, F the traction
// force on the sphere plus f V_sphere (the linear part of the pressure); compared with Zick & Homsy
// (1982, Table 2) and used for the accuracy-vs-cost study (nodes per diameter, stencil order).
// Dimensionless: a = 1/2, mu = 1, f = 1.
#include <cstddef>

#include "meshfree/vms_flow.h"

namespace airgrain::meshfree {

struct PeriodicArrayCase {
  double solid_fraction = 0.064;
  double nodes_per_diameter = 8;
  int order = 2;
  double reynolds = 0; // 0: Stokes; else rho is chosen so that Re = rho U d / mu (Picard on rho)
  // finite Re: the Stokes solution gives the first rho = Re mu / (U_St d); then `density_updates`
  // more steady solves, each with rho <- rho Re / Re_measured (0: the Re reached is reported)
  int density_updates = 5;
  double relaxation = 0.7;          // Picard under-relaxation of the steady Navier-Stokes solves
  int max_iterations = 60;          // Picard iterations per steady solve
  int refactorization_interval = 1; // LU reuse in the Picard iterations (FlowSettings)
  int newton_after = -1;            // FlowSettings::newton_after
  double pseudo_cfl = 0; // > 0: BDF2 pseudo-time marching to the steady state (ReynoldsTarget)
  int max_steps = 400;
  unsigned seed = 1;
  // near-surface treatment (docs/meshfree.md §4): pore nodes along the sphere normals, wider
  // one-sided stencils at the surface nodes (boundary_stencil_factor x monomials), and the
  // surface pressure extrapolated from the pore nodes instead of the normal momentum equation
  int surface_layers = 1;
  double boundary_stencil_factor = 3;
  // near-surface stencils (find_neighbours' k_near_surface = this x monomials; 0: the pore
  // stencil) and the surface-pressure fit (FlowSettings::wall_pressure_stencil_factor): 3 and 2
  // make the Stokes operator stable and carry the steady Newton solve to Re ~ 18 (4 and 2: Re
  // ~ 27) at 8 nodes per diameter; 0 and 1, the defaults, stop at Re ~ 11 (docs/meshfree.md §5b)
  double near_surface_stencil_factor = 0;
  double wall_pressure_stencil_factor = 1;
  WallPressure wall_pressure = WallPressure::extrapolation;
  int wall_pressure_order = 0; // FlowSettings::wall_pressure_order (0: the stencil order)
  PressureLevel pressure_level = PressureLevel::pinned_node;
  PressureStabilization pressure_stabilization = PressureStabilization::consistent;
  double near_surface_stabilization = 2; // FlowSettings::near_surface_stabilization
  LinearSolver solver = LinearSolver::direct;
  SchurApproximation steady_schur =
      SchurApproximation::least_squares_commutator; // FlowSettings::steady_schur
};

struct PeriodicArrayResult {
  std::size_t nodes = 0;
  // K from F = traction + f V_sphere and U = the cell average of u_x
  double drag_factor = 0;
  double drag_factor_face_flux = 0; // K with U from the flux through the face x = 0 (cross-check)
  // K with F = f V_cell, the exact momentum balance of a periodic cell (cross-check)
  double drag_factor_momentum = 0;
  double force_balance_error = 0;  // |F_traction - f V_air| / (f V_air): momentum conservation
  double superficial_velocity = 0; // cell average of u_x (zero in the sphere)
  double face_velocity = 0;        // flux through the face x = 0 over its area (cross-check)
  double reynolds = 0;
  int pseudo_steps = 0;
  int picard_iterations = 0; // in all steady Navier-Stokes solves together
  int krylov_iterations = 0; // block solver: FGMRES iterations of the last steady solve
  double wall_seconds = 0;
};

PeriodicArrayResult periodic_array_drag(const PeriodicArrayCase& c);

// The fastest growth rate [nu/h^2] of the semi-discrete Stokes operator on the case's cloud
// (VmsFlow::stokes_growth_rate): negative when every mode decays.
double periodic_array_stokes_growth_rate(const PeriodicArrayCase& c);

// Zick & Homsy (1982), Table 2, simple cubic array: K at solid fraction c, linear interpolation
// between their seven fractions 0.027 ... 0.5236 (outside: throws).
double zick_homsy_simple_cubic(double solid_fraction);

} // namespace airgrain::meshfree
