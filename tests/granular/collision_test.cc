// Head-on binary collisions: the measured restitution equals the set e (Hertz and linear), and the
// Hertz contact duration follows t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5) (Johnson 1985, Eq. 11.24).
#include <gtest/gtest.h>

#include "granular/dem_system.h"
#include "granular/time_step.h"
#include "tests/measured.h"

using namespace airgrain;

namespace {
struct Collision {
  double restitution;
  double duration;
};

// Two equal glass beads approaching at relative speed v; measures rebound speed and contact time.
Collision collide(NormalModel model, double e, double v, double dt_fraction, bool limit = true,
                  RestitutionMapping mapping = RestitutionMapping::exact) {
  DemSettings s;
  s.gravity_on = false;
  s.normal_model = model;
  s.friction_model = FrictionModel::coulomb;
  s.grain_material.restitution = e;
  s.linear_kn = 2e4;
  s.limit_normal_force = limit;
  s.restitution_mapping = mapping;
  DemSystem sys(s);
  const double r = 165e-6;
  sys.particles.add(0, {-r - 1e-6, 0, 0}, r, 2500, {0.5 * v, 0, 0});
  sys.particles.add(1, {r + 1e-6, 0, 0}, r, 2500, {-0.5 * v, 0, 0});
  const double m = 2500 * 4.0 / 3.0 * M_PI * r * r * r;
  const double tc =
      model == NormalModel::hertz
          ? hertz_contact_time(0.5 * m, 0.5 * r,
                               effective_youngs_modulus(s.grain_material, s.grain_material), v)
          : linear_contact_time(s.linear_kn, 0.5 * m, e) * 1.5;
  sys.settings.dt = tc * dt_fraction;
  sys.setup();
  double t_in = -1, t_out = -1;
  for (int k = 0; k < 10000000 && t_out < 0; ++k) {
    sys.step();
    const bool touching = norm(sys.particles.x[1] - sys.particles.x[0]) < 2 * r;
    if (touching && t_in < 0) t_in = sys.time;
    if (!touching && t_in >= 0) t_out = sys.time;
  }
  const double v_after = sys.particles.v[1].x - sys.particles.v[0].x;
  return {v_after / v, t_out - t_in};
}
} // namespace

TEST(BinaryCollision, HertzRestitutionEqualsSetValue) {
  for (double e : {0.1, 0.3, 0.6, 0.9, 0.99}) {
    for (double v : {0.05, 1.0}) {
      const Collision c = collide(NormalModel::hertz, e, v, 1.0 / 400);
      // beta is calibrated on the dimensionless collision (RK4, 1e-12). What is left is the DEM's
      // own error: velocity Verlet evaluates the dashpot with the half-step velocity and the force
      // limit switches inside a step, both O(dt/t_c) = 0.25 % relative, times the damping
      // strength (-beta up to 1.3 at e = 0.1): 0.5 % of e, 1.5 % at e = 0.1.
      EXPECT_NEAR(c.restitution, e, (e < 0.2 ? 0.015 : 0.005) * e) << "e = " << e << ", v = " << v;
      airgrain::testing::report_measured(
          "hertz restitution (set e=" + std::to_string(e) + ", v=" + std::to_string(v) + " m/s)",
          c.restitution, e, (e < 0.2 ? 0.015 : 0.005) * e, "set value");
    }
  }
}

TEST(BinaryCollision, LinearRestitutionEqualsSetValue) {
  for (double e : {0.1, 0.5, 0.9}) {
    const Collision c = collide(NormalModel::linear, e, 0.5, 1.0 / 400);
    EXPECT_NEAR(c.restitution, e, (e < 0.2 ? 0.015 : 0.005) * e) << "e = " << e; // as for Hertz
    airgrain::testing::report_measured("linear restitution (set e=" + std::to_string(e) + ")",
                                       c.restitution, e, (e < 0.2 ? 0.015 : 0.005) * e,
                                       "set value");
  }
}

TEST(BinaryCollision, LiggghtsMappingMatchesTheory) {
  // Without the force limit Tsuji's beta(e) is exact for the linear law...
  for (double e : {0.1, 0.5, 0.9}) {
    const Collision c =
        collide(NormalModel::linear, e, 0.5, 1.0 / 400, false, RestitutionMapping::liggghts);
    EXPECT_NEAR(c.restitution, e, (e < 0.2 ? 0.015 : 0.005) * e) << "e = " << e; // as above
  }
  // ...and for Hertz it is the approximation LIGGGHTS uses: within 6 % at e = 0.3 and 3 % at
  // e >= 0.6 (Antypov & Elliott, EPL 94, 50004 (2011), Fig. 1); with the force limit the rebound
  // is faster, which is why airgrain calibrates beta by default.
  for (double e : {0.3, 0.6, 0.9}) {
    const Collision free =
        collide(NormalModel::hertz, e, 0.5, 1.0 / 400, false, RestitutionMapping::liggghts);
    EXPECT_NEAR(free.restitution, e, e < 0.5 ? 0.06 * e : 0.03 * e) << "e = " << e;
    const Collision limited =
        collide(NormalModel::hertz, e, 0.5, 1.0 / 400, true, RestitutionMapping::liggghts);
    EXPECT_GT(limited.restitution, free.restitution) << "e = " << e;
  }
}

TEST(BinaryCollision, HertzContactDurationMatchesJohnson) {
  for (double v : {0.05, 0.5, 2.0}) {
    const Collision c = collide(NormalModel::hertz, 0.999, v, 1.0 / 500);
    DemSettings s;
    const double r = 165e-6, m = 2500 * 4.0 / 3.0 * M_PI * r * r * r;
    const double tc = hertz_contact_time(
        0.5 * m, 0.5 * r, effective_youngs_modulus(s.grain_material, s.grain_material), v);
    // 2.87 is Johnson's rounded coefficient of the elastic integral (2.9432 * (5/16)^(2/5)...);
    // with e = 0.999 the damping lengthens the contact by < 0.1 %; dt = t_c/500 quantises it by
    // 0.2 %: 1 % covers both.
    EXPECT_NEAR(c.duration / tc, 1.0, 0.01) << "v = " << v;
    airgrain::testing::report_measured(
        "hertz contact duration / Johnson 2.87(...)^(1/5), v=" + std::to_string(v) + " m/s",
        c.duration / tc, 1.0, 0.01, "Johnson 1985 Eq. 11.24");
  }
}
