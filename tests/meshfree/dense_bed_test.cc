// The dense bed of the chain scene at rest (issue #7, hard case "grains closer than the node
// spacing ... stay stable"; docs/meshfree.md §7b): the 60-grain bed of
// cases/meshfree_chain_scene_small.prm, settled by the DEM, held fixed, air started from rest and
// driven by the scene's 65 Pa, unsteady Stokes (BDF2) at the scene's dt_air = 5e-6 s.
//
// With an order-2 extrapolation of the surface pressure the discrete operator has a real
// eigenvalue lambda ~ 0.96 / tau (tau ~ dt / 3 under BDF2: the pressure stabilization), a mode on
// the pore nodes at R + h/2 next to the surfaces; BDF2 amplifies it x1.65 per step and max |u|
// passes the steady value within ~20 steps. With the pressure pinned at one node a slower mode
// lives next to that node (the pressure grows to ~15 x dp within 60 steps). The scene's settings
// (linear surface-pressure extrapolation, zero-mean pressure level) remove both: the transient
// must approach the steady Stokes state from below with decaying increments.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "meshfree/moving_grains.h"
#include "tests/measured.h"
#include "tests/meshfree/dense_bed.h"

using namespace airgrain;
using namespace airgrain::meshfree;
using airgrain::meshfree::test_beds::Bed;
using airgrain::meshfree::test_beds::settled_bed;

namespace {

struct BedRun {
  double steady_umax = 0;            // m/s, steady Stokes on the same cloud
  std::vector<double> umax, norm, p; // per step: max |u|, |u|_2 over pore nodes, max |p'|
};

BedRun run_bed(int surface_pressure_order, PressureLevel level, int steps) {
  const Bed bed = settled_bed();
  const auto& g = bed.grains;
  const auto& ms = bed.cloud;
  const double height = bed.height;
  FlowSettings fs;
  fs.model = FlowModel::stokes;
  fs.body_force = {0, 65.0 / height, 0}; // dp = 65 Pa as a mean gradient (assembly.h)
  fs.wall_pressure_order = surface_pressure_order;
  fs.pressure_level = level;
  BedRun out;
  auto umax_of = [](const VmsFlow<2>& f) {
    double m = 0;
    for (Eigen::Index i = 0; i < f.u[0].size(); ++i)
      m = std::max(m, std::hypot(f.u[0][i], f.u[1][i]));
    return m;
  };
  {
    MovingGrainFlow<2> steady(ms, fs, g); // dt = 0: the steady equations
    steady.advance();
    out.steady_umax = umax_of(steady.flow());
  }
  fs.dt = 5e-6;
  MovingGrainFlow<2> air(ms, fs, g);
  for (int k = 0; k < steps; ++k) {
    air.advance();
    const auto& f = air.flow();
    double n2 = 0;
    for (std::size_t i = 0; i < air.cloud().size(); ++i)
      if (air.cloud().kind[i] == NodeKind::pore)
        n2 += f.u[0][i] * f.u[0][i] + f.u[1][i] * f.u[1][i];
    out.umax.push_back(umax_of(f));
    out.norm.push_back(std::sqrt(n2));
    out.p.push_back(f.p.cwiseAbs().maxCoeff());
  }
  return out;
}

} // namespace

TEST(DenseBed, BedAtRestApproachesTheSteadyStokesFlowWithoutGrowingModes) {
  const int steps = 40; // 2e-4 s: twice the small scene's end time
  const BedRun r = run_bed(1, PressureLevel::zero_mean, steps);
  const auto increment = [&](int k) { return r.norm[k] - r.norm[k - 1]; };
  std::printf("steady max|u| %.3f m/s; after %d steps max|u| %.3f, max|p'| %.1f Pa; |u|_2 "
              "increments step 10 %.3f, last %.3f\n",
              r.steady_umax, steps, r.umax.back(), r.p.back(), increment(9), increment(steps - 1));
  airgrain::testing::report_measured("meshfree dense bed at rest: max|u| after 40 steps / steady",
                                     r.umax.back() / r.steady_umax, 0.5, 0.5,
                                     "started from rest below the steady Stokes state");
  airgrain::testing::report_measured(
      "meshfree dense bed at rest: last |u|_2 increment / increment at step 10",
      increment(steps - 1) / increment(9), 0.5, 0.5, "a decaying transient, no growing mode");
  // Started from rest under a constant drive, every mode of a stable operator rises towards the
  // steady state without passing it by much: max |u| stays below the steady max |u| (measured
  // 0.39 of it; the growing mode of order 2 passes it by orders of magnitude)
  EXPECT_LT(r.umax.back(), r.steady_umax);
  // the transient decays: the growth of |u|_2 per step shrinks (measured 0.6 of the step-10
  // increment; a growing mode makes it grow x1.65 per step)
  EXPECT_LT(increment(steps - 1), increment(9));
  EXPECT_GT(increment(steps - 1), 0);
  // the periodic pressure stays of the order of the driving 65 Pa (measured ~70 Pa; with the
  // pinned node ~460 Pa after 40 steps and rising)
  EXPECT_LT(r.p.back(), 2 * 65.0);
}

// The same bed with the former settings (order-2 surface pressure, pinned pressure): the growing
// mode is there, so the test above can fail. Kept short: 25 steps show the x1.65 growth.
TEST(DenseBed, OrderTwoSurfacePressureHasTheGrowingMode) {
  const int steps = 25;
  const BedRun r = run_bed(2, PressureLevel::pinned_node, steps);
  const double growth = r.norm[steps - 1] / r.norm[steps - 2];
  std::printf("order 2, pinned: max|u| %.3g m/s after %d steps (steady %.3g), |u|_2 growth per "
              "step %.3f\n",
              r.umax.back(), steps, r.steady_umax, growth);
  airgrain::testing::report_measured(
      "meshfree dense bed, order-2 surface pressure: growth per step", growth, 1.65, 0.2,
      "BDF2 root of lambda dt = 2.9");
  EXPECT_GT(growth, 1.3);
  EXPECT_GT(r.umax.back(), r.steady_umax);
}
