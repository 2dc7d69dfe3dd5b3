// A sphere on an incline (gravity tilted by theta, floor at rest):
//  - rotation locked (a block): sticks below atan(mu), slides above with a = g (sin - mu cos);
//  - free sphere: rolls with a = (5/7) g sin theta while tan theta <= (7/2) mu,
//    slides with a = g (sin - mu cos) above that.
#include <gtest/gtest.h>

#include "granular/dem_system.h"
#include "tests/granular/static_overlap.h"
#include "tests/measured.h"

using namespace airgrain;

namespace {
double acceleration(double theta_deg, double mu, bool lock_rotation, double& slip_speed) {
  const double th = theta_deg * M_PI / 180, g = 9.81;
  DemSettings s;
  s.gravity = {g * std::sin(th), 0, -g * std::cos(th)};
  s.friction_model = FrictionModel::coulomb;
  s.coulomb.mu = mu;
  s.grain_material.youngs_modulus = 5e7;
  s.grain_material.restitution = 0.5;
  s.dt = 2e-7;
  DemSystem sys(s);
  const double r = 165e-6;
  // start at the static Hertz overlap, (4/3) Y* sqrt(r) delta^(3/2) = m g cos(theta), at rest
  const double m = 2500 * 4.0 / 3.0 * M_PI * r * r * r;
  const double delta = airgrain::testing::static_wall_overlap(s, r, m * g * std::cos(th));
  sys.particles.add(0, {0, 0, r - delta}, r, 2500);
  if (lock_rotation) sys.particles.lock_rotation(0);
  sys.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  sys.setup();
  sys.run(10000); // 2 ms: let the contact history build up
  const double v0 = sys.particles.v[0].x, t0 = sys.time;
  sys.run(20000);
  slip_speed = std::abs(sys.particles.v[0].x - r * sys.particles.omega[0].y);
  return (sys.particles.v[0].x - v0) / (sys.time - t0);
}
} // namespace

TEST(Incline, BlockSticksBelowFrictionAngle) {
  const double mu = 0.5; // friction angle 26.57 degrees
  double slip;
  const double a = acceleration(20, mu, true, slip);
  // Sticking: only the elastic creep of the Mindlin spring, far below g sin theta = 3.36 m/s^2.
  EXPECT_LT(std::abs(a), 1e-3 * 9.81);
  airgrain::testing::report_measured("block on incline 20 deg, mu 0.5: acceleration (m/s^2)", a, 0,
                                     1e-2, "sticks below atan mu");
}

TEST(Incline, BlockSlidesAboveFrictionAngle) {
  const double mu = 0.5, th = 35 * M_PI / 180;
  double slip;
  const double a = acceleration(35, mu, true, slip);
  const double expect = 9.81 * (std::sin(th) - mu * std::cos(th));
  // Exact for Coulomb sliding once the contact is static in the normal direction (the grain starts
  // at the static Hertz overlap); 0.1 % covers the creep of the Mindlin spring and round-off.
  EXPECT_NEAR(a, expect, 1e-3 * expect);
  airgrain::testing::report_measured("block sliding at 35 deg, mu 0.5: a / g(sin-mu cos)",
                                     a / expect, 1, 1e-3, "Coulomb sliding");
}

TEST(Incline, SphereRollsWhenFrictionSuffices) {
  const double mu = 0.5, th = 30 * M_PI / 180; // tan 30 = 0.577 < 3.5 mu
  double slip;
  const double a = acceleration(30, mu, false, slip);
  const double expect = 5.0 / 7.0 * 9.81 * std::sin(th);
  EXPECT_NEAR(a, expect, 1e-3 * expect); // rolling without slip; 0.1 % as above
  EXPECT_LT(slip, 1e-3 * a * 4e-3 + 1e-5);
  airgrain::testing::report_measured("sphere rolling at 30 deg: a / (5/7 g sin)", a / expect, 1,
                                     5e-3, "rigid rolling");
}

TEST(Incline, SphereSlidesWhenFrictionIsShort) {
  const double mu = 0.1, th = 30 * M_PI / 180; // tan 30 > 3.5 mu = 0.35
  double slip;
  const double a = acceleration(30, mu, false, slip);
  const double expect = 9.81 * (std::sin(th) - mu * std::cos(th));
  EXPECT_NEAR(a, expect, 1e-3 * expect);
  EXPECT_GT(slip, 1e-3);
  airgrain::testing::report_measured("sphere sliding at 30 deg, mu 0.1: a / g(sin-mu cos)",
                                     a / expect, 1, 1e-3, "Coulomb sliding");
}

TEST(RollingResistance, RollingSphereDeceleratesAtFiveSeventhsMuRG) {
  // Constant-torque rolling resistance M_r = mu_r R* F_n (R* = r on a wall): a sphere rolling
  // without slip on a level floor decelerates at a = (5/7) mu_r g (torque balance with rolling).
  DemSettings s;
  s.friction_model = FrictionModel::coulomb;
  s.coulomb.mu = 0.5;
  s.rolling_resistance = true;
  s.rolling_friction = 0.02;
  s.grain_material.youngs_modulus = 5e7;
  s.grain_material.restitution = 0.5;
  s.dt = 2e-7;
  DemSystem sys(s);
  const double r = 165e-6, g = 9.81, m = 2500 * 4.0 / 3.0 * M_PI * r * r * r;
  const double delta = airgrain::testing::static_wall_overlap(s, r, m * g);
  const double v0 = 0.05;
  sys.particles.add(0, {0, 0, r - delta}, r, 2500, {v0, 0, 0}, {0, v0 / r, 0});
  sys.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  sys.setup();
  sys.run(5000);
  const double va = sys.particles.v[0].x, ta = sys.time;
  sys.run(20000);
  const double a = (sys.particles.v[0].x - va) / (sys.time - ta);
  const double expect = -5.0 / 7.0 * s.rolling_friction * g;
  // Exact for the constant-torque model while rolling; the lever arm r - delta/2 of the friction
  // force (delta/r ~ 1e-4 here) and the sticking spring's creep: 1 %.
  EXPECT_NEAR(a, expect, 0.01 * std::abs(expect));
  airgrain::testing::report_measured("rolling resistance: a / (-(5/7) mu_r g)", a / expect, 1, 0.01,
                                     "constant-torque model");
}
