// The floating chain with the elastic patch (vms_chain/chain_dynamics.h, rolling_springs): the
// elastic-plastic rolling spring at every contact between its two limits, k_r -> 0 (the
// rotation-free chain) and k_r -> infinity without a cap (the rotation-locked chain).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "vms_chain/chain_dynamics.h"

namespace airgrain::chain {
namespace {

using airgrain::testing::report_measured;

ChainDynamicsSettings paper_chain() {
  ChainDynamicsSettings s; // 11 beads, sigma 330 um, overlap 2e-4 sigma, 20 Pa, dt 5e-8 s
  s.end_time = 2e-3;
  s.after_breach = 0;
  return s;
}

TEST(ChainRolling, VanishingStiffnessRecoversTheRotationFreeChain) {
  ChainDynamicsSettings s = paper_chain();
  const ChainDynamicsResult free_chain = run_chain_dynamics(s);
  s.rolling_springs = true;
  s.rolling_stiffness_factor = 1e-8; // k_r 5.6e-15 N m: 1e-8 of the flat punch
  const ChainDynamicsResult soft = run_chain_dynamics(s);
  ASSERT_TRUE(free_chain.breached);
  ASSERT_TRUE(soft.breached);
  std::printf("t_chain free %.6g s, k_r -> 0 %.6g s\n", free_chain.chain_lifetime,
              soft.chain_lifetime);
  // The buckling mode grows from round-off and the air load; a torque 1e-8 of the elastic patch's
  // changes its growth rate by ~1e-8 relative: the lifetimes agree to the output of one step.
  report_measured("chain rolling: t_chain(k_r = 1e-8 flat punch) / t_chain(rotation free)",
                  soft.chain_lifetime / free_chain.chain_lifetime, 1, 1e-3, "limit k_r -> 0");
  EXPECT_NEAR(soft.chain_lifetime / free_chain.chain_lifetime, 1, 1e-3);
}

TEST(ChainRolling, StiffUncappedSpringRecoversTheRotationLockedChain) {
  // Above the slip threshold of the locked chain (Delta p_c = 8.7 kPa at this overlap), where the
  // locked chain breaks by slip at the supports.
  ChainDynamicsSettings s = paper_chain();
  s.pressure_difference = 1.25e4;
  s.friction = FrictionModel::coulomb;
  s.coulomb.mu = 0.6;
  s.lock_rotation = true;
  const ChainDynamicsResult locked = run_chain_dynamics(s);
  s.lock_rotation = false;
  s.rolling_springs = true;
  s.rolling_limit_coefficient = 0;  // no cap
  s.rolling_stiffness_factor = 1e4; // k_r 5.6e-3 N m; dt limit sqrt(I / k_r) = 3e-7 s > dt
  const ChainDynamicsResult stiff = run_chain_dynamics(s);
  ASSERT_TRUE(locked.breached);
  ASSERT_TRUE(stiff.breached);
  std::printf("t_chain locked %.6g s, k_r = 1e4 flat punch %.6g s; yield %.6g %.6g\n",
              locked.chain_lifetime, stiff.chain_lifetime, locked.yield_time, stiff.yield_time);
  // A stiff spring leaves the beads a rotation of order M / k_r, 1e-4 of the free one: the slip
  // history is the locked one to a few per cent (the residual rotation shifts the slip onset).
  report_measured(
      "chain rolling: t_chain(k_r = 1e4 flat punch, no cap) / t_chain(locked), 12.5 kPa",
      stiff.chain_lifetime / locked.chain_lifetime, 1, 0.05, "limit k_r -> infinity");
  EXPECT_NEAR(stiff.chain_lifetime / locked.chain_lifetime, 1, 0.05);
  // and at 20 Pa the stiff chain holds, as the locked one does
  s.pressure_difference = 20;
  s.end_time = 1e-3;
  const ChainDynamicsResult holds = run_chain_dynamics(s);
  EXPECT_FALSE(holds.breached);
  EXPECT_FALSE(holds.unstable);
}

TEST(ChainRolling, TimeStepLimitIncludesTheRollingSpring) {
  ChainDynamicsSettings s = paper_chain();
  const double base = chain_time_step_limit(s);
  s.rolling_springs = true;
  EXPECT_DOUBLE_EQ(chain_time_step_limit(s), base); // k_r of the flat punch is far softer
  s.rolling_stiffness_factor = 1e6;                 // sqrt(I / k_r) = 3e-8 s
  const double r = 0.5 * s.diameter;
  const double inertia = 0.4 * s.material.density * 4.0 / 3.0 * M_PI * r * r * r * r * r;
  EXPECT_NEAR(chain_time_step_limit(s), std::sqrt(inertia / chain_rolling_stiffness(s)),
              1e-12 * base);
}

} // namespace
} // namespace airgrain::chain
