// Small air steps in the dense bed of the chain scene (issue #7; docs/meshfree.md §7b): the
// residual-based tau of vms_flow.h with and without the scene's floor on its time step.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "meshfree/moving_grains.h"
#include "tests/measured.h"
#include "tests/meshfree/dense_bed.h"

using namespace airgrain;
using namespace airgrain::meshfree;
using airgrain::meshfree::test_beds::Bed;
using airgrain::meshfree::test_beds::settled_bed;

namespace {

// Growth of a perturbation in the bed at rest with the scene's settings (linear surface pressure,
// zero-mean pressure, Stokes, no drive: the homogeneous problem, whose solution must decay): a
// random velocity on the pore nodes, then `steps` air steps of dt (BDF1, then BDF2 as in the
// scene) with tau's time-step floor `tau_floor` (s). Returns |u|_2 over the pore nodes per step.
std::vector<double>
perturbation_norms(const Bed& bed, double dt, double tau_floor, int steps,
                   PressureStabilization stabilization = PressureStabilization::consistent) {
  FlowSettings fs;
  fs.pressure_stabilization = stabilization;
  fs.model = FlowModel::stokes;
  fs.wall_pressure_order = 1;
  fs.pressure_level = PressureLevel::zero_mean;
  fs.dt = dt;
  fs.tau_dt_floor = tau_floor;
  MovingGrainFlow<2> air(bed.cloud, fs, bed.grains);
  auto s = air.state();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (std::size_t i = 0; i < air.cloud().size(); ++i)
    for (int c = 0; c < 2; ++c)
      s.u[c][i] = air.cloud().kind[i] == NodeKind::pore ? normal(rng) : 0.0;
  air.restore(s);
  std::vector<double> norms;
  for (int k = 0; k < steps; ++k) {
    air.advance();
    double n2 = 0;
    for (std::size_t i = 0; i < air.cloud().size(); ++i)
      if (air.cloud().kind[i] == NodeKind::pore)
        n2 += std::pow(air.flow().u[0][i], 2) + std::pow(air.flow().u[1][i], 2);
    norms.push_back(std::sqrt(n2));
  }
  return norms;
}

} // namespace

// Small air steps (issue #7: the moving bed stopped at 3e-4 s once the Courant control had halved
// dt_air to 2.3e-6 and 1.1e-6 s). With the classic tau, tau ~ dt / (2 beta0) and the pressure
// stabilization fades with dt: below tau ~ 2.3e-6 s a real mode with lambda ~ +1 nu/h^2 grows
// (|mu| of the BDF2 step map 1.024 at 4.5e-6 s, 1.053 at 1.1e-6 s; Arnoldi, docs/meshfree.md
// §7b). The scene's floor on tau's time step (`Air/tau time step floor` = 0.0375 h^2/nu) keeps tau
// at its value at dt = 7.5e-6 s (largest |mu| 0.9957 at 4.5e-6 s, 0.9974 at 2.3e-6 s). Measured
// here as the growth of a random perturbation of the homogeneous problem over the last 20 of 50
// BDF2 steps at dt_air = 2 DEM steps (2.3e-6 s), the smallest air step the small case reaches.
TEST(DenseBed, TauTimeStepFloorRemovesTheSlowModeAtSmallSteps) {
  const Bed bed = settled_bed();
  const double h = bed.cloud.cloud.spacing, nu = 1.82e-5 / 1.2;
  const double floor = 0.0375 * h * h / nu; // the scene's default, s
  const double dt = 2 * bed.dem_dt;
  const int steps = 50, window = 20;
  auto growth = [&](double tau_floor) {
    const auto n = perturbation_norms(bed, dt, tau_floor, steps);
    return n[steps - 1] / n[steps - 1 - window];
  };
  const double classic = growth(0), floored = growth(floor);
  std::printf("perturbation |u|_2 over the last %d of %d BDF2 steps of %.3g s: classic tau x%.4f, "
              "tau floor %.3g s x%.4f\n",
              window, steps, dt, classic, floor, floored);
  airgrain::testing::report_measured(
      "meshfree dense bed, dt 2.3e-6 s, classic tau: perturbation growth over 20 steps", classic,
      1.05, 0.1, "the slow mode of the fading stabilization (|mu| 1.02-1.05 per step by Arnoldi)");
  airgrain::testing::report_measured(
      "meshfree dense bed, dt 2.3e-6 s, tau floor 0.0375 h^2/nu: growth over 20 steps", floored,
      0.87, 0.1, "decaying (largest |mu| 0.9974 per step by Arnoldi)");
  // The classic tau: the perturbation grows. 1 is the limit (a stable step map shrinks it); the
  // window starts after 30 steps so that the fast decaying part of the random start is gone, but
  // slow decaying modes are still in it and pull the measured growth below the mode's own
  // 1.02^20 ~ 1.5 (measured 1.050)
  EXPECT_GT(classic, 1.0);
  // with the floor every mode decays: the perturbation shrinks over the window (measured 0.868)
  EXPECT_LT(floored, 1.0);
}

// BDF2 below 0.27 x the tau floor (vms_flow.h, bdf2_min_step_over_tau_floor): with the consistent
// pressure stabilization a complex pair lambda ~ (0.42 +- 1.8 i) / tau of the semi-discrete
// operator is not damped there, so the scene refused such steps. With the Laplacian form next to
// the surfaces (PressureStabilization::laplacian_near_surfaces, the scene's default since the
// thirteenth session) the pair is gone: measured with a scratch driver on this bed's lattice seeds
// 1-6 at dt = 0.1, 0.25, 0.5 and 1 DEM step (0.015-0.15 x the floor) every perturbation decays
// (x0.92-0.97 over 20 steps; the consistent form at 1 DEM step grows on two of six, x1.056 and
// x2.26), and on the 240-grain bed's seeds 1-2 at 1 DEM step (x0.96). Here: one DEM step
// (1.13e-6 s = 0.15 x the floor), 60 steps, the last 20. Both are computed so that the test fails
// if this bed stops showing the pair as much as if the remedy stops removing it.
TEST(DenseBed, LaplacianNearSurfacesKeepsBdf2StableBelowTheFloorRange) {
  Bed bed = settled_bed();
  // a seed whose consistent step map grows at this step (scratch driver's cloud: x2.26; this
  // test's: x35.5 against x0.918)
  bed.cloud.cloud.seed = 5;
  const double h = bed.cloud.cloud.spacing, nu = 1.82e-5 / 1.2;
  const double floor = 0.0375 * h * h / nu; // the scene's default, s
  const double dt = bed.dem_dt;
  ASSERT_LT(dt, bdf2_min_step_over_tau_floor * floor);
  const int steps = 60, window = 20;
  auto growth = [&](PressureStabilization ps) {
    const auto n = perturbation_norms(bed, dt, floor, steps, ps);
    return n[steps - 1] / n[steps - 1 - window];
  };
  const double consistent = growth(PressureStabilization::consistent);
  const double laplacian = growth(PressureStabilization::laplacian_near_surfaces);
  std::printf("perturbation |u|_2 over the last %d of %d BDF2 steps of %.3g s (%.2f x the tau "
              "floor): consistent x%.4f, laplacian near surfaces x%.4f\n",
              window, steps, dt, dt / floor, consistent, laplacian);
  airgrain::testing::report_measured(
      "meshfree dense bed, dt 0.15 x tau floor, laplacian near surfaces: growth over 20 steps",
      laplacian, 0.92, 0.05, "decaying (consistent: growing)");
  EXPECT_GT(consistent, 1.0);
  // 1: a stable step map shrinks the perturbation; at this small step the slowest physical modes
  // decay by only ~0.3 % per step, so the measured value lies near 0.92, not the 0.82 of 4 steps
  EXPECT_LT(laplacian, 1.0);
}
