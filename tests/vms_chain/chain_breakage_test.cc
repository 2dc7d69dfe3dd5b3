// The floating chain under the air load (vms_chain/chain_dynamics.h): the limits of friction, the
// static yield threshold of the half chain, and the hard cases.
#include <cmath>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "vms_chain/chain_dynamics.h"

namespace airgrain::chain {
namespace {

using airgrain::testing::report_measured;

ChainDynamicsSettings paper_chain() {
  ChainDynamicsSettings s; // 11 beads, sigma 330 um, overlap 2e-4 sigma, 20 Pa, dt 5e-8 s
  s.end_time = 3e-3;
  s.after_breach = 0;
  return s;
}
double bead_mass(const ChainDynamicsSettings& s) {
  const double r = 0.5 * s.diameter;
  return s.material.density * 4.0 / 3.0 * M_PI * r * r * r;
}
double air_force(const ChainDynamicsSettings& s) {
  const double r = 0.5 * s.diameter;
  return s.pressure_difference * M_PI * r * r;
}
// Hertz force of a bead pair at the overlap, (4/3) E* sqrt(R/2) delta^(3/2).
double pair_force(const ChainDynamicsSettings& s) {
  const double e_eff = effective_youngs_modulus(s.material, s.material);
  return 4.0 / 3.0 * e_eff * std::sqrt(0.25 * s.diameter * s.overlap) * s.overlap;
}

TEST(ChainBreakage, WithoutFrictionBreaksAtOnce) {
  for (const bool locked : {false, true}) {
    ChainDynamicsSettings s = paper_chain();
    s.friction = FrictionModel::none;
    s.lock_rotation = locked;
    const ChainDynamicsResult r = run_chain_dynamics(s);
    ASSERT_TRUE(r.breached);
    EXPECT_FALSE(r.unstable);
    // Bound: an end bead free of friction slides off its support bead once it has risen by
    // y_open = sqrt(sigma^2 - (sigma - delta)^2); under the air force alone (the compression
    // only pushes it further out) that takes at most t = sqrt(2 y_open m / F_air).
    const double y_open =
        std::sqrt(s.diameter * s.diameter - (s.diameter - s.overlap) * (s.diameter - s.overlap));
    const double t_bound = std::sqrt(2 * y_open * bead_mass(s) / air_force(s));
    report_measured(std::string("chain: frictionless t_chain / free-slide bound, rotation ") +
                        (locked ? "locked" : "free"),
                    r.chain_lifetime / t_bound, 1, 0, "kinematics of the end bead");
    EXPECT_LE(r.chain_lifetime, t_bound);
  }
}

TEST(ChainBreakage, HighFrictionWithRollingResistedDoesNotBreak) {
  ChainDynamicsSettings s = paper_chain();
  s.friction = FrictionModel::coulomb;
  s.coulomb.mu = 10;
  s.lock_rotation = true;
  s.end_time = 2e-3; // 7x the frictionless lifetime
  const ChainDynamicsResult r = run_chain_dynamics(s);
  EXPECT_FALSE(r.yielded);
  EXPECT_FALSE(r.breached);
  EXPECT_FALSE(r.unstable);
  // The chain deflects only elastically (Mindlin springs): far below the overlap.
  double umax = 0;
  for (const auto& u : r.displacement.back()) umax = std::max(umax, std::abs(u.y));
  report_measured("chain: mu 10, rotation locked: max deflection / overlap after 2 ms",
                  umax / s.overlap, 0, 1, "elastic (Mindlin) deflection only");
  EXPECT_LT(umax, s.overlap);
}

TEST(ChainBreakage, YieldThresholdOfTheHalfChain) {
  // Static equilibrium of half of the chain (rotation locked, Coulomb friction): the support
  // contact carries the air force of N/2 beads, T = (N/2) Delta p pi R^2, against mu F_n: the
  // chain yields iff Delta p > Delta p_c = mu F_n / ((N/2) pi R^2). The wall supports are placed
  // to carry the same F_n as a bead pair, so the threshold is the same for both supports.
  for (const EndSupport support : {EndSupport::fixed_beads, EndSupport::walls}) {
    ChainDynamicsSettings s = paper_chain();
    s.supports = support;
    s.friction = FrictionModel::coulomb;
    s.coulomb.mu = 0.6;
    s.lock_rotation = true;
    s.end_time = 1e-3;
    const double r = 0.5 * s.diameter;
    const double dp_c = s.coulomb.mu * pair_force(s) / (0.5 * s.n_beads * M_PI * r * r);
    // Below: 0.45 dp_c stays below the threshold even with the dynamic overshoot (at most 2x) of
    // a suddenly applied load.
    s.pressure_difference = 0.45 * dp_c;
    const ChainDynamicsResult below = run_chain_dynamics(s);
    EXPECT_FALSE(below.yielded);
    EXPECT_FALSE(below.breached);
    s.pressure_difference = 1.25 * dp_c;
    const ChainDynamicsResult above = run_chain_dynamics(s);
    EXPECT_TRUE(above.yielded);
    if (support == EndSupport::fixed_beads) {
      EXPECT_TRUE(above.breached);
    } else {
      // Between infinite flat walls the slipping chain slides along them as a block under the
      // uniform load: no contact opens, but every bead has moved far beyond the overlap.
      for (const auto& u : above.displacement.back()) EXPECT_GT(u.y, 10 * s.overlap);
    }
    report_measured(std::string("chain: yields at 1.25 Delta p_c (1) and not at 0.45 (0), ") +
                        (support == EndSupport::walls ? "walls" : "fixed beads"),
                    double(above.yielded) - double(below.yielded), 1, 0,
                    "static equilibrium of the half chain");
  }
}

TEST(ChainBreakage, HardCasesStayStable) {
  // Large Delta p (1000 x the paper's), a tiny overlap (1e-6 sigma = 0.33 nm), and dt at 0.9 of
  // the Verlet limit: finite states, a breach, no overlap above 5 % sigma.
  {
    ChainDynamicsSettings s = paper_chain();
    s.pressure_difference = 2e4;
    const ChainDynamicsResult r = run_chain_dynamics(s);
    EXPECT_FALSE(r.unstable);
    EXPECT_TRUE(r.breached);
  }
  {
    ChainDynamicsSettings s = paper_chain();
    s.overlap = 1e-6 * s.diameter;
    s.end_time = 5e-3;
    const ChainDynamicsResult r = run_chain_dynamics(s);
    EXPECT_FALSE(r.unstable);
    EXPECT_TRUE(r.breached);
  }
  {
    ChainDynamicsSettings s = paper_chain();
    const ChainDynamicsResult ref = run_chain_dynamics(s);
    s.dt = 0.9 * chain_time_step_limit(s);
    const ChainDynamicsResult r = run_chain_dynamics(s);
    EXPECT_FALSE(r.unstable);
    ASSERT_TRUE(r.breached && ref.breached);
    // The breach time is set by the buckling growth (~1e-4 s), resolved at either dt: 10 %.
    report_measured("chain: t_chain(dt = 0.9 dt_limit) / t_chain(5e-8 s)",
                    r.chain_lifetime / ref.chain_lifetime, 1, 0.1, "dt convergence");
    EXPECT_NEAR(r.chain_lifetime / ref.chain_lifetime, 1, 0.1);
    EXPECT_GT(chain_time_step_limit(s), 5e-8); // the paper's dt is within the limit
  }
}

TEST(ChainBreakage, TimeDependentLoadSwitchedOnLaterShiftsTheBreach) {
  // The air load as a history (the time-dependent cross flow's, chain_dynamics.h): zero until
  // t1, then the prescribed Delta p pi R^2. The prestressed chain is in equilibrium without load,
  // so nothing happens before t1 and the breach comes t1 after the constant load's.
  ChainDynamicsSettings s = paper_chain();
  const ChainDynamicsResult ref = run_chain_dynamics(s);
  const double t1 = 1e-4;
  const Vec3 f{0, air_force(s), 0};
  s.air_force_times = {0, t1, t1 + s.dt, s.end_time};
  s.air_force_history = {std::vector<Vec3>(s.n_beads, Vec3{}), std::vector<Vec3>(s.n_beads, Vec3{}),
                         std::vector<Vec3>(s.n_beads, f), std::vector<Vec3>(s.n_beads, f)};
  const ChainDynamicsResult r = run_chain_dynamics(s);
  ASSERT_TRUE(ref.breached && r.breached);
  EXPECT_FALSE(r.yielded && r.yield_time < t1); // no slip before the load
  // 1 %: the load's one-step ramp and the output-independent breach detection leave the shift
  // exact to a few dt (5e-8 s) in principle; 1 % of t_chain allows the rounding of the
  // equilibrium state, which seeds the buckling.
  report_measured("chain: (t_chain(load from t1) - t1) / t_chain",
                  (r.chain_lifetime - t1) / ref.chain_lifetime, 1, 0.01, "time shift of the load");
  EXPECT_NEAR((r.chain_lifetime - t1) / ref.chain_lifetime, 1, 0.01);
  // a mismatched history is a programming error
  s.air_force_times.pop_back();
  EXPECT_THROW(run_chain_dynamics(s), std::invalid_argument);
}

} // namespace
} // namespace airgrain::chain
