// The lifetime march of the 3D Galerkin chain (vms_chain/chain_3d_dynamics.h): the initial-stress
// matrix against the virial theorem, the mass and the Newmark march against the step response of
// the one-degree-of-freedom oscillator (Clough & Penzien 1993, Sec. 4.2) and the static solve, and
// the march at a time step far above the contact period.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "tests/vms_chain/rigid_beads.h"
#include "vms_chain/chain_3d.h"
#include "vms_chain/chain_dynamics.h"
#include "vms_chain/hertz.h"

namespace airgrain::chain {
namespace {

using airgrain::testing::report_measured;

TEST(Chain3dDynamics, NewmarkOverlapAndGrowthRate) {
  EXPECT_DOUBLE_EQ(NewmarkCoefficients(0.5).beta, 0.25);
  EXPECT_DOUBLE_EQ(NewmarkCoefficients(0.6).beta, 0.3025);
  EXPECT_THROW(NewmarkCoefficients(0.4), std::invalid_argument);
  // 3-4-5: centres 4 apart along x, displaced by (-1, 4): distance 5 = 2R
  EXPECT_DOUBLE_EQ(bead_pair_overlap(2.5, 4, {-1, 4}), 0.0);
  EXPECT_DOUBLE_EQ(bead_pair_overlap(2.5, 4, {0, 0}), 1.0);
  std::vector<double> t, a;
  for (int i = 0; i <= 20; ++i) {
    t.push_back(1e-5 * i);
    a.push_back(3e-12 * std::exp(4e4 * t.back()));
  }
  EXPECT_NEAR(exponential_growth_rate(t, a, 5e-5, 2e-4), 4e4, 1e-6 * 4e4);
  EXPECT_EQ(exponential_growth_rate(t, a, 1.95e-4, 2e-4), 0.0); // fewer than 3 samples
  // a bounded oscillation: the envelope stops growing at its first peak
  std::vector<double> osc;
  for (const double ti : t) osc.push_back(1 - std::cos(2 * M_PI * ti / 4e-5));
  EXPECT_NEAR(exponential_growth_rate(t, osc, 5e-5, 2e-4), 0.0, 1e-6); // round-off
}

// The rigid-motion part of a pair's gap (rigid_motion_gap_correction, docs/chain.md Sec. 8e)
// against the exact geometry of rolling spheres (R = 1, centres L = 2 - delta apart):
// - two beads turning like gears (theta_b = -theta_a, centres fixed): the pair at material angle
//   phi has the exact gap L - 2 cos(phi + theta_a), which the linear gap plus the correction
//   give to round-off; for small theta the correction is R (theta_a^2 + theta_b^2) / 2 cos(phi);
// - bead b rolling without slip around a fixed bead a (centre at angle psi, rotation 2 psi):
//   the mirror pair at phi = psi touches with the gap L - 2 of the reference contact, at every
//   psi (rolling without slip keeps the mirror pairs the material contact points), while the
//   linear gap alone is off by about 2 psi^2, i.e. the spurious overlap of the linear rotation.
TEST(Chain3dDynamics, RigidMotionGapCorrectionIsExactForRollingBeads) {
  const double delta = 1e-3, l = 2 - delta;
  for (const double theta : {0.01, 0.05, 0.2})
    for (const double phi : {-0.3, -0.1, 0.0, 0.05, 0.3}) {
      const std::array<double, 2> rho_a{std::cos(phi), std::sin(phi)},
          rho_b{-std::cos(phi), std::sin(phi)};
      // linear: u = theta e_z x rho on each bead
      const double g_lin = l - 2 * std::cos(phi) + 2 * theta * std::sin(phi), d_y = 0;
      const double dg =
          rigid_motion_gap_correction(rho_a, rho_b, {0, 0}, {l, 0}, theta, -theta, g_lin, d_y);
      EXPECT_NEAR(g_lin + dg, l - 2 * std::cos(phi + theta), 1e-14);
      // second order: the relative error of theta^2 cos(phi) is O(theta)
      EXPECT_NEAR(dg / (theta * theta * std::cos(phi)), 1.0, 1.5 * theta);
    }
  for (const double psi : {0.005, 0.02, 0.1}) {
    const std::array<double, 2> c_b{l * std::cos(psi), l * std::sin(psi)};
    const double theta_b = 2 * psi; // rolling without slip on the fixed bead a
    for (const double phi : {psi, 0.0, -0.2}) {
      const std::array<double, 2> rho_a{std::cos(phi), std::sin(phi)},
          rho_b{-std::cos(phi), std::sin(phi)};
      // linear: b translated by c_b - (l, 0) and turned by theta_b e_z x
      const std::array<double, 2> u_b{c_b[0] - l - theta_b * rho_b[1], c_b[1] + theta_b * rho_b[0]};
      const double g_lin = l + rho_b[0] + u_b[0] - rho_a[0], d_y = u_b[1];
      const double dg =
          rigid_motion_gap_correction(rho_a, rho_b, {0, 0}, c_b, 0, theta_b, g_lin, d_y);
      // exact: the gap of the two material points along the centre line
      const double c = std::cos(theta_b), sn = std::sin(theta_b);
      const std::array<double, 2> x_b{c_b[0] + c * rho_b[0] - sn * rho_b[1],
                                      c_b[1] + sn * rho_b[0] + c * rho_b[1]};
      const double exact =
          (std::cos(psi) * (x_b[0] - rho_a[0]) + std::sin(psi) * (x_b[1] - rho_a[1]));
      EXPECT_NEAR(g_lin + dg, exact, 1e-14) << "psi " << psi << ", phi " << phi;
      if (phi == psi) {
        EXPECT_NEAR(g_lin + dg, l - 2, 1e-14);
        EXPECT_NEAR((l - 2 - g_lin) / (2 * psi * psi), 1.0, 2 * psi + delta);
      }
    }
  }
}

Chain3dSettings three_beads() {
  Chain3dSettings s;
  s.n_beads = 3;
  s.overlap = 2e-4 * 2 * s.radius; // the paper's overlap
  s.cells_per_contact_radius = 1;  // h = a/1.5: coarse, the identities below hold at any h
  return s;
}

// The prestress's geometric stiffness of a rigid rotation of the middle bead: K w = 0, and
// w^T K_G w = int (sigma0_xx + sigma0_yy) dV = sum x . f (virial theorem, exact for the discrete
// equilibrium: the linear field x is in the isoparametric FE space and the same quadrature
// integrates both), = -(F_0 + F_1) R for two contacts at the poles, less the patch curvature
// sum lambda r^2 / (2R) (< a^2 / (2 R^2) = 1e-4 relative here).
TEST(Chain3dDynamics, GeometricStiffnessOfARotationIsTheVirialOfTheContactForces) {
  const Chain3dSettings s = three_beads();
  Chain3dModel m(s);
  const Chain3dResult& r = m.solve_normal();
  ASSERT_TRUE(r.converged);
  const double f = r.contacts[0].normal_force + r.contacts[1].normal_force;
  const double expected = -f * s.radius;
  const double kg = m.rotation_stiffness(1, true);
  const double k_elastic = m.rotation_stiffness(1, false);
  std::printf("rigid rotation of bead 2: w^T K w %.3e, w^T (K + K_G) w %.6e N m, -F R %.6e N m\n",
              k_elastic, kg, expected);
  // K w = 0 for the rigid rotation as the constrained space holds it (hanging vertices
  // interpolated): round-off of a matrix whose entries are E h ~ 1e5 N/m, times R^2. With the
  // hanging surface vertices left on the sphere it was 7.9e-4 N m (370 F R): a spurious rotational
  // spring of every bead (vms_chain/chain_3d.cc, make_hanging_vertices_consistent)
  EXPECT_LT(std::abs(k_elastic), 1e-6 * std::abs(expected));
  report_measured("chain 3D march: rigid-rotation geometric stiffness / (-F R) - 1",
                  kg / expected - 1, 0, 1e-3, "virial theorem");
  EXPECT_NEAR(kg / expected, 1.0, 1e-3); // the patch curvature (above) and the CG tolerance
}

// The middle bead under a step load of its own (the end beads clamped, K alone): the FE's static
// deflection u_s (solve_shift) sets the lateral stiffness k = F / u_s of a bead of mass m, and the
// march must give the oscillator's step response u = u_s (1 - cos w t), w = sqrt(k / m): the first
// peak 2 u_s at t = pi / w (gamma = 1/2, no dissipation), and with gamma = 0.6 it settles on u_s.
TEST(Chain3dDynamics, StepResponseOfTheMiddleBeadIsTheOscillators) {
  Chain3dSettings s = three_beads();
  const double force = 1e-7; // [N] on the middle bead only (linear: the size does not matter)
  s.bead_air_force = {0, force, 0};
  Chain3dModel m(s);
  const Chain3dResult pre = m.solve_normal();
  ASSERT_TRUE(pre.converged);
  const Chain3dResult stat = m.solve_shift(0.0);
  ASSERT_TRUE(stat.converged);
  ASSERT_EQ(stat.contacts[0].n_slip + stat.contacts[1].n_slip, 0u);
  const double u_s = stat.centre_displacement[1][1] - pre.centre_displacement[1][1];
  const double mass = s.density * 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
  const double omega = std::sqrt(force / u_s / mass);
  const double period = 2 * M_PI / omega;
  Chain3dMarchSettings ms;
  ms.contacts = MarchContacts::frozen;
  ms.newmark_gamma = 0.5;
  ms.geometric_stiffness = false;
  ms.time_step = period / 100;
  ms.output_interval = ms.time_step;
  ms.end_time = 0.75 * period;
  // the output callback sees every output as it is recorded, the result growing by one each time
  std::size_t calls = 0;
  bool growing = true;
  ms.output = [&](const Chain3dMarchResult& so_far) {
    growing = growing && so_far.time.size() == calls + 1 &&
              so_far.centre_displacement.size() == calls + 1 &&
              so_far.active_pairs.size() == calls + 1;
    ++calls;
  };
  const Chain3dMarchResult r = m.march(ms);
  ms.output = nullptr;
  ASSERT_FALSE(r.linear_solver_failed);
  EXPECT_EQ(calls, r.time.size());
  EXPECT_TRUE(growing);
  // the march's own static solve with K is solve_shift's (nothing slips): the CG tolerance
  ASSERT_TRUE(r.static_solved);
  EXPECT_NEAR(r.static_deflection[1] / u_s, 1.0, 1e-6);
  double peak = 0, t_peak = 0;
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    const double u = r.centre_displacement[i][1][1] - pre.centre_displacement[1][1];
    if (u > peak) peak = u, t_peak = r.time[i];
  }
  std::printf("u_s %.4e m, period %.4e s: peak %.4f u_s at %.4f pi/w; %u steps, %lu CG its, "
              "%.1f s (setup %.1f s)\n",
              u_s, period, peak / u_s, t_peak * omega / M_PI, r.steps, r.cg_iterations,
              r.wall_seconds, r.setup_seconds);
  // 3 %: the deforming contact zones and end beads add mass, the bead's own elastic modes (static
  // amplitude ~ Delta p R / E, 1 % of u_s) ride on the response, and the peak is sampled at T/100
  report_measured("chain 3D march: step response peak / (2 u_s) - 1", peak / (2 * u_s) - 1, 0, 0.03,
                  "1-dof oscillator");
  report_measured("chain 3D march: step response peak time / (pi/w) - 1", t_peak * omega / M_PI - 1,
                  0, 0.03, "1-dof oscillator");
  EXPECT_NEAR(peak / (2 * u_s), 1.0, 0.03);
  EXPECT_NEAR(t_peak * omega / M_PI, 1.0, 0.03);

  // the contacts by active set: at this load no pair opens or slips, so every step settles in one
  // iteration on the frozen march's tie set, and the two marches are the same solution (to the
  // CG tolerance, 1e-10 relative, through different operators: tied_operator.h against the
  // condensed matrix)
  Chain3dMarchSettings as = ms;
  as.contacts = MarchContacts::active_set;
  const Chain3dMarchResult ra = m.march(as);
  ASSERT_FALSE(ra.linear_solver_failed);
  ASSERT_EQ(ra.time.size(), r.time.size());
  EXPECT_EQ(ra.contact_iterations, ra.steps);
  EXPECT_EQ(ra.unconverged_steps, 0u);
  double diff = 0;
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    diff =
        std::max(diff, std::abs(ra.centre_displacement[i][1][1] - r.centre_displacement[i][1][1]));
    EXPECT_EQ(ra.active_pairs[i], r.active_pairs[i]);
    EXPECT_EQ(ra.slip_pairs[i][0] + ra.slip_pairs[i][1], 0u);
  }
  std::printf("active set against frozen: largest difference %.3e u_s\n", diff / u_s);
  EXPECT_LT(diff, 1e-6 * u_s);

  // the dissipative scheme settles on the static deflection; dt = T/8 (Newmark's damping ratio
  // ~ (gamma - 1/2) w dt / 2 = 0.04) over 30 periods
  ms.newmark_gamma = 0.6;
  ms.time_step = period / 8;
  ms.output_interval = 4 * period;
  ms.end_time = 30 * period;
  const Chain3dMarchResult settle = m.march(ms);
  const double u_end = settle.centre_displacement.back()[1][1] - pre.centre_displacement[1][1];
  std::printf("settled: %.5f u_s after %u steps\n", u_end / u_s, settle.steps);
  EXPECT_NEAR(u_end / u_s, 1.0, 0.01); // e^(-0.04 w t) = e^-7.5 of the first swing left, + CG
  EXPECT_FALSE(settle.breached);
  EXPECT_FALSE(settle.yielded);

  // hard case: dt = 20 periods of the contact mode (and 400 of the beads' elastic modes): the
  // implicit march stays bounded by the undamped step response 2 u_s and settles on u_s
  ms.time_step = 20 * period;
  ms.output_interval = ms.time_step;
  ms.end_time = 40 * ms.time_step;
  const Chain3dMarchResult big = m.march(ms);
  double largest = 0;
  for (const auto& c : big.centre_displacement)
    largest = std::max(largest, std::abs(c[1][1] - pre.centre_displacement[1][1]));
  std::printf("dt = 20 T: largest %.4f u_s, last %.5f u_s\n", largest / u_s,
              (big.centre_displacement.back()[1][1] - pre.centre_displacement[1][1]) / u_s);
  EXPECT_LE(largest, 2 * u_s);
  EXPECT_NEAR((big.centre_displacement.back()[1][1] - pre.centre_displacement[1][1]) / u_s, 1.0,
              0.01);
}

// Seven beads (the five inner ones free) at 20 Pa: the FE chain buckles under its own prestress
// (docs/chain.md Sec. 8b), and it is set beside the same chain of rigid beads in granular/ DEM
// (the inner beads between two fixed beads): with free rotation (no rolling resistance: the
// patches' elastic rolling stiffness k_r = (4/3) E* a^3 = F R* wholly cancelled by the
// prestress's geometric stiffness, as the deformed-configuration moment of Sec. 8 says) and with
// the pinned elastic patch (k_r, no cap: none of it cancelled). At this mesh (h = a/1.5) the FE
// growth rate lies between them, 1.1 % below free rotation; the test holds it there. The bracket
// is not a bound at every mesh: the march is not converged in h (a/3: 13 % below free rotation,
// a/6: 26 % above it, Sec. 8b). These are the frozen active set's; the contacts by active set
// (Sec. 8c) follow below. Without K_G the same FE chain stays bounded over the same time (K_G is
// what makes it break).
TEST(Chain3dDynamics, SevenBeadChainBucklesBetweenFreeRotationAndThePinnedPatch) {
  Chain3dSettings s = three_beads();
  s.n_beads = 7;
  s.air_pressure = 20;
  Chain3dModel m(s);
  const Chain3dResult& pre = m.solve_normal();
  ASSERT_TRUE(pre.converged);
  const double f_fe = pre.contacts[3].normal_force;
  Chain3dMarchSettings ms;
  ms.contacts = MarchContacts::frozen;
  ms.time_step = 2e-6;
  ms.end_time = 6e-4;
  ms.output_interval = 1e-5;
  ms.unstable_mode = true;
  ms.unstable_modes = 2;
  const Chain3dMarchResult fe = m.march(ms);
  ASSERT_FALSE(fe.linear_solver_failed);

  const ChainDynamicsSettings d = rigid_beads_of(s, f_fe, 1e-3);
  struct Rigid {
    double t_chain, growth;
  };
  const auto rigid = [&](bool pinned_patch) {
    ChainDynamicsSettings e = d;
    e.rolling_springs = pinned_patch;
    e.rolling_limit_coefficient = 0; // no cap
    const ChainDynamicsResult r = run_chain_dynamics(e);
    EXPECT_TRUE(r.breached);
    std::vector<double> amplitude;
    for (const auto& row : r.displacement) {
      double a = 0;
      for (const Vec3& u : row) a = std::max(a, std::abs(u.y));
      amplitude.push_back(a);
    }
    return Rigid{
        r.chain_lifetime,
        exponential_growth_rate(r.time, amplitude, 0.5 * r.chain_lifetime, r.chain_lifetime)};
  };
  const Rigid free = rigid(false), pinned = rigid(true);
  std::printf("FE: t_chain %.4e s (contact %d), growth %.1f 1/s, lift-off at %.3e s, %u steps, "
              "%.1f s; rigid beads, free rotation: t_chain %.4e s, growth %.1f 1/s; pinned "
              "patch: %.4e s, %.1f 1/s\n",
              fe.chain_lifetime, fe.breach_contact, fe.growth_rate, fe.liftoff_time, fe.steps,
              fe.wall_seconds, free.t_chain, free.growth, pinned.t_chain, pinned.growth);
  ASSERT_TRUE(fe.breached);
  report_measured("chain 3D march: FE growth rate / rigid beads' (free rotation) - 1 (h = a/1.5)",
                  fe.growth_rate / free.growth - 1, 0, 0.05, "granular/ DEM, same chain");
  report_measured("chain 3D march: FE t_chain / rigid beads' (free rotation) - 1 (h = a/1.5)",
                  fe.chain_lifetime / free.t_chain - 1, 0, 0.15, "granular/ DEM, same chain");
  // At this mesh the FE is within 5 % of free rotation in growth rate and 15 % in t_chain (the
  // measured -1.1 % and +10 %: the beads' and contacts' elastic compliance, the seed of the air
  // load's first response, dt = 2 us against 1/lambda = 74 us), and inside the bracket with 5 %
  // to spare. Both are checks at h = a/1.5, not bounds at every mesh (header).
  EXPECT_NEAR(fe.growth_rate / free.growth, 1.0, 0.05);
  EXPECT_NEAR(fe.chain_lifetime / free.t_chain, 1.0, 0.15);
  EXPECT_LT(fe.growth_rate, 1.05 * free.growth);
  EXPECT_GT(fe.growth_rate, 0.95 * pinned.growth);
  EXPECT_GT(fe.chain_lifetime, 0.95 * free.t_chain);
  EXPECT_LT(fe.chain_lifetime, 1.05 * pinned.t_chain);
  // the frozen active set ends where the first patch lifts off, before the breach
  EXPECT_GT(fe.liftoff_time, 0.0);
  EXPECT_LT(fe.liftoff_time, fe.chain_lifetime);

  // The contacts by active set on the same chain (chain_3d_dynamics.h): as the patches roll,
  // pairs open on the stretched side and close on the compressed side. The chain still breaks,
  // no pair carries tension, and every step settles. Its growth rate and t_chain against free
  // rotation are, like the frozen march's, checks at this mesh (+7 % and +4 % measured).
  Chain3dMarchSettings as = ms;
  as.contacts = MarchContacts::active_set;
  as.unstable_mode = false;
  as.time_step = 5e-6; // within 0.2 % of 2 us in t_chain at this mesh (docs/chain.md Sec. 8c)
  const Chain3dMarchResult act = m.march(as);
  ASSERT_FALSE(act.linear_solver_failed);
  ASSERT_TRUE(act.breached);
  EXPECT_EQ(act.unconverged_steps, 0u);
  EXPECT_LT(act.max_tension_fraction, 1e-9); // an open pair's force: 0 to the CG tolerance
  // at the outputs (every 10 us), some contact has lost pairs and some has gained them
  bool opened = false, closed = false;
  for (const auto& row : act.active_pairs)
    for (unsigned k = 0; k < 6; ++k) {
      opened = opened || row[k] < pre.contacts[k].n_active;
      closed = closed || row[k] > pre.contacts[k].n_active;
    }
  EXPECT_TRUE(opened);
  EXPECT_TRUE(closed);
  std::printf("active set: t_chain %.4e s, growth %.1f 1/s, %lu active-set iterations in %u "
              "steps, %u AMG rebuilds, %.1f s\n",
              act.chain_lifetime, act.growth_rate, act.contact_iterations, act.steps,
              act.amg_rebuilds, act.wall_seconds);
  report_measured("chain 3D march, active set: growth rate / rigid beads' (free rotation) - 1 "
                  "(h = a/1.5)",
                  act.growth_rate / free.growth - 1, 0, 0.1, "granular/ DEM, same chain");
  report_measured("chain 3D march, active set: t_chain / rigid beads' (free rotation) - 1 "
                  "(h = a/1.5)",
                  act.chain_lifetime / free.t_chain - 1, 0, 0.15, "granular/ DEM, same chain");
  EXPECT_NEAR(act.growth_rate / free.growth, 1.0, 0.1);
  EXPECT_NEAR(act.chain_lifetime / free.t_chain, 1.0, 0.15);

  ms.geometric_stiffness = false;
  ms.end_time = fe.chain_lifetime;
  const Chain3dMarchResult linear = m.march(ms);
  std::printf("without K_G: breached %d, largest rolling moment / lift-off %.3f, growth %.1f 1/s\n",
              int(linear.breached), linear.max_rolling_moment_ratio, linear.growth_rate);
  EXPECT_FALSE(linear.breached);
  EXPECT_TRUE(linear.static_positive_definite()); // K is positive definite
  EXPECT_FALSE(linear.static_negative_curvature);
  EXPECT_FALSE(fe.static_positive_definite()); // K + K_G is not: the bow is past buckling
  // CG of the static response stops at a direction of negative curvature (curvature_cg.h), and
  // from it and two random guesses LOBPCG finds the two lowest eigenpairs of (K + K_G, M) with
  // the prestress's ties (lowest_mode.h): sigma_j = sqrt(-lambda_j), the growth rates of the
  // frozen-contact chain's unstable modes. Measured at this mesh (docs/chain.md Sec. 8j): the
  // fastest is an S (antisymmetric about the middle bead), 15 363 1/s; the second a bow
  // (symmetric), 11 844 1/s; the third and fourth are stable. The air load is symmetric and
  // drives the bow only, so the march is the bow's u ~ c (cosh(sigma_2 t) - 1) (from rest under a
  // step load) plus the bounded response of the stable modes: the march's fitted growth rate
  // must be that of cosh(sigma_2 t) - 1 fitted the same way (the same samples and window), not
  // sigma_2 itself (coth(sigma t / 2) > 1: +9 % here).
  const auto symmetry = [](const std::vector<double>& y) {
    double same = 0, all = 0;
    for (std::size_t b = 0; b < y.size(); ++b) {
      same += y[b] * y[y.size() - 1 - b];
      all += y[b] * y[b];
    }
    return same / all;
  };
  ASSERT_EQ(fe.unstable_modes.size(), 2u);
  const auto& fastest = fe.unstable_modes[0];
  const auto& bow = fe.unstable_modes[1];
  std::printf("static response: %u CG iterations, negative curvature %d; unstable modes: %.1f "
              "1/s (symmetry %.4f) and %.1f 1/s (symmetry %.4f), %u LOBPCG iterations, converged "
              "%d; the march's %.1f 1/s\n",
              fe.static_iterations, int(fe.static_negative_curvature), fastest.growth_rate,
              symmetry(fastest.deflection), bow.growth_rate, symmetry(bow.deflection),
              fe.unstable_mode_iterations, int(fe.unstable_modes_converged), fe.growth_rate);
  EXPECT_TRUE(fe.static_negative_curvature);
  ASSERT_TRUE(fe.unstable_modes_converged);
  ASSERT_EQ(fastest.deflection.size(), 7u);
  EXPECT_LT(symmetry(fastest.deflection), -0.99); // an S: its mirror image is its negative
  EXPECT_GT(symmetry(bow.deflection), 0.99);      // a bow: its own mirror image
  EXPECT_GT(fastest.growth_rate, bow.growth_rate);
  std::vector<double> cosh_model;
  for (double t : fe.time) cosh_model.push_back(std::cosh(bow.growth_rate * t) - 1);
  const double t_end = fe.chain_lifetime;
  const double bow_fit = exponential_growth_rate(fe.time, cosh_model, 0.5 * t_end, t_end);
  report_measured("chain 3D march: frozen-contact growth rate / that of the bow mode's cosh "
                  "(LOBPCG's second mode, fitted alike) - 1 (h = a/1.5)",
                  fe.growth_rate / bow_fit - 1, 0, 0.06,
                  "second eigenvalue of (K + K_G, M): the mode the symmetric load drives");
  // 6 %: the stable symmetric modes' bounded response, which the largest bead's envelope holds
  // beside the bow (measured +4 %)
  EXPECT_NEAR(fe.growth_rate / bow_fit, 1.0, 0.06);
  // and no mode grows faster than the fastest: the march stays below the S's cosh fitted alike
  for (std::size_t i = 0; i < fe.time.size(); ++i)
    cosh_model[i] = std::cosh(fastest.growth_rate * fe.time[i]) - 1;
  EXPECT_LT(fe.growth_rate, exponential_growth_rate(fe.time, cosh_model, 0.5 * t_end, t_end));
}

// The contacts by active set (chain_3d_dynamics.h) where they open and close: the middle of three
// beads pushed along the axis toward bead 2 by a force of half the prestress's contact force
// (and, in the second case, also along y): contact 0 unloads, the rim of its patch opens, and
// contact 1 loads, closing pairs that were apart at the prestress. With K alone the dissipative
// march at dt = 20 periods of the middle bead's axial mode is quasi-static and settles on the
// static frictional contact solution of the same load (solve_shift: the prestress's active-set
// Newton, Signorini and Tresca-Coulomb on the same node pairs): the same displacement of the
// middle bead and the same pairs in contact.
// Finite rotations in the contact gaps (ContactKinematics::finite_rotations, docs/chain.md
// Sec. 8e), on the 7-bead chain at 20 Pa: the FE contacts' normal forces follow the overlap of the
// bead centres (exact geometry) as the chain buckles. Hertz, F / F0 = (delta / delta0)^(3/2),
// holds within 0.08 wherever delta >= 0.3 delta0 (measured 0.056: the centre overlap also holds
// the beads' own compression and bending between their contacts, and the clamped end beads'
// centres move, so the overlaps of contacts carrying the same force differ by up to 4 %), no
// contact carries more than the prestress, and the FE contacts' own separation (no pair in
// contact) comes within one step of the breach of the centre overlap. The linear kinematics on
// the same chain leave Hertz by more than 0.5 (the forces nearly double while the overlaps go to
// 0: the linear rotation's spurious overlap R theta^2 / 2 per bead, 1.66 delta0 at the end).
TEST(Chain3dDynamics, FiniteRotationContactsFollowTheCentreOverlap) {
  Chain3dSettings s = three_beads();
  s.n_beads = 7;
  s.air_pressure = 20;
  Chain3dModel m(s);
  ASSERT_TRUE(m.solve_normal().converged);
  Chain3dMarchSettings ms;
  ms.contacts = MarchContacts::active_set;
  ms.time_step = 5e-6;
  ms.end_time = 6e-4;
  ms.output_interval = 5e-6;
  // the step at the breach opens every pair, one group per iteration (65 iterations measured)
  ms.max_contact_iterations = 100;
  // the largest |F/F0 - (delta/delta0)^(3/2)| over the outputs and contacts with delta >= 0.3
  // delta0
  const auto off_hertz = [](const Chain3dMarchResult& r) {
    double worst = 0;
    for (std::size_t i = 0; i < r.time.size(); ++i)
      for (std::size_t k = 0; k < r.overlap[i].size(); ++k) {
        const double d = r.overlap[i][k] / r.overlap[0][k];
        if (d >= 0.3)
          worst = std::max(
              worst, std::abs(r.normal_force[i][k] / r.normal_force[0][k] - std::pow(d, 1.5)));
      }
    return worst;
  };
  ms.kinematics = ContactKinematics::finite_rotations;
  const Chain3dMarchResult fin = m.march(ms);
  ASSERT_FALSE(fin.linear_solver_failed);
  ASSERT_TRUE(fin.breached);
  EXPECT_EQ(fin.unconverged_steps, 0u);
  EXPECT_LT(fin.max_tension_fraction, 1e-9);
  const double fin_off = off_hertz(fin);
  EXPECT_LT(fin_off, 0.08);
  EXPECT_LT(fin.max_normal_force_over_prestress, 1.01);
  ASSERT_GE(fin.separation_time, 0.0);
  EXPECT_GE(fin.separation_time, fin.chain_lifetime - ms.time_step);
  EXPECT_LE(fin.separation_time, fin.chain_lifetime + ms.time_step);
  ms.kinematics = ContactKinematics::linear;
  ms.end_time = fin.chain_lifetime;
  const Chain3dMarchResult lin = m.march(ms);
  ASSERT_FALSE(lin.linear_solver_failed);
  const double lin_off = off_hertz(lin);
  EXPECT_GT(lin_off, 0.5);
  EXPECT_GT(lin.max_normal_force_over_prestress, 1.5);
  EXPECT_GT(lin.max_gap_correction_over_overlap, 1.0);
  std::printf("finite rotations: t_chain %.4e s, separation %.4e s, off Hertz %.3f, largest "
              "F/F0 %.3f, largest |dg|/delta0 %.2f, %.2f iterations per step, %.1f s; linear "
              "(to the same time): off Hertz %.3f, largest F/F0 %.3f, largest |dg|/delta0 %.2f\n",
              fin.chain_lifetime, fin.separation_time, fin_off, fin.max_normal_force_over_prestress,
              fin.max_gap_correction_over_overlap, double(fin.contact_iterations) / fin.steps,
              fin.wall_seconds, lin_off, lin.max_normal_force_over_prestress,
              lin.max_gap_correction_over_overlap);
  report_measured("chain 3D march, finite rotations: largest |F/F0 - (delta/delta0)^1.5| "
                  "(h = a/1.5)",
                  fin_off, 0, 0.08, "Hertz on the centre overlap");
}

TEST(Chain3dDynamics, SettledActiveSetMarchIsTheStaticFrictionalContact) {
  Chain3dSettings s = three_beads();
  s.cells_per_contact_radius = 2; // h = a/3: rings of pairs to open and close
  Chain3dModel probe(s);
  const double f_n = probe.solve_normal().contacts[0].normal_force;
  // the load as a uniform traction over the middle bead: no samples of a flow (a zero field),
  // only its net force, which the model spreads uniformly (Chain3dSettings::bead_air_traction)
  const auto load = [&](double fx, double fy) {
    Chain3dSettings::BeadAirTraction none, middle;
    for (const auto& d : std::vector<std::array<double, 3>>{
             {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}) {
      none.direction.push_back(d);
      none.traction.push_back({0, 0, 0});
    }
    middle = none;
    middle.force = {fx, fy};
    Chain3dSettings t = s;
    t.bead_air_traction = {none, middle, none};
    return t;
  };
  const double mass = s.density * 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
  for (const double fy_share : {0.0, 1.6}) {
    // fy: 1.6 times what the unloaded contact's friction can hold, mu (F_n - F_x), of which it
    // takes about half: the outer part of its patch slips (Cattaneo-Mindlin)
    const double fx = 0.5 * f_n, fy = fy_share * s.friction * (f_n - fx);
    Chain3dModel m(load(fx, fy));
    const Chain3dResult pre = m.solve_normal();
    ASSERT_TRUE(pre.converged);
    const Chain3dResult stat = m.solve_shift(0.0);
    ASSERT_TRUE(stat.converged);
    const double ux = stat.centre_displacement[1][0] - pre.centre_displacement[1][0];
    const double uy = stat.centre_displacement[1][1] - pre.centre_displacement[1][1];
    // the rim of contact 0 opens, contact 1 closes more pairs
    ASSERT_LT(stat.contacts[0].n_active, pre.contacts[0].n_active);
    ASSERT_GT(stat.contacts[1].n_active, pre.contacts[1].n_active);
    const double period = 2 * M_PI * std::sqrt(std::abs(ux) * mass / fx);
    Chain3dMarchSettings ms;
    ms.contacts = MarchContacts::active_set;
    ms.geometric_stiffness = false;
    ms.newmark_gamma = 0.6;
    ms.time_step = 20 * period;
    ms.output_interval = ms.time_step;
    ms.end_time = 40 * ms.time_step;
    const Chain3dMarchResult r = m.march(ms);
    ASSERT_FALSE(r.linear_solver_failed);
    const auto& c_end = r.centre_displacement.back()[1];
    const double ux_end = c_end[0] - pre.centre_displacement[1][0];
    const double uy_end = c_end[1] - pre.centre_displacement[1][1];
    std::printf("F = (%.3f, %.3f) F_n: static u = (%.4e, %.4e) m, pairs in contact %u, %u "
                "(prestress %u, %u), slipping %u, %u; march: u = (%.6f, %.6f) of it, pairs %u, "
                "%u, slipping %u, %u; %lu active-set iterations in %u steps, %u unsettled\n",
                fx / f_n, fy / f_n, ux, uy, stat.contacts[0].n_active, stat.contacts[1].n_active,
                pre.contacts[0].n_active, pre.contacts[1].n_active, stat.contacts[0].n_slip,
                stat.contacts[1].n_slip, ux_end / ux, fy > 0 ? uy_end / uy : 0.0,
                r.active_pairs.back()[0], r.active_pairs.back()[1], r.slip_pairs.back()[0],
                r.slip_pairs.back()[1], r.contact_iterations, r.steps, r.unconverged_steps);
    EXPECT_EQ(r.unconverged_steps, 0u);
    // a settled active set carries no tension: an open pair's force is 0 to the CG tolerance
    EXPECT_LT(r.max_tension_fraction, 1e-9);
    EXPECT_EQ(r.active_pairs.back()[0], stat.contacts[0].n_active);
    EXPECT_EQ(r.active_pairs.back()[1], stat.contacts[1].n_active);
    // 1e-3: the swing left after 40 steps and, with friction, the march's path (a pair that
    // slips stops where the step leaves it: Coulomb's path dependence) against the static
    // solve's single step
    report_measured("chain 3D march: settled active-set u_x / static frictional contact's - 1",
                    ux_end / ux - 1, 0, 1e-3, "solve_shift, same pairs");
    EXPECT_NEAR(ux_end / ux, 1.0, 1e-3);
    if (fy > 0) {
      // pairs slip on the way (the static solve's slipping pairs; once the load stands still
      // they stick where they slipped to: the march's stick is the step's relative slip 0)
      unsigned slipped = 0;
      for (const auto& row : r.slip_pairs) slipped = std::max(slipped, row[0] + row[1]);
      EXPECT_GT(stat.contacts[0].n_slip, 0u);
      EXPECT_GT(slipped, 0u);
      report_measured("chain 3D march: settled active-set u_y / static frictional contact's - 1",
                      uy_end / uy - 1, 0, 1e-3, "solve_shift, same pairs");
      EXPECT_NEAR(uy_end / uy, 1.0, 1e-3);
    }
  }
}

TEST(Chain3dDynamics, RefusesWhatItCannotMarch) {
  Chain3dSettings s = three_beads();
  Chain3dModel m(s);
  EXPECT_THROW(m.march(Chain3dMarchSettings{}), std::logic_error); // before solve_normal
  m.solve_normal();
  Chain3dMarchSettings bad;
  bad.time_step = 0;
  EXPECT_THROW(m.march(bad), std::invalid_argument);
  bad = Chain3dMarchSettings{};
  bad.newmark_gamma = 0.3;
  EXPECT_THROW(m.march(bad), std::invalid_argument);
  bad = Chain3dMarchSettings{};
  bad.contacts = MarchContacts::frozen; // the frozen ties have no gaps to correct
  bad.kinematics = ContactKinematics::finite_rotations;
  EXPECT_THROW(m.march(bad), std::invalid_argument);
}

} // namespace
} // namespace airgrain::chain
