// The block-preconditioned FGMRES solver of the mesh-free air (meshfree/block_preconditioner.h,
// issue #7 item 2: sparse solves through Trilinos, AMG-preconditioned Krylov) against the direct
// UMFPACK solve of the same systems: the steady sphere array (Stokes with both steady Schur
// approximations, and Newton at Re 5), the commutator's bounded iterations at 16 per diameter, the
// unsteady dense bed of the chain scene with the zero-mean pressure and its cloud check.
// docs/meshfree.md §5 gives the iteration counts and the cost against the direct solve.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "meshfree/moving_grains.h"
#include "meshfree/periodic_array.h"
#include "tests/measured.h"
#include "tests/meshfree/dense_bed.h"

using namespace airgrain;
using namespace airgrain::meshfree;

namespace {

// FGMRES stops at a relative residual of 1e-10 (BlockSolverSettings::tolerance); the solution
// differs from the LU's by at most that times the system's condition number on the modes that
// carry it. 1e-7 relative on K (a weighted mean of the traction) leaves room for a condition of
// 1e3 on those modes; measured: the same K to 7 digits.
constexpr double same_solution = 1e-7;

PeriodicArrayCase dense_array() {
  PeriodicArrayCase c;
  c.solid_fraction = 0.343; // Zick & Homsy's densest tabulated simple cubic array but one
  c.nodes_per_diameter = 8;
  return c;
}

double max_abs(const Eigen::VectorXd& v) {
  return v.cwiseAbs().maxCoeff();
}

// the chain scene's air on its dense bed (scene_parameters.cc): unsteady Stokes at 4 DEM steps,
// linear surface pressure, zero-mean pressure, tau's time-step floor 0.0375 h^2 / nu
FlowSettings scene_air(const test_beds::Bed& bed) {
  FlowSettings fs;
  fs.model = FlowModel::stokes;
  fs.wall_pressure_order = 1;
  fs.pressure_level = PressureLevel::zero_mean;
  fs.dt = 4 * bed.dem_dt;
  fs.tau_dt_floor = 0.0375 * std::pow(bed.cloud.cloud.spacing, 2) * fs.density / fs.viscosity;
  return fs;
}

} // namespace

TEST(BlockSolver, SteadyStokesOnTheSphereArrayGivesTheDirectSolution) {
  PeriodicArrayCase c = dense_array();
  const PeriodicArrayResult direct = periodic_array_drag(c);
  c.solver = LinearSolver::trilinos_block;
  // the default steady Schur approximation (least-squares commutator), then SIMPLE + I/mu
  const PeriodicArrayResult block = periodic_array_drag(c);
  c.steady_schur = SchurApproximation::viscous;
  const PeriodicArrayResult viscous = periodic_array_drag(c);
  EXPECT_NEAR(block.drag_factor / direct.drag_factor, 1.0, same_solution);
  EXPECT_NEAR(block.force_balance_error, direct.force_balance_error, same_solution);
  EXPECT_NEAR(viscous.drag_factor / direct.drag_factor, 1.0, same_solution);
  airgrain::testing::report_measured("meshfree block solver: Stokes K / direct K (c 0.343, 8/d)",
                                     block.drag_factor / direct.drag_factor, 1.0, same_solution,
                                     "UMFPACK on the same system");
}

TEST(BlockSolver, LeastSquaresCommutatorKeepsTheSteadyIterationsBoundedUnderRefinement) {
  // 16 nodes per diameter (4584 nodes), where UMFPACK takes ~6 min: the two steady Schur
  // approximations solve the same system to the same 1e-10 residual, so they give the same K;
  // SIMPLE + I/mu under-weights the long waves the finer cloud resolves (measured: 39, 94, 923
  // iterations at 8, 12, 16 per diameter), the commutator approximates B2 A^-1 B1 itself (17, 36,
  // 42). The bound 100 leaves room for a different ML aggregation on another build and still
  // fails if the commutator degrades to the viscous one's growth.
  PeriodicArrayCase c = dense_array();
  c.nodes_per_diameter = 16;
  c.solver = LinearSolver::trilinos_block;
  const PeriodicArrayResult commutator = periodic_array_drag(c);
  c.steady_schur = SchurApproximation::viscous;
  const PeriodicArrayResult viscous = periodic_array_drag(c);
  EXPECT_NEAR(commutator.drag_factor / viscous.drag_factor, 1.0, same_solution);
  EXPECT_GT(commutator.krylov_iterations, 0);
  EXPECT_LE(commutator.krylov_iterations, 100);
  EXPECT_LT(commutator.krylov_iterations, viscous.krylov_iterations);
  std::printf("16 nodes per diameter, %zu nodes: FGMRES iterations %d (least-squares commutator) "
              "against %d (SIMPLE + I/mu); %.1f s against %.1f s\n",
              commutator.nodes, commutator.krylov_iterations, viscous.krylov_iterations,
              commutator.wall_seconds, viscous.wall_seconds);
}

TEST(BlockSolver, NewtonAtReynoldsFiveOnTheSphereArrayGivesTheDirectSolution) {
  // the Oseen/Newton matrices are non-symmetric with the advection's cross-component terms
  PeriodicArrayCase c = dense_array();
  c.reynolds = 5;
  c.density_updates = 0;
  c.relaxation = 1;
  c.newton_after = 0;
  const PeriodicArrayResult direct = periodic_array_drag(c);
  c.solver = LinearSolver::trilinos_block;
  const PeriodicArrayResult block = periodic_array_drag(c);
  // the Newton iteration stops at a relative change of 1e-9 (FlowSettings::tolerance) either
  // way; the linear solves agree to 1e-10, so the iterates agree and their count may differ by
  // the one at the threshold (measured: 5 against 6)
  EXPECT_LE(std::abs(block.picard_iterations - direct.picard_iterations), 1);
  EXPECT_NEAR(block.reynolds / direct.reynolds, 1.0, same_solution);
  EXPECT_NEAR(block.drag_factor / direct.drag_factor, 1.0, same_solution);
}

TEST(BlockSolver, UnsteadyDenseBedWithZeroMeanPressureGivesTheDirectSolution) {
  // the chain scene's air: 60 settled grains, BDF1 then BDF2 steps of 4.5e-6 s, Stokes, linear
  // surface pressure, one zero-mean multiplier, driven by the scene's 65 Pa over the box height
  const test_beds::Bed bed = test_beds::settled_bed();
  FlowSettings fs = scene_air(bed);
  fs.body_force[1] = 65 / bed.height;
  MovingGrainFlow<2> direct(bed.cloud, fs, bed.grains);
  fs.solver = LinearSolver::trilinos_block;
  MovingGrainFlow<2> block(bed.cloud, fs, bed.grains);
  int most_iterations = 0;
  for (int k = 0; k < 4; ++k) {
    ASSERT_GT(direct.advance(), 0);
    ASSERT_GT(block.advance(), 0);
    most_iterations = std::max(most_iterations, block.flow().krylov_iterations());
  }
  const double u_scale = std::max(max_abs(direct.flow().u[0]), max_abs(direct.flow().u[1]));
  double du = 0;
  for (int c = 0; c < 2; ++c) du = std::max(du, max_abs(block.flow().u[c] - direct.flow().u[c]));
  const double dp = max_abs(block.flow().p - direct.flow().p);
  EXPECT_LT(du / u_scale, same_solution);
  // the residual norm that FGMRES drives to 1e-10 is dominated by the momentum rows (entries
  // ~ mu / h^2 against ~ 1 / h in the continuity rows), so p is held less tightly than u:
  // measured 3.5e-7 of max |p|
  EXPECT_LT(dp / max_abs(direct.flow().p), 10 * same_solution);
  // the SIMPLE Schur complement is close to the exact one when the mass term dominates: a few
  // dozen FGMRES iterations (measured 12-20 in the scene); hundreds would mean it has degraded
  EXPECT_LT(most_iterations, 100);
  std::printf("dense bed: %zu nodes, largest FGMRES iterations per step %d, |du|/|u| %.2e, "
              "|dp|/|p| %.2e\n",
              block.cloud().size(), most_iterations, du / u_scale, dp / max_abs(direct.flow().p));
}

TEST(BlockSolver, CloudCheckOfTheDenseBedFindsTheDirectGrowths) {
  // the cloud check (MovingCloudSettings::check_tries) runs the step map of a random perturbation
  // with whichever solver the flow uses: with the block solver it must see the same growths
  test_beds::Bed bed = test_beds::settled_bed();
  bed.cloud.check_tries = 2;
  bed.cloud.check_max_growth = 0.0; // every cloud fails: both tries are run and recorded
  bed.cloud.check_steps = 30; // half the scene's 60 and 20: the same comparison, half the time
  bed.cloud.check_window = 10;
  FlowSettings fs = scene_air(bed);
  const MovingGrainFlow<2> direct(bed.cloud, fs, bed.grains);
  fs.solver = LinearSolver::trilinos_block;
  const MovingGrainFlow<2> block(bed.cloud, fs, bed.grains);
  const auto& gd = direct.cloud_checks().last_growths;
  const auto& gb = block.cloud_checks().last_growths;
  ASSERT_EQ(gd.size(), 2u);
  ASSERT_EQ(gb.size(), gd.size());
  // a ratio of two norms of the perturbation 10 steps apart; the check's block solves stop at
  // 1e-6 of the right-hand side (vms_flow.cc), and a growing mode grows their errors with it:
  // measured 7e-6 on the decaying first cloud (x0.88), 2.6e-3 on the growing second (x17.6).
  // 1 % keeps the comparison far inside the gap the check decides on (x0.8-0.88 against > x1.8)
  for (std::size_t k = 0; k < gd.size(); ++k) {
    std::printf("cloud check, try %zu: growth over the window x%.6g (direct), x%.6g (block)\n", k,
                gd[k], gb[k]);
    EXPECT_NEAR(gb[k] / gd[k], 1.0, 1e-2);
    EXPECT_EQ(gb[k] > 1.0, gd[k] > 1.0); // the same decision
  }
  // where the growing mode lives (CloudCheckCounts::last_mode_at): both solvers find the second
  // cloud's at the same place, within two spacings of a grain surface (the modes of these clouds
  // live on the pore nodes next to the surfaces of grains facing each other across a narrow
  // throat, docs/meshfree.md §7b; the spot moves by less than h between the solvers because
  // their amplitudes agree to 2.6e-3)
  const auto& md = direct.cloud_checks().last_mode_at;
  const auto& mb = block.cloud_checks().last_mode_at;
  ASSERT_EQ(md.size(), 2u);
  ASSERT_EQ(mb.size(), 2u);
  const double h = bed.cloud.cloud.spacing;
  const Point<2> spot(mb[1][0], mb[1][1]);
  EXPECT_LT(block.cloud().difference(spot, Point<2>(md[1][0], md[1][1])).norm(), h);
  double nearest = 1e300;
  for (const auto& g : bed.grains)
    nearest = std::min(nearest, block.cloud().difference(spot, g.centre).norm() - g.radius);
  std::printf("growing mode of the second cloud at (%.6f, %.6f) m, %.2f h from a grain surface\n",
              spot[0], spot[1], nearest / h);
  EXPECT_LT(nearest, 2 * h);
}
