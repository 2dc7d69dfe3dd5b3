// Stokes drag of a simple cubic array of spheres (3D) against Zick & Homsy (1982): one sphere in a
// periodic cube driven by a uniform body force (meshfree/periodic_array.h), with the near-surface
// treatment of docs/meshfree.md §4 (normal node layer, wide one-sided surface stencils, surface
// pressure extrapolated from the pore nodes).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "meshfree/periodic_array.h"
#include "tests/measured.h"

using namespace airgrain::meshfree;

namespace {
PeriodicArrayResult run(double c, double nodes_per_diameter) {
  PeriodicArrayCase pc;
  pc.solid_fraction = c;
  pc.nodes_per_diameter = nodes_per_diameter;
  pc.order = 2;
  return periodic_array_drag(pc);
}
std::string label(double c, double npd) {
  return "c=" + std::to_string(c).substr(0, 5) + ", " + std::to_string(int(npd)) + "/diameter";
}
} // namespace

TEST(SphereArray, StokesDragMatchesZickHomsyAtThreeSolidFractions) {
  // (solid fraction, nodes per diameter): the cheapest resolution of each fraction whose error in
  // the study of docs/meshfree.md §4 is below 5 % (c = 0.125 costs 8x more nodes per diameter^3)
  const double cases[3][2] = {{0.125, 6}, {0.216, 8}, {0.343, 10}};
  for (const auto& cs : cases) {
    const auto r = run(cs[0], cs[1]);
    const double target = zick_homsy_simple_cubic(cs[0]);
    // 6 %: measured errors -5.1 % (0.125/6), -4.7 % (0.216/8), -5.1 % (0.343/10); the choice of
    // the pore nodes of the pressure extrapolation alone moves K by up to 4 % at these spacings
    // and node layouts scatter by a few per cent (docs/meshfree.md §4)
    airgrain::testing::report_measured("meshfree sphere-array drag K, " + label(cs[0], cs[1]),
                                       r.drag_factor, target, 0.06 * target,
                                       "Zick & Homsy 1982, Table 2 (simple cubic)");
    EXPECT_NEAR(r.drag_factor, target, 0.06 * target) << "c = " << cs[0];
    // momentum conservation: the surface traction balances the body force on the air; 6 %
    // (measured 4.3 %, 4.1 %, 1.7 %)
    airgrain::testing::report_measured(
        "meshfree sphere-array momentum balance, " + label(cs[0], cs[1]), r.force_balance_error, 0,
        0.06, "conservation: traction = f V_air");
    EXPECT_LT(r.force_balance_error, 0.06) << "c = " << cs[0];
  }
}

TEST(SphereArray, DragErrorShrinksWithNodesPerDiameter) {
  // c = 0.343 (the smallest cell): |error| 17.8 % at 6, 10.0 % at 8, 5.1 % at 10 nodes/diameter
  const double c = 0.343, target = zick_homsy_simple_cubic(c);
  double previous = 1e9;
  for (double npd : {6.0, 8.0, 10.0}) {
    const double err = std::abs(run(c, npd).drag_factor / target - 1);
    airgrain::testing::report_measured("meshfree sphere-array |K error|, " + label(c, npd), err, 0,
                                       0.2, "Zick & Homsy 1982, Table 2 (simple cubic)");
    EXPECT_LT(err, previous) << npd << " nodes per diameter";
    previous = err;
  }
  EXPECT_LT(previous, 0.06); // the tolerance of the test above
}
