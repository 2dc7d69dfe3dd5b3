// Oblique impacts of a sphere on a wall (Maw, Barber & Fawcett 1976; Walton 1993):
//  - gross sliding (large incidence): the tangential velocity drops by mu (1 + e) v_n, the spin
//    grows by (5/2) mu (1 + e) v_n / r (rigid-body impulse theory, exact with Coulomb friction);
//  - sticking (small incidence): with k_t/k_n = 2/7 for the linear law the tangential oscillation
//    has the normal period, so an elastic, undamped impact reverses the contact-point tangential
//    velocity: beta_t = -w_t'/w_t = +1 (Walton 1993, Eq. 4.20 limit).
#include <gtest/gtest.h>

#include "granular/dem_system.h"
#include "granular/time_step.h"
#include "tests/measured.h"

using namespace airgrain;

namespace {
struct Impact {
  double dvt, domega, beta_t, vn_out;
  double max_overlap_ratio; // max delta / 2r during the impact
};
Impact impact(NormalModel model, double vt, double vn, double mu, double e, bool tdamp) {
  DemSettings s;
  s.gravity_on = false;
  s.normal_model = model;
  s.friction_model = FrictionModel::coulomb;
  s.coulomb.mu = mu;
  s.grain_material.restitution = e;
  s.grain_material.youngs_modulus = 5e7;
  s.wall_material = s.grain_material;
  s.linear_kn = 2e3;
  s.linear_kn_wall = 2e3;
  s.kt_over_kn = 2.0 / 7.0;
  s.tangential_damping = tdamp;
  s.limit_normal_force = true;
  DemSystem sys(s);
  const double r = 165e-6;
  sys.particles.add(0, {0, 0, r + 1e-7}, r, 2500, {vt, 0, -vn});
  sys.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  const TimeStepLimits lim = time_step_limits(sys, vn);
  sys.settings.dt = lim.contact_time / 1000;
  sys.setup();
  bool touched = false;
  double max_ratio = 0;
  for (int k = 0; k < 1000000; ++k) {
    sys.step();
    max_ratio = std::max(max_ratio, sys.diagnostics.max_overlap_ratio);
    const bool t = sys.particles.x[0].z < r;
    if (t) touched = true;
    if (touched && !t) break;
  }
  const Vec3 v = sys.particles.v[0], w = sys.particles.omega[0];
  // contact-point tangential velocity w_t = v_x - r w_y (sphere above the floor, normal +z)
  const double wt_in = vt, wt_out = v.x - r * w.y;
  return {vt - v.x, w.y, -wt_out / wt_in, v.z, max_ratio};
}
} // namespace

TEST(ObliqueImpact, GrossSlidingFollowsImpulseTheory) {
  const double vn = 0.5, mu = 0.3, e = 0.8, r = 165e-6;
  for (double vt : {2.0, 5.0}) { // psi = vt / (mu (1+e) vn) = 7.4, 18.5 > 7/2: sliding throughout
    const Impact im = impact(NormalModel::hertz, vt, vn, mu, e, true);
    // Coulomb sliding throughout: the tangential impulse is mu times the normal one,
    // m (v_n + v_n'), with the measured rebound v_n' (e within 0.5 %, see the collision test).
    const double dvt = mu * (vn + im.vn_out);
    EXPECT_NEAR(im.vn_out, e * vn, 0.005 * e * vn);
    // exact up to the few steps at contact onset where the spring has not yet reached the cap
    // (the first k_t xi < mu F_n steps, ~ 1e-3 of the impulse): 0.2 %
    EXPECT_NEAR(im.dvt, dvt, 2e-3 * dvt) << "vt = " << vt;
    // The torque acts at the contact point, c = r - delta/2 from the centre (as LIGGGHTS), so
    // the spin gain falls short of the rigid (5/2) dv_t / r by up to delta_max / 2r:
    const double spin = im.domega * r / (2.5 * dvt);
    EXPECT_LE(spin, 1 + 2e-3) << "vt = " << vt;
    EXPECT_GE(spin, 1 - im.max_overlap_ratio - 2e-3) << "vt = " << vt;
    airgrain::testing::report_measured("oblique impact, sliding (vt=" + std::to_string(vt) +
                                           "): dv_t / mu(1+e)v_n",
                                       im.dvt / dvt, 1, 2e-3, "rigid impulse theory");
  }
}

TEST(ObliqueImpact, StickingReversesTangentialVelocity) {
  // elastic, undamped, large mu: the tangential spring completes a half oscillation in contact
  const Impact im = impact(NormalModel::linear, 0.01, 0.5, 10.0, 0.9999, false);
  // beta_t = 1 exactly for equal tangential and normal periods; the force limit and the time
  // discretisation (t_c/1000) leave < 1 %.
  EXPECT_NEAR(im.beta_t, 1.0, 0.01);
  airgrain::testing::report_measured("oblique impact, sticking: tangential restitution beta_t",
                                     im.beta_t, 1, 0.01, "Walton 1993 (kt/kn = 2/7)");
}

TEST(ObliqueImpact, TangentialRestitutionAcrossRegimes) {
  // Gross sliding (psi = w_t / (mu (1+e) v_n) > 7/2): beta_t = -1 + (7/2) / psi exactly (Walton
  // 1993); below that the contact sticks part of the time and beta_t stays within [-1, 1].
  const double vn = 0.5, mu = 0.3, e = 0.8;
  for (double vt : {0.01, 0.1, 0.3, 1.0, 3.0}) {
    const Impact im = impact(NormalModel::hertz, vt, vn, mu, e, true);
    const double psi = vt / (mu * (vn + im.vn_out));
    if (psi > 3.5) {
      const double expect = -1 + 3.5 / psi;
      // as the impulse test above, plus the lever-arm shortfall of the spin (r w' short by up to
      // delta_max/2r of (5/2) mu (v_n + v_n'))
      const double tol = 2e-3 + 2.5 * mu * (vn + im.vn_out) / vt * im.max_overlap_ratio;
      EXPECT_NEAR(im.beta_t, expect, tol) << "vt = " << vt;
      airgrain::testing::report_measured("oblique impact beta_t at psi=" + std::to_string(psi),
                                         im.beta_t, expect, tol, "Walton 1993 sliding branch");
    } else {
      EXPECT_GE(im.beta_t, -1.0 - 1e-9) << "vt = " << vt;
      EXPECT_LE(im.beta_t, 1.0 + 1e-9) << "vt = " << vt;
    }
  }
}
