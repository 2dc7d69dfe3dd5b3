// The cutback of the 3D chain's lifetime march (Chain3dMarchSettings::max_step_cuts,
// docs/chain.md Sec. 8f), label slow (about 5 minutes): five beads at h = a/1.5, 20 Pa, contacts
// by active set with finite rotations, dt = 80 us = t_chain / 4. Without the cutback the third
// step runs away (chain_3d_hard_cases_test). With 3 cuts the steps whose contacts do not settle
// are done again in halves (down to 10 us), the march stays bounded and breaks within 10 % of
// the march at dt = 5 us (measured -4.3 %, the same as dt = 40 us without cuts: -3.9 %).
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "vms_chain/chain_3d.h"

namespace airgrain::chain {
namespace {

using airgrain::testing::report_measured;

TEST(Chain3dStepCuts, TheCutbackCarriesAQuarterOfTChainThroughTheBreach) {
  Chain3dSettings s;
  s.n_beads = 5;
  s.overlap = 2e-4 * 2 * s.radius;
  s.cells_per_contact_radius = 1;
  s.candidate_radius = 4;
  s.air_pressure = 20;
  Chain3dModel m(s);
  ASSERT_TRUE(m.solve_normal().converged);
  Chain3dMarchSettings ms;
  ms.contacts = MarchContacts::active_set;
  ms.kinematics = ContactKinematics::finite_rotations;
  ms.end_time = 2e-3;
  ms.max_contact_iterations = 100;
  ms.time_step = ms.output_interval = 5e-6;
  const Chain3dMarchResult fine = m.march(ms);
  ASSERT_TRUE(fine.breached);
  ms.time_step = ms.output_interval = 80e-6;
  ms.max_step_cuts = 3;
  const Chain3dMarchResult cut = m.march(ms);
  std::printf("dt = 5 us: t_chain %.4e s, %u steps cut; dt = 80 us, 3 cuts: breached %d, t_chain "
              "%.4e s, %u steps, %u cut (smallest %.2e s), %lu active-set iterations, diverged "
              "%d, largest F/F0 %.4f, %.1f s\n",
              fine.chain_lifetime, fine.cut_steps, int(cut.breached), cut.chain_lifetime,
              cut.steps, cut.cut_steps, cut.smallest_time_step, cut.contact_iterations,
              int(cut.diverged), cut.max_normal_force_over_prestress, cut.wall_seconds);
  EXPECT_FALSE(cut.linear_solver_failed);
  EXPECT_FALSE(cut.diverged);
  EXPECT_GE(cut.cut_steps, 1u);
  EXPECT_EQ(cut.unconverged_steps, 0u);
  EXPECT_LT(cut.max_normal_force_over_prestress, 1.01);
  EXPECT_LT(cut.max_tension_fraction, 1e-8);
  ASSERT_TRUE(cut.breached);
  // 10 %: the breach interpolated in a step of t_chain / 4 and gamma = 0.6's O(dt) damping
  report_measured("chain 3D march, dt = t_chain / 4 with 3 cuts: t_chain / dt = 5 us's - 1",
                  cut.chain_lifetime / fine.chain_lifetime - 1, 0, 0.1, "dt = 5 us");
  EXPECT_NEAR(cut.chain_lifetime / fine.chain_lifetime, 1.0, 0.1);
}

} // namespace
} // namespace airgrain::chain
