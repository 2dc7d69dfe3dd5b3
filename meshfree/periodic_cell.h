#pragma once
// Helpers shared by the body-force-driven periodic cells (meshfree/periodic_array.h,
// meshfree/random_packing.h).
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "meshfree/interpolation.h"
#include "meshfree/vms_flow.h"

namespace airgrain::meshfree {

// The cell average of a velocity component over the periodic box, zero inside the grains (the
// superficial velocity U of the cell): GMLS interpolation at the midpoints of a regular grid of
// m^3 points; for a periodic incompressible flow it equals the flux through every cross-section.
double cell_average(const CloudInterpolator<3>& sample, const NodeCloud<3>& cloud,
                    const std::vector<Grain<3>>& grains, const Eigen::VectorXd& field, int m);

struct ReynoldsTarget {
  double reynolds = 0;              // target Re = rho U L / mu (0: Stokes only)
  double length = 1;                // L of Re
  int density_updates = 3;          // steady Navier-Stokes solves after the first
  double relaxation = 0.7;          // Picard under-relaxation
  int max_iterations = 60;          // Picard iterations per solve
  int refactorization_interval = 1; // FlowSettings::refactorization_interval
  int newton_after = -1;            // FlowSettings::newton_after
  // > 0: each Navier-Stokes solve marches BDF2 in pseudo-time with dt = pseudo_cfl h / U to the
  // steady state (max |u^{n+1} - u^n| < steady_tolerance max |u|, at most max_steps steps)
  // instead of the steady Picard iterations
  double pseudo_cfl = 0;
  double steady_tolerance = 1e-6;
  int max_steps = 400;
};

// The continuation settings of a case that carries ReynoldsTarget's fields under the same names
// (PeriodicArrayCase, RandomPackingCase); `length` is the L of its Re.
template <class Case> ReynoldsTarget reynolds_target(const Case& c, double length) {
  ReynoldsTarget t;
  t.reynolds = c.reynolds;
  t.length = length;
  t.density_updates = c.density_updates;
  t.relaxation = c.relaxation;
  t.max_iterations = c.max_iterations;
  t.refactorization_interval = c.refactorization_interval;
  t.newton_after = c.newton_after;
  t.pseudo_cfl = c.pseudo_cfl;
  t.max_steps = c.max_steps;
  return t;
}

struct ReynoldsReached {
  double density = 1, superficial_velocity = 0, reynolds = 0;
  int picard_iterations = 0; // over all Navier-Stokes solves
  int pseudo_steps = 0;      // over all Navier-Stokes solves (pseudo_cfl > 0)
};

// Solves the Stokes flow (solve 0), then, for a target Re, steady Navier-Stokes with rho = Re mu /
// (U L) from the last U, each solve starting from the previous one (continuation in rho):
// a fixed point on rho, rho <- rho Re / Re_measured. U is measured by `superficial`. Throws if a
// solve does not converge.
ReynoldsReached solve_at_reynolds(VmsFlow<3>& flow, const ReynoldsTarget& target,
                                  const std::function<double(const VmsFlow<3>&)>& superficial);

} // namespace airgrain::meshfree
