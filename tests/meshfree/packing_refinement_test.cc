// The pressure drop through the fixed random packing of docs/meshfree.md §6 (8 spheres,
// c = 0.35, gaps >= 0.05 d, packing seed 1) resolved to 14 nodes per diameter, which the steady
// block solver reaches with the least-squares commutator (meshfree/block_preconditioner.h; with
// SIMPLE + I/mu it stops at 10, the LU at 8): the pressure drop settles at a fixed fraction of the
// lattice-Boltzmann fit for random arrays (Beetstra, van der Hoef & Kuipers 2007). Label `slow`
// (~7 min: 25 637 nodes at 14 per diameter).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "meshfree/random_packing.h"
#include "tests/measured.h"
#include "tests/meshfree/closure_gradient.h"

using namespace airgrain::meshfree;
using airgrain::meshfree::test_closures::closure_gradient;

TEST(RandomPacking, StokesPressureDropSettlesUnderRefinementToFourteenNodesPerDiameter) {
  // measured (single runs, shared machine): -dp/dx / Beetstra 0.943, 0.960, 0.951 at 10, 12, 14
  // nodes per diameter (0.885 at 8), momentum balance 1.5 %, 1.3 %, 0.2 %
  const double npd[3] = {10, 12, 14};
  double ratio[3];
  for (int k = 0; k < 3; ++k) {
    RandomPackingCase pc;
    pc.grains = 8;
    pc.solid_fraction = 0.35;
    pc.min_gap = 0.05;
    pc.packing_seed = 1;
    pc.nodes_per_diameter = npd[k];
    pc.solver = LinearSolver::trilinos_block; // the default steady Schur: the commutator
    const auto r = random_packing_flow(pc);
    ratio[k] =
        r.pressure_gradient / closure_gradient(airgrain::DragModel::beetstra, 1, 1,
                                               1 - r.solid_fraction, 1, r.superficial_velocity);
    std::printf("%g nodes per diameter: %zu nodes, -dp/dx / Beetstra %.4f, momentum balance "
                "%.2f %%, %.1f s\n",
                npd[k], r.nodes, ratio[k], 100 * r.force_balance_error, r.wall_seconds);
    // 3 %: measured 0.2-1.5 %; a resolved steady solve conserves momentum to the stencils' error
    EXPECT_LT(r.force_balance_error, 0.03) << npd[k];
  }
  // settled: the last refinement changes the ratio by less than 3 % (measured -0.9 %; from 8 to
  // 10 it rose 6.5 %), which bounds what resolution still adds at 14 per diameter ...
  EXPECT_LT(std::abs(ratio[2] - ratio[1]), 0.03);
  EXPECT_LT(std::abs(ratio[2] - ratio[1]), std::abs(ratio[1] - ratio[0]) + 0.01);
  // ... and within 8 % of the fit: the scatter between 8-sphere packings (+-5 % at c = 0.3, §6)
  // and the fit's own few per cent; Ergun lies 24 % below the fit here
  airgrain::testing::report_measured(
      "meshfree packing -dp/dx / Beetstra (LB fit), c=0.35, 14/diameter", ratio[2], 1, 0.08,
      "Beetstra, van der Hoef & Kuipers 2007 via coupled/air_forces.h");
  EXPECT_NEAR(ratio[2], 1, 0.08);
}
