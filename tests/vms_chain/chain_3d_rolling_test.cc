// Rolling of a prestressed two-bead contact in the 3D Galerkin chain (vms_chain/chain_3d.h,
// solve_rotation): opposite rigid rotations -/+ theta_rel/2 of the clamped outer hemispheres about
// z at fixed overlap. Checked against the tilted flat punch, M = (4/3) E* a^3 theta_rel (Johnson,
// Contact Mechanics, 1985; the rocking stiffness of a rigid circular footing), which for a Hertz
// contact is the same number as F R* theta_rel: the Hertz pressure carried along by the material
// over the rolling shift theta_rel R/2 (docs/chain.md Sec. 8, "Rolling").
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "vms_chain/chain_3d.h"
#include "vms_chain/hertz.h"

namespace airgrain::chain {
namespace {

using airgrain::testing::report_measured;

// Q1, h = a/3 (the coarse 3D resolution, about 2 s a solve here), the paper's overlap 2e-4 sigma.
Chain3dSettings two_beads() {
  Chain3dSettings s;
  s.n_beads = 2;
  s.overlap = 2e-4 * 2 * s.radius;
  s.cells_per_contact_radius = 2;
  s.friction = 0.6;
  return s;
}

TEST(Chain3dRolling, StiffnessIsTheFlatPunchAndTheMomentOfTheCarriedHertzPressure) {
  const Chain3dSettings s = two_beads();
  const HertzContactPair hz =
      HertzContactPair::equal_spheres(s.radius, s.youngs_modulus, s.poisson_ratio);
  Chain3dModel m(s);
  const Chain3dResult pre = m.solve_normal();
  ASSERT_TRUE(pre.converged);
  const double f = pre.contacts[0].normal_force, a = pre.contacts[0].contact_radius;
  // shifts s = theta R / 2 of 0.05 a and 0.2 a of the material along the contact
  const double th1 = 2 * 0.05 * a / s.radius, th2 = 4 * th1;
  const Contact3dResult r1 = m.solve_rotation(th1).contacts[0];
  ASSERT_TRUE(m.result().converged);
  const Contact3dResult r2 = m.solve_rotation(th2).contacts[0];
  ASSERT_TRUE(m.result().converged);
  // k_r at the prestress load: the linearised gap g0 - theta y closes the overlap by a further
  // s^2 / R, a second-order rise of F_n by 0.75 (s/a)^2 (+2.8 % at 0.2 a) that the moment F_n s
  // carries along; M_r / theta_rel * F_n(0) / F_n(theta_rel) removes it.
  const double k1 = r1.rolling_moment / th1 * (f / r1.normal_force);
  const double k2 = r2.rolling_moment / th2 * (f / r2.normal_force);
  EXPECT_NEAR(r2.normal_force / f - 1, 0.75 * 0.2 * 0.2, 0.01);
  const double k_punch = hz.rolling_stiffness(s.overlap);
  const double k_fe_patch = 4.0 / 3.0 * hz.e_eff * a * a * a;
  std::printf(
      "F %.5g N, a %.5g m; k_r(0.05 a) %.5g, k_r(0.2 a) %.5g N m; (4/3)E* a_H^3 %.5g, "
      "(4/3)E* a_FE^3 %.5g, F R* %.5g; M_cur/M %.3g %.3g; force centre %.4g %.4g of "
      "theta R/2; cur %.3g; F change %.3g\n",
      f, a, k1, k2, k_punch, k_fe_patch, f * hz.r_eff,
      r1.rolling_moment_current / r1.rolling_moment, r2.rolling_moment_current / r2.rolling_moment,
      r1.force_centre_y / (0.5 * th1 * s.radius), r2.force_centre_y / (0.5 * th2 * s.radius),
      r2.force_centre_y_current / a, r2.normal_force / f - 1);
  std::printf("active y extent: pre [%.4g, %.4g] a, 0.05a [%.4g, %.4g] a, 0.2a [%.4g, %.4g] a\n",
              pre.contacts[0].active_y_min / a, pre.contacts[0].active_y_max / a,
              r1.active_y_min / a, r1.active_y_max / a, r2.active_y_min / a, r2.active_y_max / a);
  // k_r from the larger shift, 0.2 a: at h = a/3 the nodal pressure moves in node-sized steps, so
  // the smallest shift is the least smooth (its force centre is 1.033 of theta R / 2, against
  // 0.996 at 0.2 a).
  const double k_r = k2;
  // The FE normal force is -1.8 % and its a +2.2 % off Hertz at h = a/3 (docs/chain.md Sec. 8);
  // k_r follows F R*, measured 0.978 of the flat punch with the Hertz a (1.005 at h = a/6): 5 %.
  report_measured(
      "chain 3D rolling: k_r / ((4/3) E* a_Hertz^3) (2 beads, Q1, h = a/3, shift 0.2 a)",
      k_r / k_punch, 1, 0.05, "tilted flat punch (rocking footing); = F R* for Hertz");
  // the moment of the FE's own pressure carried by the shift: 0.996 measured (1.008 at h = a/6);
  // 3 % for the node steps of the force centre
  report_measured("chain 3D rolling: k_r / (F_FE R*)", k_r / (f * hz.r_eff), 1, 0.03,
                  "the Hertz pressure carried by the rolling shift");
  // linear up to 0.2 a: no elastic limit, the patch migrates (1.037 measured; 6 % for the node
  // steps of the small shift)
  report_measured("chain 3D rolling: k_r(0.05 a shift) / k_r(0.2 a shift)", k1 / k2, 1, 0.06,
                  "no elastic limit: the patch migrates");
  // in the deformed configuration the moment about the contact centre cancels: 0.0055 measured;
  // 3 % is the accuracy of the force centre at this resolution
  report_measured("chain 3D rolling: moment in the deformed configuration / reference moment",
                  r2.rolling_moment_current / r2.rolling_moment, 0, 0.03,
                  "exact kinematics: a sphere's rotation leaves its contact unchanged");
  EXPECT_NEAR(k_r / k_punch, 1, 0.05);
  EXPECT_NEAR(k_r / (f * hz.r_eff), 1, 0.03);
  EXPECT_NEAR(k1 / k2, 1, 0.06);
  EXPECT_LT(std::abs(r2.rolling_moment_current / r2.rolling_moment), 0.03);
  // the force centre moves with the material, s = theta R / 2 (measured 0.996)
  EXPECT_NEAR(r2.force_centre_y / (0.5 * th2 * s.radius), 1, 0.03);
  // the trailing-edge node (0.85 a) carries load over its tributary area out to ~1.07 a: still in
  // contact at 0.2 a; a new ring comes in at the leading edge
  EXPECT_GT(r2.active_y_max, pre.contacts[0].active_y_max);
}

} // namespace
} // namespace airgrain::chain
