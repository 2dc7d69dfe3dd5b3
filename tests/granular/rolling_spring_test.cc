// The elastic-plastic rolling spring (granular/rolling_spring.h) and its pair list in the DEM
// (granular/pair_rolling_springs.h): the torque-rotation loop, the cap and its dissipation, and
// energy: a free rolling oscillation of two grains keeps its energy, a capped one loses it, neither
// creates any.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "granular/dem_system.h"
#include "granular/pair_rolling_springs.h"
#include "granular/rolling_spring.h"
#include "tests/measured.h"

using namespace airgrain;

namespace {
// Drives omega_rel = +/- w e_z for `steps` steps each way and returns the work done against the
// spring, W = -sum M . omega_rel dt (the torque on i is M).
struct Loop {
  double work = 0, m_peak = 0, m_end = 0;
};
Loop drive(const RollingSpringLaw& law, double w, int steps, int reverse_steps) {
  const double dt = 1e-6;
  Vec3 m{};
  Loop l;
  const Vec3 n{1, 0, 0};
  for (int k = 0; k < steps + reverse_steps; ++k) {
    const Vec3 om{0, 0, k < steps ? w : -w};
    rolling_spring_step(m, n, om, dt, law);
    l.work -= dot(m, om) * dt;
    l.m_peak = std::max(l.m_peak, std::abs(m.z));
  }
  l.m_end = m.z;
  return l;
}
} // namespace

TEST(RollingSpring, ElasticLoopIsLinearAndGivesBackItsWork) {
  const RollingSpringLaw law{5e-7, 0};
  const double w = 10, dt = 1e-6;
  const int n = 1000; // theta = 1e-2 rad
  const Loop l = drive(law, w, n, n);
  // M = -k_r theta on the way out; back to 0 at theta = 0 (exact for a linear spring)
  EXPECT_NEAR(l.m_peak, law.stiffness * w * dt * n, 1e-12 * l.m_peak);
  EXPECT_NEAR(l.m_end, 0, 1e-12 * l.m_peak);
  // the work of the discrete loop: sum of k theta_k dtheta, out and back -> k dtheta^2 n (the
  // rectangle rule's error), i.e. zero as dt -> 0; relative to the peak energy k theta^2 / 2:
  const double e_peak = 0.5 * law.stiffness * std::pow(w * dt * n, 2);
  EXPECT_LT(std::abs(l.work) / e_peak, 2.0 / n + 1e-9);
  // twisting about the normal is not resisted, and the torque is perpendicular to n
  Vec3 m{};
  rolling_spring_step(m, {0, 0, 1}, {0.3, 0, 5}, dt, law);
  EXPECT_DOUBLE_EQ(m.z, 0);
  EXPECT_NEAR(m.x, -law.stiffness * 0.3 * dt, 1e-20);
}

TEST(RollingSpring, CapHoldsTheLimitAndDissipates) {
  const RollingSpringLaw law{5e-7, 1e-9}; // theta_y = M_max / k_r = 2e-3 rad
  const double w = 2, dt = 1e-6, theta_y = law.limit / law.stiffness;
  const int n = int(std::lround(3 * theta_y / (w * dt))); // out to 3 theta_y and back to 0
  const Loop l = drive(law, w, n, n);
  EXPECT_NEAR(l.m_peak, law.limit, 1e-12);
  // back at theta = 0 the spring holds +M_max (it unloaded over 2 theta_y and yielded again)
  EXPECT_NEAR(l.m_end, law.limit, 1e-12);
  // work in = stored M_max theta_y / 2 + dissipated 3 M_max theta_y (the elastic-plastic loop);
  // the rectangle rule is off by O(M_max w dt) per turning point.
  const double stored = 0.5 * law.limit * theta_y, dissipated = l.work - stored;
  airgrain::testing::report_measured(
      "rolling spring: dissipated / (3 M_max theta_y), loop to 3 theta_y",
      dissipated / (3 * law.limit * theta_y), 1, 1e-2, "elastic-perfectly-plastic loop");
  EXPECT_NEAR(dissipated / (3 * law.limit * theta_y), 1, 1e-2);
  EXPECT_GT(dissipated, 0);
}

namespace {
// Two touching glass beads (no friction, no gravity) joined by a rolling spring; grain 0 spins.
struct Pair {
  double e0 = 0, e_max = 0, e_end = 0;
  bool limited = false;
};
Pair spin_pair(double limit, int steps) {
  DemSettings s;
  s.gravity_on = false;
  s.friction_model = FrictionModel::none;
  s.dt = 5e-8;
  s.grain_contacts = false; // no Hertz push: the two grains stay put, only the spring acts
  DemSystem sys(s);
  const double r = 165e-6, delta = 6.6e-8;
  sys.particles.add(0, {0, 0, 0}, r, 2500);
  sys.particles.add(1, {2 * r - delta, 0, 0}, r, 2500);
  sys.particles.omega[0] = {0, 0, 200};
  RollingSpringPair p;
  p.id_i = 0, p.id_j = 1, p.stiffness = 5.6e-7, p.limit = limit;
  PairRollingSprings springs({p});
  sys.force_hook = [&](DemSystem& d) { springs.apply(d); };
  sys.setup();
  auto energy = [&] {
    return sys.kinetic_energy() + sys.rotational_energy() + springs.stored_energy();
  };
  Pair out;
  out.e0 = out.e_max = energy();
  for (int k = 0; k < steps; ++k) {
    sys.step();
    out.e_max = std::max(out.e_max, energy());
    out.limited = out.limited || springs.any_limited();
  }
  out.e_end = energy();
  return out;
}
} // namespace

TEST(RollingSpring, DemPairConservesElasticEnergyAndNeverCreatesAny) {
  // I = 2/5 m R^2 = 5.1e-16 kg m^2; omega_r = sqrt(2 k_r / I) ~ 4.7e4 rad/s: period 1.3e-4 s,
  // 2700 steps; 20000 steps are 7 periods.
  const Pair el = spin_pair(0, 20000);
  std::printf("elastic: E0 %.6g, max %.6g, end %.6g\n", el.e0, el.e_max, el.e_end);
  airgrain::testing::report_measured("rolling spring in DEM: max energy / initial - 1 (elastic)",
                                     el.e_max / el.e0 - 1, 0, 1e-5,
                                     "Verlet on a linear torque spring");
  // Verlet's energy error on a linear oscillator is of order (omega dt)^2 / 8 = 7e-7 relative
  // (measured 6.8e-7); 1e-5 leaves room for the rounding of 20000 steps.
  EXPECT_LT(el.e_max / el.e0 - 1, 1e-5);
  EXPECT_NEAR(el.e_end / el.e0, 1, 1e-5);
  // capped at 1/4 of the elastic peak torque sqrt(2 k_r E0): the cap dissipates
  const double m_peak = std::sqrt(2 * 5.6e-7 * el.e0);
  const Pair cap = spin_pair(0.25 * m_peak, 20000);
  std::printf("capped: E0 %.6g, max %.6g, end %.6g\n", cap.e0, cap.e_max, cap.e_end);
  EXPECT_TRUE(cap.limited);
  EXPECT_LT(cap.e_max / cap.e0 - 1, 1e-5);
  EXPECT_LT(cap.e_end, 0.9 * cap.e0);
  // The pair torques conserve the angular momentum I omega0: the common rotation omega0/2 of both
  // grains, energy E0/2, can never be dissipated (measured 0.563 E0 at the end).
  EXPECT_GT(cap.e_end, 0.5 * cap.e0 * (1 - 1e-6));
}
