// Hard cases of the 3D chain's lifetime march (vms_chain/chain_3d_dynamics.h, docs/chain.md
// Sec. 8f): a pressure difference 400 and 1600 times the paper's, an overlap of 1 % of the
// paper's, and time steps of an eighth and a quarter of t_chain (the cutback of the latter:
// chain_3d_step_cuts_test.cc). Five beads (three free between
// the clamped end beads), h = a/1.5, contacts by active set with finite rotations (the case
// file's march). Each run must stay bounded (no contact beyond its prestress force, no tension,
// every step settled) and break where the references say: the same chain of rigid beads with
// free rotation in granular/ (the fine-against-coarse check of Sec. 8b), the inertial limit
// t_chain ~ dp^(-1/2), and the march at the case file's dt = 5 us.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "tests/vms_chain/rigid_beads.h"
#include "vms_chain/chain_3d.h"
#include "vms_chain/chain_dynamics.h"
#include "vms_chain/hertz.h"

namespace airgrain::chain {
namespace {

using airgrain::testing::report_measured;

Chain3dSettings five_beads(double pressure_difference) {
  Chain3dSettings s;
  s.n_beads = 5;
  s.overlap = 2e-4 * 2 * s.radius; // the paper's overlap
  s.cells_per_contact_radius = 1;  // h = a/1.5
  s.candidate_radius = 4;          // as the case file: the rolling patches move up to 3.6 a
  s.air_pressure = pressure_difference;
  return s;
}

Chain3dMarchSettings finite_rotations(double dt) {
  Chain3dMarchSettings ms;
  ms.contacts = MarchContacts::active_set;
  ms.kinematics = ContactKinematics::finite_rotations;
  ms.time_step = dt;
  ms.end_time = 2e-3;
  ms.output_interval = dt;
  ms.max_contact_iterations = 100;
  return ms;
}

// t_chain of the same chain of rigid beads with free rotation (granular/ DEM), the contact
// modulus scaled to the FE chain's prestress force f_fe
double rigid_bead_lifetime(const Chain3dSettings& s, double f_fe) {
  const ChainDynamicsResult r = run_chain_dynamics(rigid_beads_of(s, f_fe, 2e-3));
  EXPECT_TRUE(r.breached);
  return r.chain_lifetime;
}

void print(const char* what, const Chain3dMarchResult& r) {
  std::printf("%s: breached %d, t_chain %.4e s, %u steps, %.2f active-set iterations per step, "
              "%u unsettled, %u cut (smallest %.2e s), diverged %d, largest F/F0 %.4f, tension "
              "%.1e, largest |dg|/delta0 %.2f, %.1f s\n",
              what, int(r.breached), r.chain_lifetime, r.steps,
              double(r.contact_iterations) / std::max(1u, r.steps), r.unconverged_steps,
              r.cut_steps, r.smallest_time_step, int(r.diverged), r.max_normal_force_over_prestress,
              r.max_tension_fraction, r.max_gap_correction_over_overlap, r.wall_seconds);
}

// bounded: no solver failure, no runaway, no contact above its prestress force (1e-2: the
// measured 1.000-1.001 of Sec. 8e), no tension beyond the CG tolerance
void expect_bounded(const Chain3dMarchResult& r) {
  EXPECT_FALSE(r.linear_solver_failed);
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.unconverged_steps, 0u);
  EXPECT_LT(r.max_normal_force_over_prestress, 1.01);
  EXPECT_LT(r.max_tension_fraction, 1e-8);
}

// Delta p = 8 and 32 kPa (400 and 1600 times the paper's 20 Pa), dt = 1 us (t_chain / 20 and
// / 38). Where the load dominates the contacts' elastic and geometric forces, the beads move as
// the rigid mechanism under the load alone: the breach displacement is fixed by the geometry
// (sigma, delta) and the time to reach it is inertial, t_chain ~ (m / F)^(1/2) ~ dp^(-1/2).
// Measured: local exponent -0.463 between 2 and 8 kPa, -0.484 between 8 and 32 kPa (the rest
// falls about as 1/dp); t_chain / rigid beads' - 1 = -2.8 % and -1.5 %.
TEST(Chain3dHardCases, LargePressureDifferenceApproachesTheInertialLimit) {
  double t_chain[2] = {0, 0};
  int i = 0;
  for (const double dp : {8e3, 32e3}) {
    const Chain3dSettings s = five_beads(dp);
    Chain3dModel m(s);
    const Chain3dResult& pre = m.solve_normal();
    ASSERT_TRUE(pre.converged);
    const double rigid = rigid_bead_lifetime(s, pre.contacts[1].normal_force);
    const Chain3dMarchResult r = m.march(finite_rotations(1e-6));
    char what[64];
    std::snprintf(what, sizeof what, "dp = %.0f Pa (rigid beads: %.4e s)", dp, rigid);
    print(what, r);
    expect_bounded(r);
    ASSERT_TRUE(r.breached);
    // 5 %: the FE chain's elastic compliance against the rigid beads' (the 20 Pa chain is
    // within 1.3 % at this mesh); measured -2.8 % and -1.5 %
    report_measured(dp < 1e4 ? "chain 3D march, 8 kPa: t_chain / rigid beads' - 1"
                             : "chain 3D march, 32 kPa: t_chain / rigid beads' - 1",
                    r.chain_lifetime / rigid - 1, 0, 0.05, "granular/ DEM, same chain");
    EXPECT_NEAR(r.chain_lifetime / rigid, 1.0, 0.05);
    t_chain[i++] = r.chain_lifetime;
  }
  // 0.03: the elastic and geometric forces left at 8-32 kPa (0.037 from -1/2 at 2-8 kPa,
  // 0.016 at 8-32 kPa)
  const double exponent = std::log(t_chain[1] / t_chain[0]) / std::log(4.0);
  report_measured("chain 3D march, 8-32 kPa: d ln t_chain / d ln dp", exponent, -0.5, 0.03,
                  "inertial limit");
  EXPECT_NEAR(exponent, -0.5, 0.03);
}

// An overlap of 2e-6 sigma, 1 % of the paper's: a 10 times smaller patch (a = 0.24 um, the mesh
// refined to it) and a prestress force 1000 times smaller, at 20 Pa. The contact radius against
// Hertz within 5 % (h = a/1.5; measured +3.8 %, +1.9 % at the paper's overlap), and the march
// stays bounded and breaks with the rigid beads of the same prestress force within 5 %
// (measured -2.3 %).
TEST(Chain3dHardCases, TinyOverlapStaysBoundedAndBreaksWithTheRigidBeads) {
  Chain3dSettings s = five_beads(20);
  s.overlap = 2e-6 * 2 * s.radius;
  Chain3dModel m(s);
  const Chain3dResult& pre = m.solve_normal();
  ASSERT_TRUE(pre.converged);
  const auto hertz = HertzContactPair::equal_spheres(s.radius, s.youngs_modulus, s.poisson_ratio);
  const double a_err = pre.contacts[1].contact_radius / hertz.contact_radius(s.overlap) - 1;
  std::printf("overlap 2e-6 sigma: F %.4e N (Hertz %.4e), a %.4e m (Hertz %.4e)\n",
              pre.contacts[1].normal_force, hertz.force(s.overlap), pre.contacts[1].contact_radius,
              hertz.contact_radius(s.overlap));
  report_measured("chain 3D, overlap 2e-6 sigma: contact radius / Hertz - 1 (h = a/1.5)", a_err, 0,
                  0.05, "Hertz");
  EXPECT_NEAR(a_err, 0.0, 0.05);
  const double rigid = rigid_bead_lifetime(s, pre.contacts[1].normal_force);
  const Chain3dMarchResult r = m.march(finite_rotations(5e-6));
  print("overlap 2e-6 sigma", r);
  expect_bounded(r);
  ASSERT_TRUE(r.breached);
  report_measured("chain 3D march, overlap 2e-6 sigma: t_chain / rigid beads' - 1",
                  r.chain_lifetime / rigid - 1, 0, 0.05, "granular/ DEM, same chain");
  EXPECT_NEAR(r.chain_lifetime / rigid, 1.0, 0.05);
}

// The time step near its limit, at 20 Pa. Newmark (gamma = 0.6) is stable at any dt for the
// linear system; the limit is the contacts' fixed point (active set and finite rotations):
// - dt = 40 us, t_chain / 8.5: t_chain within 6 % of dt = 5 us (the breach interpolated in a
//   step of 0.12 t_chain, and gamma = 0.6's O(dt) damping; measured -3.9 %), no step cut;
// - dt = 80 us, t_chain / 4, without the cutback: the third step runs away (the rigid-motion
//   part of the gaps grows without bound in the fixed point; before the runaway check the march
//   went on with forces of 1e64 F0 and gave a t_chain of 0.16 ms, half the true one). The
//   runaway is caught: the march stops with `diverged` after two steps, and gives no t_chain.
//   With the cutback the same march breaks at the true t_chain (chain_3d_step_cuts_test, slow).
TEST(Chain3dHardCases, TimeStepNearTheLimitStaysBoundedOrStops) {
  const Chain3dSettings s = five_beads(20);
  Chain3dModel m(s);
  ASSERT_TRUE(m.solve_normal().converged);
  const Chain3dMarchResult fine = m.march(finite_rotations(5e-6));
  print("dt = 5 us", fine);
  expect_bounded(fine);
  ASSERT_TRUE(fine.breached);

  const Chain3dMarchResult large = m.march(finite_rotations(40e-6));
  print("dt = 40 us", large);
  expect_bounded(large);
  ASSERT_TRUE(large.breached);
  EXPECT_EQ(large.cut_steps, 0u);
  report_measured("chain 3D march, dt = t_chain / 8.5: t_chain / dt = 5 us's - 1",
                  large.chain_lifetime / fine.chain_lifetime - 1, 0, 0.06, "dt = 5 us");
  EXPECT_NEAR(large.chain_lifetime / fine.chain_lifetime, 1.0, 0.06);

  Chain3dMarchSettings ms = finite_rotations(80e-6);
  ms.max_step_cuts = 0;
  ms.max_contact_iterations = 40; // the runaway step does not settle in any number
  const Chain3dMarchResult uncut = m.march(ms);
  print("dt = 80 us, no cutback", uncut);
  EXPECT_FALSE(uncut.linear_solver_failed);
  EXPECT_TRUE(uncut.diverged);
  EXPECT_FALSE(uncut.breached);
  EXPECT_EQ(uncut.steps, 2u);
  EXPECT_LT(uncut.max_normal_force_over_prestress, 1.01); // the steps before the runaway
}

} // namespace
} // namespace airgrain::chain
