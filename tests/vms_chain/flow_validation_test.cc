// The air solver of airgrain-chain (vms_chain/axisymmetric_flow.h): SUPG/PSPG/LSIC-stabilized
// axisymmetric Navier–Stokes against the drag of a sphere in a tube (Stokes flow, Haberman &
// Sayre 1958 / Bohlin 1960) and of a sphere at Re 1-20 (Clift, Grace & Weber 1978), and hard cases.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "vms_chain/axisymmetric_flow.h"

using namespace airgrain::chain;
using airgrain::testing::report_measured;

namespace {

// Sphere of radius a = 1 moving at U = 1 along the axis of a tube of diameter d / lambda, in the
// frame of the sphere (wall and far field move at U), mu = 1.
AxisymmetricFlowSettings stokes_tube(double lambda, unsigned cells, unsigned degree = 2) {
  AxisymmetricFlowSettings s;
  s.bead_radius = 1;
  s.tube_radius = 1 / lambda;
  // 2 tube diameters up- and downstream: the disturbance of Stokes flow in a tube decays like
  // exp(-4.5 z / D) (Happel & Brenner 1965 §7-4), below 1e-7 there.
  s.upstream_length = s.downstream_length = s.tube_radius + 4 * s.tube_radius;
  s.cells_per_half_circle = cells;
  s.degree = degree;
  s.stokes = true;
  s.density = 1;
  s.viscosity = 1;
  s.drive = FlowDrive::uniform_stream;
  s.stream_velocity = 1;
  return s;
}

double stokes_wall_factor(double lambda, unsigned cells, unsigned degree = 2) {
  AxisymmetricFlow flow(stokes_tube(lambda, cells, degree));
  const auto& r = flow.solve();
  EXPECT_TRUE(r.converged) << r.message;
  return r.bead_force.at(0).axial / (6 * M_PI);
}

// Unbounded sphere, diameter 1, U = 1, rho = 1, mu = 1/Re; box of half-width 30 diameters.
AxisymmetricFlowSettings sphere_at(double re, double box_radius = 60) {
  AxisymmetricFlowSettings s;
  s.bead_radius = 0.5;
  s.tube_radius = box_radius * 0.5;
  s.upstream_length = s.downstream_length = s.tube_radius;
  s.cells_per_half_circle = 32;
  s.degree = 2;
  s.density = 1;
  s.viscosity = 1 / re;
  s.stream_velocity = 1;
  return s;
}

double drag_coefficient(const AxisymmetricFlowResult& r) {
  // C_D = F / (1/2 rho U^2 pi d^2/4)
  return r.bead_force.at(0).axial / (0.5 * M_PI * 0.25);
}

} // namespace

TEST(AxisymmetricFlow, StokesSphereInTubeMatchesHabermanSayre) {
  for (const double lambda : {0.2, 0.4}) {
    const double k = stokes_wall_factor(lambda, 32);
    const double hs = haberman_sayre_wall_factor(lambda), bohlin = bohlin_wall_factor(lambda);
    // 3 %: the tolerance; the two published formulas differ by 0.02 % (0.2) and 0.2 %
    // (0.4) here, well inside it.
    report_measured("flow_stokes_tube_K_lambda_" + std::to_string(lambda).substr(0, 3), k, hs,
                    0.03 * hs,
                    "Haberman & Sayre 1958 (Bohlin 1960: " + std::to_string(bohlin) + ")");
    EXPECT_NEAR(k / hs, 1.0, 0.03) << "lambda " << lambda;
  }
}

TEST(AxisymmetricFlow, StokesDragConvergesUnderRefinement) {
  // Q1 shows the convergence (Q2 is at the 0.1 % level already on the coarsest mesh): the change
  // between successive meshes must shrink by at least 2 per halving of h (first order or better;
  // it is second order), the finest Q1 and every Q2 level must lie within 3 % of Bohlin (1960).
  const double lambda = 0.4, ref = bohlin_wall_factor(lambda);
  std::vector<double> k1;
  for (const unsigned cells : {8u, 16u, 32u, 64u}) {
    k1.push_back(stokes_wall_factor(lambda, cells, 1));
    report_measured("flow_stokes_tube_Q1_error_cells_" + std::to_string(cells), k1.back() / ref - 1,
                    0, 0.03, "Bohlin 1960, lambda 0.4");
  }
  EXPECT_NEAR(k1.back() / ref, 1.0, 0.03); // the finest Q1 level
  for (std::size_t i = 2; i < k1.size(); ++i)
    EXPECT_LT(std::abs(k1[i] - k1[i - 1]), 0.5 * std::abs(k1[i - 1] - k1[i - 2])) << i;
  for (const unsigned cells : {8u, 16u, 32u}) {
    const double k2 = stokes_wall_factor(lambda, cells, 2);
    report_measured("flow_stokes_tube_Q2_error_cells_" + std::to_string(cells), k2 / ref - 1, 0,
                    0.03, "Bohlin 1960, lambda 0.4");
    EXPECT_NEAR(k2 / ref, 1.0, 0.03);
  }
}

TEST(AxisymmetricFlow, SphereDragAtModerateReynoldsMatchesCliftGraceWeber) {
  for (const double re : {1.0, 5.0, 10.0, 20.0}) {
    AxisymmetricFlow flow(sphere_at(re));
    const auto& r = flow.solve();
    ASSERT_TRUE(r.converged) << r.message;
    std::printf("Re %g: %u cells, %u dofs, %u Newton, %u GMRES iterations, %u direct, %.2f s\n", re,
                r.n_cells, r.n_dofs, r.newton_iterations, r.linear_iterations, r.direct_solves,
                r.wall_seconds);
    const double cd = drag_coefficient(r), ref = clift_grace_weber_drag_coefficient(re);
    // 3 %: the tolerance. The correlation is Clift et al.'s fit of their recommended
    // standard drag curve (Table 5.2, 0.01 < Re <= 20; Schiller-Naumann, stated to +-5 %, would
    // be 4 % off at Re 20); the box of half-width 30 d keeps the wall effect below 0.5 %
    // (BoxLargeEnough).
    report_measured("flow_sphere_cd_re_" + std::to_string(int(re)), cd, ref, 0.03 * ref,
                    "Clift, Grace & Weber 1978 Table 5.2");
    EXPECT_NEAR(cd / ref, 1.0, 0.03) << "Re " << re;
  }
}

TEST(AxisymmetricFlow, BoxLargeEnoughAtReynoldsOne) {
  // Re 1 has the widest disturbance of the sweep (Oseen length d / Re).
  AxisymmetricFlow a(sphere_at(1.0, 60)), b(sphere_at(1.0, 120));
  const double cd_a = drag_coefficient(a.solve()), cd_b = drag_coefficient(b.solve());
  const double effect = cd_a / cd_b - 1;
  // Below 0.5 %: a sixth of the 3 % drag tolerance.
  report_measured("flow_sphere_box_effect_re_1", effect, 0, 0.005,
                  "box half-width 30 d against 60 d");
  EXPECT_LT(std::abs(effect), 0.005);
}

TEST(AxisymmetricFlow, HardCaseSteadyReynolds200WithContinuation) {
  // Re 200: the steady axisymmetric wake is still the physical flow (it breaks symmetry at
  // Re ~ 210, Johnson & Patel 1999); reached through 4 continuation steps.
  auto s = sphere_at(200, 40);
  s.continuation_steps = 4;
  AxisymmetricFlow flow(s);
  const auto& r = flow.solve();
  ASSERT_TRUE(r.converged) << r.message;
  const double cd = drag_coefficient(r);
  // Clift et al. Table 5.2, 20 <= Re <= 260: C_D = 24/Re (1 + 0.1935 Re^0.6305); 5 % because the
  // box of half-width 20 d and the coarser wake resolution at this Re add to the correlation's own
  // deviation.
  const double ref = 24.0 / 200 * (1 + 0.1935 * std::pow(200.0, 0.6305));
  report_measured("flow_sphere_cd_re_200", cd, ref, 0.05 * ref, "Clift, Grace & Weber 1978");
  EXPECT_NEAR(cd / ref, 1.0, 0.05);
}

TEST(AxisymmetricFlow, HardCaseVeryHighReynoldsFailsCleanlyOrConverges) {
  // Re 1e5 in one load step with 6 Newton iterations and no step halving: either it converges
  // to a finite drag, or solve() returns converged = false with the reason; it must not throw or
  // return NaN.
  auto s = sphere_at(1e5, 20);
  s.max_newton_iterations = 6;
  s.max_step_halvings = 0;
  AxisymmetricFlow flow(s);
  AxisymmetricFlowResult r;
  ASSERT_NO_THROW(r = flow.solve());
  if (r.converged) {
    EXPECT_TRUE(std::isfinite(drag_coefficient(r)));
  } else {
    EXPECT_FALSE(r.message.empty());
    std::printf("reported failure: %s\n", r.message.c_str());
  }
}

TEST(AxisymmetricFlow, ChainInTubeForcesBalanceThePressureDrop) {
  // Three touching beads on the axis of a tube, Stokes flow driven by p_in: the axial momentum
  // balance of the tube, p_in pi R_t^2 = sum of the bead forces + the wall force (no momentum
  // flux in Stokes flow; the inlet traction is imposed, the outlet traction is zero), and each
  // bead's consistent reaction against its surface integral of pressure + shear.
  AxisymmetricFlowSettings s;
  s.bead_radius = 1;
  s.bead_centres = {-1.99, 0, 1.99};
  s.neck_radius = 0.3;
  s.tube_radius = 2;
  s.upstream_length = s.downstream_length = 2;
  s.cells_per_half_circle = 32;
  s.stokes = true;
  s.density = s.viscosity = 1;
  s.drive = FlowDrive::pressure_drop;
  s.inlet_pressure = 1;
  AxisymmetricFlow flow(s);
  const auto& r = flow.solve();
  ASSERT_TRUE(r.converged) << r.message;
  double beads = 0;
  for (const BodyForce& f : r.bead_force) {
    beads += f.axial;
    // 1 %: two evaluations of the same force (weak residual and traction integral) differ by
    // the discretisation error of the traction only
    EXPECT_NEAR((f.axial_pressure + f.axial_viscous) / f.axial, 1.0, 0.01);
  }
  const double balance = (beads + r.wall_axial_force) / (M_PI * s.tube_radius * s.tube_radius);
  // 1 %: the balance holds exactly for the continuous solution; the discrete traction integral
  // on the wall carries the discretisation error of the stress
  report_measured("flow_chain_tube_momentum_balance", balance, 1.0, 0.01,
                  "p_in pi R_t^2 = bead + wall forces");
  EXPECT_NEAR(balance, 1.0, 0.01);
  EXPECT_GT(beads, 0);
  EXPECT_GT(r.wall_axial_force, 0);
}

TEST(AxisymmetricFlow, RejectsBadGeometry) {
  AxisymmetricFlowSettings s;
  s.tube_radius = 0.55; // tighter than 1.2 bead radii
  EXPECT_THROW(AxisymmetricFlow{s}, std::invalid_argument);
  s = AxisymmetricFlowSettings{};
  s.bead_centres = {0, 0.99};
  s.neck_radius = 0.01; // below the overlap contact radius (0.14)
  EXPECT_THROW(AxisymmetricFlow{s}, std::invalid_argument);
}
