// Friction laws: Eq. (1) limits and decay; rate-and-state static strength growing with the
// logarithm of hold time and steady state mu_0 + (a - b) ln(V/V_0); a sliding block decelerates
// at the law's mu(V) g.
#include <gtest/gtest.h>

#include "granular/dem_system.h"
#include "granular/friction_laws.h"
#include "tests/granular/static_overlap.h"
#include "tests/measured.h"

using namespace airgrain;

TEST(VelocityWeakening, Eq1Limits) {
  const VelocityWeakeningFriction f{0.6, 0.47, 10.0};
  EXPECT_DOUBLE_EQ(f.coefficient(0.0, 0), 0.6);                 // mu_s at zero slip
  EXPECT_NEAR(f.coefficient(100.0, 0), 0.47, 1e-12);            // mu_d at high slip (e^-1000)
  EXPECT_NEAR(f.coefficient(0.1, 0), 0.47 + 0.13 / M_E, 1e-15); // decay: V = 1/C gives 1/e
  // monotone decreasing
  double prev = 1;
  for (double v = 0; v < 1; v += 0.01) {
    EXPECT_LT(f.coefficient(v, 0), prev);
    prev = f.coefficient(v, 0);
  }
}

TEST(RateAndState, StaticStrengthGrowsWithLogHoldTime) {
  const RateStateFriction f; // a = 0.01, b = 0.015, V0 = 1e-3, Dc = 1e-6
  // Hold at rest from theta = Dc/V0 for t_hold, then slide at V0: mu = mu0 + b ln(V0 theta/Dc).
  std::vector<double> holds{1e-3, 1e-2, 1e-1, 1.0}, mus;
  for (double th : holds) {
    double theta = f.dc / f.v0;
    const int n = 1000;
    for (int k = 0; k < n; ++k) theta = f.evolve_state(theta, 0.0, th / n);
    mus.push_back(f.coefficient(f.v0, theta));
  }
  for (std::size_t k = 2; k < holds.size(); ++k) { // holds >= 10 theta_0
    const double slope = (mus[k] - mus[k - 1]) / std::log(holds[k] / holds[k - 1]);
    // theta = Dc/V0 + t_hold: slope -> b once t_hold >> Dc/V0 = 1 ms: within 10 % from 10 ms on
    EXPECT_NEAR(slope, f.b, 0.1 * f.b) << "hold " << holds[k];
    if (k + 1 == holds.size())
      airgrain::testing::report_measured("rate-and-state d mu / d ln t_hold", slope, f.b, 0.1 * f.b,
                                         "Dieterich aging law");
  }
}

TEST(RateAndState, SteadyStateFollowsAMinusB) {
  const RateStateFriction f;
  for (double v : {1e-4, 1e-3, 1e-2, 1e-1}) {
    double theta = 1.0; // far from steady state
    for (int k = 0; k < 2000; ++k) theta = f.evolve_state(theta, v, 50 * f.dc / v / 2000);
    const double mu = f.coefficient(v, theta);
    const double expect = f.mu0 + (f.a - f.b) * std::log(v / f.v0);
    // after 50 D_c of slip theta relaxes to Dc/V up to exp(-50): exact to round-off
    EXPECT_NEAR(mu, expect, 1e-9) << "V = " << v;
  }
}

TEST(RateAndState, AgingLawUpdateIsExact) {
  const RateStateFriction f;
  // one step of length T equals many small steps (the update integrates the ODE exactly)
  double a = 2e-3, b = 2e-3;
  const double v = 3e-4, T = 0.02;
  a = f.evolve_state(a, v, T);
  for (int k = 0; k < 10000; ++k) b = f.evolve_state(b, v, T / 10000);
  EXPECT_NEAR(a, b, 1e-12 * std::abs(a) + 1e-15);
}

TEST(VelocityWeakening, SlidingBlockDeceleratesAtMuOfV) {
  // A rotation-locked grain pushed along the floor at V0: dV/dt = -mu_c(V) g with Eq. (1).
  DemSettings s;
  s.friction_model = FrictionModel::velocity_weakening;
  s.velocity_weakening = {0.6, 0.47, 10.0};
  s.grain_material.youngs_modulus = 5e7;
  s.grain_material.restitution = 0.5;
  s.dt = 2e-7;
  DemSystem sys(s);
  const double r = 165e-6, g = 9.81, m = 2500 * 4.0 / 3.0 * M_PI * r * r * r;
  const double delta = airgrain::testing::static_wall_overlap(s, r, m * g);
  sys.particles.add(0, {0, 0, r - delta}, r, 2500, {0.2, 0, 0});
  sys.particles.lock_rotation(0);
  sys.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  sys.setup();
  sys.run(1000);
  for (int k = 0; k < 5; ++k) {
    const double v0 = sys.particles.v[0].x;
    sys.run(500);
    const double v1 = sys.particles.v[0].x;
    const double a = (v1 - v0) / (500 * s.dt);
    const double expect = -s.velocity_weakening.coefficient(0.5 * (v0 + v1), 0) * g;
    // mu varies by < 1e-4 over the window (dV = 1e-3 m/s); sliding is exact Coulomb
    EXPECT_NEAR(a, expect, 2e-3 * std::abs(expect)) << "V = " << v0;
  }
}
