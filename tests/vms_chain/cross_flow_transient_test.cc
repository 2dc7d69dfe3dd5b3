// Validation of the time-dependent 3D cross-flow solver (vms_chain/cross_flow.h, time scheme
// bdf2: BDF2, extrapolated advection, SUPG, Cahouet–Chabard preconditioner) and of the steady
// Navier–Stokes solve by pseudo-transient continuation built on its steps. Figures and commands:
// docs/chain.md §7c, §7d.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/measured.h"
#include "vms_chain/axisymmetric_flow.h"
#include "vms_chain/cross_flow.h"

using namespace airgrain::chain;

namespace {

// A sphere of radius a = 1 on the axis of a tube of radius a / lambda, in the frame of the sphere
// moving at U = 1 along the tube at rest (u = U on the inlet and the mantle, traction-free
// outlet), rho = 1, mu = 2 / Re (Re = rho U d / mu).
CrossFlowSettings sphere_in_tube(double lambda, double re, double h_bead, double length) {
  CrossFlowSettings s;
  s.geometry.cylinder = true;
  s.geometry.cylinder_radius = 1 / lambda;
  s.geometry.y_lo = -length, s.geometry.y_hi = length;
  s.geometry.centres = {{0, 0, 0}};
  s.geometry.bead_radius = 1;
  s.geometry.bead_size = h_bead;
  s.geometry.far_size = 1.5;
  s.geometry.growth = 0.35;
  s.density = 1, s.viscosity = 2 / re;
  s.stokes = false;
  s.drive = CrossFlowDrive::uniform_stream;
  s.stream_velocity = 1;
  s.time_scheme = CrossFlowTimeScheme::bdf2;
  return s;
}

// The same tube in the axisymmetric Q2 solver (validated against Clift et al. and Bohlin in
// flow_validation_test): the steady drag F_y of the sphere.
double axisymmetric_drag(double lambda, double re, double length) {
  AxisymmetricFlowSettings s;
  s.bead_radius = 1;
  s.tube_radius = 1 / lambda;
  s.upstream_length = s.downstream_length = length;
  s.cells_per_half_circle = 32;
  s.degree = 2;
  s.density = 1, s.viscosity = 2 / re;
  s.drive = FlowDrive::uniform_stream;
  s.stream_velocity = 1;
  AxisymmetricFlow flow(s);
  const auto& r = flow.solve();
  EXPECT_TRUE(r.converged) << r.message;
  return r.bead_force.at(0).axial;
}

} // namespace

// The steady limit: marched from the Stokes state at Re 20 until the drag no longer changes, the
// time-dependent solve must give the steady drag of the same tube from the axisymmetric solver.
TEST(CrossFlowTransient, ReachesTheSteadyDragOfTheAxisymmetricSolverAtReynolds20) {
  const double lambda = 0.2, re = 20, length = 12;
  CrossFlowSettings s = sphere_in_tube(lambda, re, 0.3, length);
  s.start_from_stokes = true;
  s.time_step = 1.0, s.end_time = 30, s.average_from = 0.999; // the last step only
  CrossFlow flow(s);
  const CrossFlowResult& r = flow.solve();
  ASSERT_TRUE(r.converged) << r.message;
  const double f = r.bead_force[0].total[1];
  const double f_prev = r.history[r.history.size() - 2].bead_force_y;
  const double ref = axisymmetric_drag(lambda, re, length);
  std::printf("%u cells, %u dofs, %u steps, %u FGMRES iterations (%.1f per step), %.1f s; drag "
              "%.6f (step before %.6f), axisymmetric %.6f, ratio %.5f; max Courant %.2f\n",
              r.n_cells, r.n_dofs, r.time_steps, r.linear_iterations,
              double(r.linear_iterations) / r.time_steps, r.wall_seconds, f, f_prev, ref, f / ref,
              r.max_courant);
  // The flow is steady at the end: the last step changes the drag by less than 1e-4 (the slowest
  // transient, the wake's, decays like exp(-t U / L) with L of a few d).
  EXPECT_LT(std::abs(f / f_prev - 1), 1e-4);
  // 2 %: the 3D tetrahedral mesh (h = 0.3 a on the sphere; in Stokes flow it is 0.2 % off Bohlin
  // at 0.2 a) and the SUPG term (its residual lacks -mu Δu, an O(tau) inconsistency) against the
  // axisymmetric Q2 solution, which is 0.1 % from the published values.
  airgrain::testing::report_measured("cross_flow_transient_re20_drag_over_axisymmetric", f / ref,
                                     1.0, 0.02, "axisymmetric solver, same tube, lambda 0.2");
  EXPECT_NEAR(f / ref, 1.0, 0.02);
}

// The time integrator is second order: from the Stokes state at Re 20, the drag at t = 2 a / U
// with dt = 0.4, 0.2, 0.1 (Galerkin, no SUPG, so that the spatial operator does not depend on
// dt): successive differences must shrink by about 4.
TEST(CrossFlowTransient, TimeIntegratorIsSecondOrder) {
  std::vector<double> f;
  for (const double dt : {0.4, 0.2, 0.1}) {
    CrossFlowSettings s = sphere_in_tube(0.2, 20, 0.5, 6);
    s.start_from_stokes = true;
    s.supg = false;
    s.time_step = dt, s.end_time = 2, s.average_from = 0.999;
    CrossFlow flow(s);
    const CrossFlowResult& r = flow.solve();
    ASSERT_TRUE(r.converged) << r.message;
    f.push_back(r.bead_force[0].total[1]);
    std::printf("dt %.2f: drag %.8f, %u steps, %.1f s\n", dt, f.back(), r.time_steps,
                r.wall_seconds);
  }
  const double ratio = (f[0] - f[1]) / (f[1] - f[2]);
  const double order = std::log2(ratio);
  std::printf("difference ratio %.3f, observed order %.3f\n", ratio, order);
  // Order 2 gives a ratio of 4; 1.6 to 2.6 allows the pre-asymptotic range at 5 to 20 steps
  // (first order would give 1).
  airgrain::testing::report_measured("cross_flow_transient_bdf2_order", order, 2.0, 0.4, "BDF2: 2");
  EXPECT_GT(order, 1.6);
  EXPECT_LT(order, 2.6);
}

// The 3-bead channel of the tests below: beads of the paper's chain (sigma = 330 um) along x, the
// air from y = -2 sigma to y_hi, Delta p = 20 Pa, the air at rest at t = 0.
namespace {
CrossFlowSettings three_bead_channel(double y_hi_over_sigma, double h_bead_over_r) {
  const double sigma = 330e-6, r = 0.5 * sigma, spacing = sigma - 6.6e-8;
  CrossFlowSettings s;
  CrossFlowGeometry& g = s.geometry;
  for (int i = 0; i < 3; ++i) g.centres.push_back({(i - 1) * spacing, 0, 0});
  g.bead_radius = r, g.neck_radius = 0.3 * r;
  g.x_lo = g.centres.front()[0] - r - 0.5 * sigma, g.x_hi = g.centres.back()[0] + r + 0.5 * sigma;
  g.y_lo = -2 * sigma, g.y_hi = y_hi_over_sigma * sigma, g.z_lo = -sigma, g.z_hi = sigma;
  g.bead_size = h_bead_over_r * r, g.far_size = 1.5 * r, g.growth = 0.4;
  s.stokes = false;
  s.inlet_pressure = 20;
  s.time_scheme = CrossFlowTimeScheme::bdf2;
  return s;
}
// The y momentum balance of every step, (beads + walls + inertia + convective + backflow + inlet)
// / Delta p A, printed and checked. 2e-5: FGMRES stops at a relative residual of 1e-7 of the
// right-hand side, which holds rho h / alpha ~ the air's momentum; the balance is otherwise exact
// algebra of the scheme.
void expect_momentum_balance(const CrossFlowResult& res, double dpa, const char* label) {
  for (const CrossFlowSample& h : res.history) {
    const double balance = (h.bead_force_y + h.wall_force_y + h.inertia_y + h.convective_flux +
                            h.outlet_backflow_y + h.inlet_dynamic_y) /
                           dpa;
    std::printf("%s: t %.2e s: beads %.4e N, walls %.4e N, inertia %.4e N, convective %.3e N, "
                "backflow %.3e N, inlet %.3e N, balance %.8f, max |u| %.3f m/s, flow rate %.3e "
                "m^3/s, %u FGMRES iterations\n",
                label, h.time, h.bead_force_y, h.wall_force_y, h.inertia_y, h.convective_flux,
                h.outlet_backflow_y, h.inlet_dynamic_y, balance, h.max_velocity, h.flow_rate,
                h.linear_iterations);
    EXPECT_NEAR(balance, 1.0, 2e-5) << label << ", t " << h.time;
  }
}
} // namespace

// The blow-up guard stops a Navier–Stokes march whose max |u| exceeds `blow_up_speed` Bernoulli
// speeds sqrt(2 Delta p / rho) (5.77 m/s at 20 Pa): with a limit of 1e-3 of it the first step
// (max |u| 0.16 m/s) trips it, and the run reports it as not converged, history kept.
TEST(CrossFlowTransient, BlowUpGuardStopsTheMarch) {
  CrossFlowSettings s = three_bead_channel(2, 0.6);
  s.time_step = 5e-6, s.end_time = 2e-5;
  s.blow_up_speed = 1e-3;
  CrossFlow flow(s);
  const CrossFlowResult& r = flow.solve();
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("went unstable"), std::string::npos) << r.message;
  ASSERT_EQ(r.history.size(), 1u);
  EXPECT_GT(r.history[0].max_velocity, 1e-3 * std::sqrt(2 * 20 / 1.2));
}

// Conservation of momentum in time: the air in a channel across 3 beads (no-slip side walls),
// Delta p = 20 Pa switched on with the air at rest. At every step the y momentum balance of the
// discrete system, Delta p A = F_beads + F_walls + ∫ rho (du/dt)_y + ∫ rho ((w·∇)u)_y, holds with
// the consistent reactions (SUPG adds nothing to it: its test function (w·∇)e_y vanishes), and
// early on most of Delta p A accelerates the air.
TEST(CrossFlowTransient, MomentumBalanceOfTheStartingFlow) {
  CrossFlowSettings s = three_bead_channel(2, 0.4);
  s.slip_side_walls = false;
  s.time_step = 5e-6, s.end_time = 3e-5, s.average_from = 0.5;
  CrossFlow flow(s);
  const CrossFlowResult& res = flow.solve();
  ASSERT_TRUE(res.converged) << res.message;
  const double dpa = s.inlet_pressure * res.inlet_area;
  expect_momentum_balance(res, dpa, "starting flow");
  // The first step (5 us, the viscous time of the cell layer near the beads is ~ (0.4 r)^2 / nu
  // ~ 20 us): the air still accelerates, so the inertia carries more than half of Delta p A.
  EXPECT_GT(res.history.front().inertia_y / dpa, 0.5);
  // ... and its share falls as the wall and bead shear build up.
  EXPECT_LT(res.history.back().inertia_y, res.history.front().inertia_y);

  // The total-pressure inlet (header): the inlet's face term (rho/2)|w·n| u·v joins the balance
  // (reported on its own); it resists the entering air, so it is positive along y,
  // and it is the dynamic pressure of the entering air over the inlet, at most (rho/2) u_max^2 A.
  CrossFlowSettings t = s;
  t.inlet_total_pressure = true;
  t.end_time = 2e-5;
  CrossFlow total(t);
  const CrossFlowResult& rt = total.solve();
  ASSERT_TRUE(rt.converged) << rt.message;
  expect_momentum_balance(rt, dpa, "total-pressure inlet");
  const CrossFlowSample& last = rt.history.back();
  EXPECT_GT(last.inlet_dynamic_y, 0);
  EXPECT_LT(last.inlet_dynamic_y,
            0.5 * t.density * last.max_velocity * last.max_velocity * rt.inlet_area);
}

// The outlet backflow stabilization in the momentum balance: Delta p reversed (-20 Pa at y_lo), so
// the air enters through the whole traction-free outlet and the backflow term (header) acts on
// all of it. Its traction is part of the discrete momentum balance,
// Delta p A = beads + walls + inertia + convective + backflow, which must close as in the test
// above; the term resists the inflow, so it has the sign of the drive (here -y) and, at beta = 1,
// the size rho/2 ∮|u·n| u_y dA of the kinetic energy flux it removes.
TEST(CrossFlowTransient, MomentumBalanceWithAirEnteringThroughTheOutlet) {
  // both advection forms: the skew-symmetric one's (rho/2)(div w) u·v is counted with the advection
  for (const bool skew : {false, true}) {
    CrossFlowSettings s = three_bead_channel(2, 0.5);
    s.slip_side_walls = false;
    s.inlet_pressure = -20;
    s.skew_symmetric_advection = skew;
    s.time_step = 5e-6, s.end_time = 2e-5, s.average_from = 0.5;
    CrossFlow flow(s);
    const CrossFlowResult& res = flow.solve();
    ASSERT_TRUE(res.converged) << res.message;
    const double dpa = s.inlet_pressure * res.inlet_area;
    expect_momentum_balance(res, dpa, skew ? "skew-symmetric" : "convective");
    for (const CrossFlowSample& h : res.history)
      EXPECT_LT(h.flow_rate, 0) << "t " << h.time; // air enters through the outlet
    // from the second step on w = 2u^n - u^(n-1) is not zero, the term acts and resists the inflow
    const CrossFlowSample& last = res.history.back();
    EXPECT_LT(last.outlet_backflow_y, 0);
    // without the term the balance misses it: its share is well above the FGMRES tolerance
    EXPECT_GT(std::abs(last.outlet_backflow_y / dpa), 1e-4);
  }
}

// Steady Navier–Stokes by pseudo-transient continuation (header): from the Stokes state at Re 20,
// backward-Euler pseudo steps with Newton's linearization and a growing pseudo time step must
// converge to the steady state, whose drag is the axisymmetric solver's (the limit the march
// of the first test reaches in 30 steps of dt = a/U).
TEST(CrossFlowTransient, PseudoTransientSteadyStateHasTheDragOfTheAxisymmetricSolverAtRe20) {
  const double lambda = 0.2, re = 20, length = 12;
  CrossFlowSettings s = sphere_in_tube(lambda, re, 0.3, length);
  s.time_scheme = CrossFlowTimeScheme::steady;
  s.steady_method = CrossFlowSteadyMethod::pseudo_transient;
  s.start_from_stokes = true;
  s.time_step = 1.0, s.max_pseudo_time_step = 1e3, s.steady_tolerance = 1e-8;
  s.max_pseudo_steps = 40;
  CrossFlow flow(s);
  const CrossFlowResult& r = flow.solve();
  for (const CrossFlowSample& h : r.history)
    std::printf("  pseudo step: tau %.4g, dtau %.4g, residual %.3e, %u FGMRES iterations, drag "
                "%.6f\n",
                h.time, h.time_step, h.steady_residual, h.linear_iterations, h.bead_force_y);
  ASSERT_TRUE(r.converged) << r.message;
  const double f = r.bead_force[0].total[1];
  const double ref = axisymmetric_drag(lambda, re, length);
  std::printf("pseudo-transient: %u pseudo steps, %u FGMRES iterations, %.1f s; residual %.2e; "
              "drag %.6f, axisymmetric %.6f, ratio %.5f\n",
              r.pseudo_steps, r.linear_iterations, r.wall_seconds, r.steady_residual, f, ref,
              f / ref);
  EXPECT_LT(r.steady_residual, 1e-8);
  // 2 %: as the march's steady limit in the first test (the 3D mesh against the axisymmetric Q2
  // solution); the pseudo steps change only the path, not the steady discrete problem.
  airgrain::testing::report_measured("cross_flow_pseudo_transient_re20_drag_over_axisymmetric",
                                     f / ref, 1.0, 0.02, "axisymmetric solver, same tube");
  EXPECT_NEAR(f / ref, 1.0, 0.02);
}

// The pseudo-transient steady state at the paper's 20 Pa (3 beads, 2 sigma on either side, no-slip
// side walls): the fixed point does not depend on the pseudo time steps (steady SUPG tau; two
// first steps a factor 4 apart give the same bead force), and it satisfies the steady momentum
// balance, Delta p A = beads + walls + convective + backflow, with no inertia left.
TEST(CrossFlowTransient, PseudoTransientSteadyStateAt20PaDoesNotDependOnThePseudoSteps) {
  std::vector<double> force;
  for (const double dtau0 : {8e-6, 3.2e-5}) {
    CrossFlowSettings s = three_bead_channel(2, 0.6);
    s.slip_side_walls = false;
    s.time_scheme = CrossFlowTimeScheme::steady;
    s.steady_method = CrossFlowSteadyMethod::pseudo_transient;
    s.time_step = dtau0;
    CrossFlow flow(s);
    const CrossFlowResult& r = flow.solve();
    ASSERT_TRUE(r.converged) << r.message;
    const double dpa = s.inlet_pressure * r.inlet_area;
    std::printf("dtau0 %.1e s: %u pseudo steps, %u FGMRES iterations, %.1f s, residual %.2e\n",
                dtau0, r.pseudo_steps, r.linear_iterations, r.wall_seconds, r.steady_residual);
    CrossFlowResult last_only = r;
    last_only.history = {r.history.back()};
    expect_momentum_balance(last_only, dpa, "pseudo-transient, converged");
    // no inertia left: |rho (u - u^k) / dtau| of the last step against Delta p A; 1e-6 is 100 x
    // the steady tolerance (the last step's change is of the order of the residual before it)
    EXPECT_LT(std::abs(r.history.back().inertia_y / dpa), 1e-6);
    force.push_back(r.history.back().bead_force_y);
  }
  std::printf("bead force: %.8e N and %.8e N, relative difference %.2e\n", force[0], force[1],
              force[1] / force[0] - 1);
  // 1e-6: both runs stop at a steady residual below 1e-8 of the initial one; the bead force of
  // two converged states differs by the residual's effect, well below 1e-6.
  EXPECT_NEAR(force[1] / force[0], 1.0, 1e-6);
}

// Two steady solvers, one discrete problem: at a load where the continuation (Picard, then
// Newton) converges, the pseudo-transient solve without SUPG (the Galerkin steady form, which
// the continuation solves) must reach the same state. 3 beads, no-slip side walls, 0.2 Pa.
TEST(CrossFlowTransient, PseudoTransientAndContinuationGiveTheSameSteadyFlow) {
  CrossFlowSettings s = three_bead_channel(2, 0.6);
  s.slip_side_walls = false;
  s.inlet_pressure = 0.2;
  s.time_scheme = CrossFlowTimeScheme::steady;
  s.picard_tolerance = 1e-10;
  CrossFlow continuation(s);
  const CrossFlowResult rc = continuation.solve();
  ASSERT_TRUE(rc.converged) << rc.message;
  s.steady_method = CrossFlowSteadyMethod::pseudo_transient;
  s.supg = false;
  s.time_step = 1e-4, s.steady_tolerance = 1e-10;
  CrossFlow pseudo(s);
  const CrossFlowResult& rp = pseudo.solve();
  ASSERT_TRUE(rp.converged) << rp.message;
  double fc = 0, fp = 0;
  for (std::size_t b = 0; b < rc.bead_force.size(); ++b)
    fc += rc.bead_force[b].total[1], fp += rp.bead_force[b].total[1];
  std::printf("continuation: %u Picard/Newton iterations, %u FGMRES iterations, %.1f s; "
              "pseudo-transient: %u steps, %u FGMRES iterations, %.1f s; bead force %.10e N and "
              "%.10e N, relative difference %.2e; max |u| %.4f and %.4f m/s\n",
              rc.picard_iterations, rc.linear_iterations, rc.wall_seconds, rp.pseudo_steps,
              rp.linear_iterations, rp.wall_seconds, fc, fp, fp / fc - 1, rc.max_velocity,
              rp.max_velocity);
  // 1e-7: both stop far below it (a velocity change of 1e-10, a residual of 1e-10 of the first)
  EXPECT_NEAR(fp / fc, 1.0, 1e-7);
  EXPECT_NEAR(rp.max_velocity / rc.max_velocity, 1.0, 1e-7);
}
