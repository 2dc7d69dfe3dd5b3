#pragma once
// Flow through a fixed random packing of equal spheres in a periodic cube (issue #7, items 4 and
// 6): N spheres of diameter d placed at random without overlaps at solid fraction c, the air driven
// by a uniform body force f = -<dp/dx> (the mean pressure gradient, i.e. the pressure drop per
// length) along x, steady Stokes or Navier-Stokes. Measures the superficial velocity U (the cell
// average of u_x), the drag on every grain (x traction, the part of the air force a coarse drag
// closure models; the total force adds f V_grain) and compares -dp/dx with Ergun (1952).
// Dimensionless: d = 1, mu = 1, f = 1 (the density sets the Reynolds number Re = rho U d / mu).
#include <cstddef>
#include <vector>

#include "meshfree/vms_flow.h"

namespace airgrain::meshfree {

// Reproducible random packing: centres uniform in the periodic cube of edge L with N (pi/6) d^3 =
// c L^3, then pairs closer than (1 + min_gap) d pushed apart symmetrically along their line
// (minimum image) until none is left; the same seed gives the same packing on every platform
// (mt19937's raw output is fixed by the standard). Throws if it does not separate in 10^5 sweeps
// (c (1 + min_gap)^3 near random close packing).
std::vector<Grain<3>> random_packing(int grains, double solid_fraction, double diameter,
                                     unsigned seed, double min_gap, double& edge);

struct RandomPackingCase {
  int grains = 8;
  double solid_fraction = 0.35;
  double min_gap = 0.05; // smallest surface gap, fraction of d
  unsigned packing_seed = 1;
  double nodes_per_diameter = 5;
  int order = 2;
  unsigned node_seed = 1;
  double reynolds = 0; // 0: Stokes; else Re = rho U d / mu reached by a fixed point on rho
  int density_updates = 3;
  double relaxation = 0.7;
  int max_iterations = 60;
  int refactorization_interval = 1; // LU reuse in the Picard iterations (FlowSettings)
  int newton_after = -1;            // FlowSettings::newton_after
  double pseudo_cfl = 0; // > 0: BDF2 pseudo-time marching to the steady state (ReynoldsTarget)
  int max_steps = 400;
  // near-surface treatment as in the periodic array (docs/meshfree.md §4)
  int surface_layers = 1;
  double boundary_stencil_factor = 3;
  // near-surface stencils (find_neighbours' k_near_surface = this x monomials; 0: the pore
  // stencil) and the surface-pressure fit (FlowSettings::wall_pressure_stencil_factor): 3 and 2
  // make the Stokes operator stable and carry the steady Newton solve to Re ~ 18 (4 and 2: Re
  // ~ 27) at 8 nodes per diameter; 0 and 1, the defaults, stop at Re ~ 11 (docs/meshfree.md §5b)
  double near_surface_stencil_factor = 0;
  double wall_pressure_stencil_factor = 1;
  LinearSolver solver = LinearSolver::direct;
  SchurApproximation steady_schur =
      SchurApproximation::least_squares_commutator; // FlowSettings::steady_schur
};

struct RandomPackingResult {
  std::vector<Grain<3>> grains;
  double edge = 0;
  std::size_t nodes = 0;
  double solid_fraction = 0;       // realised N (pi/6) d^3 / L^3
  double superficial_velocity = 0; // U: cell average of u_x
  double pressure_gradient = 0;    // -<dp/dx> = f
  double density = 0;
  double reynolds = 0;      // rho U d / mu
  std::vector<double> drag; // x traction on each grain
  double mean_drag = 0;
  double drag_spread = 0;         // standard deviation of drag over the grains
  double force_balance_error = 0; // |sum drag - f V_air| / (f V_air)
  int pseudo_steps = 0;
  int picard_iterations = 0;
  double wall_seconds = 0;
};

RandomPackingResult random_packing_flow(const RandomPackingCase& c);

} // namespace airgrain::meshfree
