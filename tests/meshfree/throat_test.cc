// Narrow throats in the dense bed of the chain scene (issue #7, hard case "grains moving through
// the cloud ... stay stable"; docs/meshfree.md §7b). The moving bed stopped at 1.66e-3 s: a
// regenerated cloud's air step grew a complex mode (|mu| 1.27 per BDF2 step) on the layer nodes
// (R + h/2) of grains facing each other across throats 1-1.5 h wide, where the two grains'
// layers lie closer than h/2 to each other (node_cloud.h). The same mode is found in the settled
// bed at rest for some lattice jitter seeds (measured with a scratch driver: seeds 2 and 3 of
// 1-8 grow x1.33 per step, seed 6 x1.7; with one layer per throat none of the eight). Two remedies,
// both used by the scene: the layer separation rule of node_cloud.h (one layer per narrow throat)
// and the cloud check of moving_grains.h (another lattice seed when the step map of a cloud grows).
#include <array>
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

// the scene's air (cases/meshfree_chain_scene_small.prm, scene_parameters.cc): unsteady Stokes
// at dt_air = 4 DEM steps (4.5e-6 s), linear surface pressure, zero-mean pressure, tau floor
// 0.0375 h^2/nu
FlowSettings scene_air(const Bed& bed) {
  const double h = bed.cloud.cloud.spacing;
  FlowSettings fs;
  fs.model = FlowModel::stokes;
  fs.wall_pressure_order = 1;
  fs.pressure_level = PressureLevel::zero_mean;
  fs.dt = 4 * bed.dem_dt;
  fs.tau_dt_floor = 0.0375 * h * h * fs.density / fs.viscosity;
  return fs;
}

} // namespace

// Lattice seed 3 of the settled bed. With both layers kept in the narrow throats (the old rule)
// the cloud check finds the perturbation growing (measured x287 over 20 steps, x1.33 per step:
// the mode of the moving bed's regenerated clouds), rejects the cloud and uses seed 4 (measured
// x0.84); a restart given that seed builds the same cloud without checking. With one layer per
// throat (layer separation h/2, the scene's default) seed 3 itself decays (measured x0.83).
// 1 is the bound: a stable step map shrinks the perturbation; the window starts after 40 steps
// so that the fast decaying part of the random start is gone, and the slow decaying modes leave
// ~0.99 per step.
TEST(NarrowThroats, OneLayerPerThroatOrTheCloudCheckRemoveTheGrowingMode) {
  const Bed bed = settled_bed();
  const FlowSettings fs = scene_air(bed);
  MovingCloudSettings<2> ms = bed.cloud;
  ms.cloud.seed = 3;
  ms.cloud.layer_separation = 0; // the old rule
  ms.check_tries = 4;
  const MovingGrainFlow<2> checked(ms, fs, bed.grains);
  const CloudCheckCounts& c = checked.cloud_checks();
  ASSERT_EQ(c.last_growths.size(), 2u);
  const double old_rule = c.last_growths[0];
  std::printf("cloud check, both throat layers: %d checked, %d rejected, %d unresolved, seed %u; "
              "growth over the last 20 of 60 steps: seed 3 x%.4g, seed 4 x%.4f\n",
              c.checked, c.rejected, c.unresolved, checked.cloud_seed(), old_rule,
              c.last_growths[1]);
  airgrain::testing::report_measured(
      "meshfree dense bed, lattice seed 3, both throat layers: perturbation growth over 20 steps",
      old_rule, 287, 0.5, "the mode of the regenerated clouds (x1.33 per step)");
  EXPECT_GT(old_rule, 1.0);
  EXPECT_EQ(c.rejected, 1);
  EXPECT_EQ(c.unresolved, 0);
  EXPECT_EQ(checked.cloud_seed(), 4u);
  EXPECT_LT(c.last_growths[1], 1.0);
  EXPECT_EQ(c.largest_accepted_growth, c.last_growths[1]);
  const MovingGrainFlow<2> restarted(ms, fs, bed.grains, checked.state().cloud_seed);
  EXPECT_EQ(restarted.cloud_checks().checked, 0);
  ASSERT_EQ(restarted.cloud().size(), checked.cloud().size());
  for (std::size_t i = 0; i < checked.cloud().size(); ++i)
    EXPECT_EQ((restarted.cloud().x[i] - checked.cloud().x[i]).norm(), 0.0);

  // the layer rule: seed 3 passes the check at the first try
  ms.cloud.layer_separation = 0.5;
  const MovingGrainFlow<2> one_layer(ms, fs, bed.grains);
  ASSERT_EQ(one_layer.cloud_checks().last_growths.size(), 1u);
  const double new_rule = one_layer.cloud_checks().last_growths[0];
  std::printf("one layer per narrow throat: seed 3 x%.4f\n", new_rule);
  airgrain::testing::report_measured(
      "meshfree dense bed, lattice seed 3, one layer per throat: growth over 20 steps", new_rule,
      0.83, 0.1, "decaying");
  EXPECT_LT(new_rule, 1.0);
  EXPECT_EQ(one_layer.cloud_seed(), 3u);
}

// The path where every try grows (moving_grains.h): with a bound no cloud can meet (a growth of
// 1e-6 over the window), all check_tries clouds are rejected, the generation counts as
// unresolved, and the cloud used is the least growing of the tries, rebuilt from its seed, not
// the last one tried: of seeds 4-6 under the old throat rule, seed 6 grows (measured x1.86 over
// the window; x0.84 for seeds 4 and 5), so the least growing is an earlier one. A restart given
// its seed builds the same cloud.
TEST(NarrowThroats, WhenEveryTryGrowsTheLeastGrowingCloudIsUsed) {
  const Bed bed = settled_bed();
  const FlowSettings fs = scene_air(bed);
  MovingCloudSettings<2> ms = bed.cloud;
  ms.cloud.seed = 4;
  ms.cloud.layer_separation = 0; // the old rule: seed 6 grows
  ms.check_tries = 3;
  ms.check_max_growth = 1e-6;
  const MovingGrainFlow<2> flow(ms, fs, bed.grains);
  const CloudCheckCounts& c = flow.cloud_checks();
  ASSERT_EQ(c.last_growths.size(), 3u);
  std::size_t least = 0;
  for (std::size_t k = 1; k < c.last_growths.size(); ++k)
    if (c.last_growths[k] < c.last_growths[least]) least = k;
  std::printf("every try grows: seeds 4-6 x%.4g, x%.4g, x%.4g; %d checked, %d rejected, %d "
              "unresolved; seed used %u\n",
              c.last_growths[0], c.last_growths[1], c.last_growths[2], c.checked, c.rejected,
              c.unresolved, flow.cloud_seed());
  EXPECT_EQ(c.checked, 3);
  EXPECT_EQ(c.rejected, 3);
  EXPECT_EQ(c.unresolved, 1);
  EXPECT_GT(c.last_growths[2], 1.0); // seed 6 grows, so the last try is not the least
  EXPECT_NE(least, 2u);
  EXPECT_EQ(flow.cloud_seed(), 4u + unsigned(least));
  EXPECT_EQ(c.largest_accepted_growth, c.last_growths[least]);
  // the cloud in use is the one of that seed
  const MovingGrainFlow<2> again(ms, fs, bed.grains, flow.state().cloud_seed);
  EXPECT_EQ(again.cloud_checks().checked, 0);
  ASSERT_EQ(again.cloud().size(), flow.cloud().size());
  for (std::size_t i = 0; i < flow.cloud().size(); ++i)
    EXPECT_EQ((again.cloud().x[i] - flow.cloud().x[i]).norm(), 0.0);
}

// The pressure stabilization next to the surfaces (vms_flow.h, PressureStabilization). With the
// consistent form, div grad p_h of the first pore layer's one-sided stencils makes the continuity
// term anti-dissipative across throats narrower than ~1.5 h: the throat modes above, and in a bed
// of a few hundred grains one in every cloud (docs/meshfree.md §7e). With div u - f (tau/rho)
// Lap p = 0 at those nodes (f = 2, the scene's) the same clouds decay. Both forms are computed,
// so that the test fails if the bed stops having the mode it is about (the consistent growth
// must exceed 1) as much as if the remedy stops removing it. Measured with a scratch driver of
// the same bed: the 240-grain cloud x3.8e5 (consistent) against x0.85; 960 grains (not here:
// 75 s a cloud) x276 and more on four of four clouds against x0.81 (two clouds).
TEST(NarrowThroats, TheLaplacianNearSurfacesRemovesTheThroatModes) {
  auto growths = [](const Bed& bed, unsigned seed, double layer_separation, LinearSolver solver) {
    std::array<double, 2> g{};
    for (int k = 0; k < 2; ++k) {
      FlowSettings fs = scene_air(bed);
      fs.solver = solver;
      fs.pressure_stabilization = k == 0 ? PressureStabilization::consistent
                                         : PressureStabilization::laplacian_near_surfaces;
      MovingCloudSettings<2> ms = bed.cloud;
      ms.cloud.seed = seed;
      ms.cloud.layer_separation = layer_separation;
      ms.check_tries = 1;
      const MovingGrainFlow<2> flow(ms, fs, bed.grains);
      g[k] = flow.cloud_checks().last_growths.at(0);
    }
    return g;
  };
  // the 60-grain bed, lattice seed 3 with both throat layers (the first test's x287)
  const auto small = growths(settled_bed(), 3, 0.0, LinearSolver::direct);
  // 240 grains (48 per row), seed 1, one layer per throat: the scene's rule; the block solver
  // (UMFPACK's check of this cloud takes 227 s, the block solver's 12-16 s, with the same growth
  // to 1 %, meshfree_block_solver_test)
  const auto wide = growths(settled_bed(48), 1, 0.5, LinearSolver::trilinos_block);
  std::printf("growth over 20 of 60 steps, consistent against laplacian near surfaces: 60 grains "
              "(seed 3, both layers) x%.4g against x%.4f; 240 grains (seed 1) x%.4g against "
              "x%.4f\n",
              small[0], small[1], wide[0], wide[1]);
  airgrain::testing::report_measured(
      "meshfree 240-grain bed, laplacian near surfaces: perturbation growth over 20 steps", wide[1],
      0.85, 0.1, "decaying (consistent: x3.8e5)");
  EXPECT_GT(small[0], 1.0);
  EXPECT_GT(wide[0], 1.0);
  // a stable step map shrinks the perturbation (the bound of the first test)
  EXPECT_LT(small[1], 1.0);
  EXPECT_LT(wide[1], 1.0);
}
