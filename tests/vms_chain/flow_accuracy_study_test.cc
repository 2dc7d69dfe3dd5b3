// Accuracy against cost of the air solver (label slow; the table is quoted in docs/chain.md):
// cells per half circle and element degree against the drag error and the wall time.
//   Stokes, sphere in a tube lambda = 0.4, against Bohlin (1960): wall time the median of 3;
//   Re = 10, unbounded (box half-width 30 d), against the finest Q2 mesh and Clift et al. (1978).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "vms_chain/axisymmetric_flow.h"

using namespace airgrain::chain;

namespace {
AxisymmetricFlowSettings tube(unsigned cells, unsigned degree) {
  AxisymmetricFlowSettings s;
  s.bead_radius = 1;
  s.tube_radius = 2.5;
  s.upstream_length = s.downstream_length = 5 * s.tube_radius;
  s.cells_per_half_circle = cells;
  s.degree = degree;
  s.stokes = true;
  s.density = s.viscosity = s.stream_velocity = 1;
  return s;
}
AxisymmetricFlowSettings sphere(unsigned cells, unsigned degree) {
  AxisymmetricFlowSettings s;
  s.bead_radius = 0.5;
  s.tube_radius = s.upstream_length = s.downstream_length = 30;
  s.cells_per_half_circle = cells;
  s.degree = degree;
  s.density = s.stream_velocity = 1;
  s.viscosity = 0.1;
  return s;
}
} // namespace

TEST(FlowAccuracyStudy, DragErrorAgainstCost) {
  const double k_ref = bohlin_wall_factor(0.4), cd_clift = clift_grace_weber_drag_coefficient(10);
  struct Row {
    unsigned degree, cells, dofs_tube, dofs_sphere;
    double k_err, t_tube, cd, t_sphere;
  };
  std::vector<Row> rows;
  for (const unsigned degree : {1u, 2u})
    for (const unsigned cells : {8u, 16u, 32u, 64u}) {
      Row row{degree, cells, 0, 0, 0, 0, 0, 0};
      std::vector<double> times;
      for (int rep = 0; rep < 3; ++rep) {
        AxisymmetricFlow f(tube(cells, degree));
        const auto& r = f.solve();
        ASSERT_TRUE(r.converged) << r.message;
        row.k_err = r.bead_force[0].axial / (6 * M_PI) / k_ref - 1;
        row.dofs_tube = r.n_dofs;
        times.push_back(r.wall_seconds);
      }
      std::sort(times.begin(), times.end());
      row.t_tube = times[1];
      AxisymmetricFlow f(sphere(cells, degree));
      const auto& r = f.solve();
      ASSERT_TRUE(r.converged) << r.message;
      row.cd = r.bead_force[0].axial / (0.5 * M_PI * 0.25);
      row.dofs_sphere = r.n_dofs;
      row.t_sphere = r.wall_seconds;
      rows.push_back(row);
    }
  const double cd_best = rows.back().cd;
  std::printf("| degree | cells per half circle | Stokes tube dofs | K error vs Bohlin | wall [s] "
              "(median of 3) | Re 10 dofs | C_D error vs finest Q2 | C_D vs Clift | wall [s] |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| Q%u | %u | %u | %+.3f %% | %.3f | %u | %+.3f %% | %+.2f %% | %.2f |\n", r.degree,
                r.cells, r.dofs_tube, 100 * r.k_err, r.t_tube, r.dofs_sphere,
                100 * (r.cd / cd_best - 1), 100 * (r.cd / cd_clift - 1), r.t_sphere);
  // Q1 must converge: the finest Q1 within 1 % of Bohlin and of the finest Q2.
  EXPECT_LT(std::abs(rows[3].k_err), 0.01);
  EXPECT_LT(std::abs(rows[3].cd / cd_best - 1), 0.01);
}
