// The 3D lifetime march's checkpoints (vms_chain/march_checkpoint.h, chain_3d_dynamics.h): a march
// stopped after 30 steps, written to HDF5, read back and resumed equals the march that did not
// stop. The figures are the same, and every output row after the checkpoint is too:
// - frozen contacts: the resumed march solves the same systems with the same AMG from the same
//   first guess, so it agrees to round-off;
// - active set: the AMG is rebuilt for the checkpoint's tie set, so CG stops at other iterates
//   within its relative tolerance 1e-10. The breach, 40 steps after the checkpoint, moves by
//   less than 1e-8 of t_chain, and the pairs in contact are the same at every output.
// A checkpoint is refused by another march (time step) or another chain.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "vms_chain/chain_3d.h"
#include "vms_chain/march_checkpoint.h"

namespace airgrain::chain {
namespace {

namespace fs = std::filesystem;

Chain3dSettings beads(unsigned n) {
  Chain3dSettings s;
  s.n_beads = n;
  s.overlap = 2e-4 * 2 * s.radius; // the paper's overlap
  s.cells_per_contact_radius = 1;  // h = a/1.5, the coarse mesh of chain_3d_dynamics_test
  s.air_pressure = 20;
  return s;
}

// the largest |a - b| over a series of rows, against the largest |a|
template <class Row>
double relative_difference(const std::vector<Row>& a, const std::vector<Row>& b) {
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t k = 0; k < a[i].size(); ++k) {
      diff = std::max(diff, std::abs(double(a[i][k]) - double(b[i][k])));
      scale = std::max(scale, std::abs(double(a[i][k])));
    }
  return scale > 0 ? diff / scale : diff;
}

void expect_resumed_equals_whole(Chain3dModel& m, const Chain3dMarchSettings& ms, double tol,
                                 const fs::path& file) {
  const Chain3dMarchResult whole = m.march(ms);
  ASSERT_FALSE(whole.linear_solver_failed);
  Chain3dMarchSettings first = ms;
  unsigned at = 0;
  first.progress = [&](unsigned step, double) { at = step; };
  first.stop_requested = [&] { return at == 30; };
  first.checkpoint = [&](const Chain3dMarchState& st) {
    write_march_checkpoint(file.string(), st);
  };
  first.checkpoint_every = 7; // written at 7, 14, 21, 28 and at the stop, 30
  const Chain3dMarchResult stopped = m.march(first);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.steps, 30u);
  const Chain3dMarchState st = read_march_checkpoint(file.string());
  ASSERT_EQ(st.step, 30u);
  ASSERT_EQ(st.so_far.time.size(), stopped.time.size());

  Chain3dMarchSettings rest = ms;
  rest.resume = &st;
  std::size_t new_outputs = 0;
  rest.output = [&](const Chain3dMarchResult&) { ++new_outputs; };
  const Chain3dMarchResult resumed = m.march(rest);
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.resumed_from, 30u);
  EXPECT_EQ(resumed.steps, whole.steps);
  ASSERT_EQ(resumed.time.size(), whole.time.size());
  EXPECT_EQ(new_outputs, whole.time.size() - st.so_far.time.size());
  for (std::size_t i = 0; i < whole.time.size(); ++i)
    EXPECT_DOUBLE_EQ(resumed.time[i], whole.time[i]);
  std::vector<std::vector<double>> ca, cb;
  for (std::size_t i = 0; i < whole.time.size(); ++i) {
    ca.emplace_back();
    cb.emplace_back();
    for (const auto& c : whole.centre_displacement[i])
      ca.back().insert(ca.back().end(), {c[0], c[1]});
    for (const auto& c : resumed.centre_displacement[i])
      cb.back().insert(cb.back().end(), {c[0], c[1]});
  }
  const double d_centres = relative_difference(ca, cb);
  std::printf("largest difference of the centre displacements: %.2e of the largest\n", d_centres);
  EXPECT_LT(d_centres, tol);
  EXPECT_LT(relative_difference(whole.centre_rotation, resumed.centre_rotation), tol);
  EXPECT_LT(relative_difference(whole.normal_force, resumed.normal_force), tol);
  EXPECT_LT(relative_difference(whole.tangential_force, resumed.tangential_force), tol);
  EXPECT_EQ(whole.active_pairs, resumed.active_pairs);
  EXPECT_EQ(whole.slip_pairs, resumed.slip_pairs);
  EXPECT_EQ(whole.breached, resumed.breached);
  EXPECT_EQ(whole.breach_contact, resumed.breach_contact);
  EXPECT_NEAR(resumed.chain_lifetime, whole.chain_lifetime, tol * std::abs(whole.chain_lifetime));
  EXPECT_NEAR(resumed.growth_rate, whole.growth_rate, 1e3 * tol * std::abs(whole.growth_rate));
  EXPECT_NEAR(resumed.max_friction_ratio, whole.max_friction_ratio,
              tol * whole.max_friction_ratio + 1e-12);
  EXPECT_EQ(whole.yield_time, resumed.yield_time);
  EXPECT_EQ(whole.separation_time, resumed.separation_time);
  EXPECT_GE(resumed.wall_seconds, stopped.wall_seconds);
  std::printf("%s: t_chain %.9e s whole, %.9e s resumed; %lu and %lu CG iterations\n",
              ms.contacts == MarchContacts::frozen ? "frozen" : "active set", whole.chain_lifetime,
              resumed.chain_lifetime, whole.cg_iterations, resumed.cg_iterations);
}

TEST(MarchCheckpoint, AResumedMarchIsTheMarchThatDidNotStop) {
  const fs::path file = fs::temp_directory_path() /
                        ("airgrain_march_checkpoint_" + std::to_string(::getpid()) + ".h5");
  Chain3dModel m(beads(7));
  ASSERT_TRUE(m.solve_normal().converged);
  Chain3dMarchSettings ms;
  ms.time_step = 5e-6;
  ms.output_interval = 1e-5;

  ms.contacts = MarchContacts::frozen;
  ms.end_time = 2.5e-4; // 50 steps, no breach
  // the same systems, AMG and first guesses: round-off
  expect_resumed_equals_whole(m, ms, 1e-12, file);

  ms.contacts = MarchContacts::active_set;
  ms.end_time = 3.6e-4; // the breach at 0.35 ms (docs/chain.md Sec. 8c), after the checkpoint
  // CG's relative tolerance 1e-10 on every solve with a rebuilt AMG: the centres differ by
  // 2.9e-10 of the largest (measured), 1e-8 leaves room for the growth of a difference with the
  // buckling mode (e^(lambda t) ~ 70 from the checkpoint to the breach)
  expect_resumed_equals_whole(m, ms, 1e-8, file);

  // refused: another time step (the state is a Newmark state of dt), another chain
  const Chain3dMarchState st = read_march_checkpoint(file.string());
  Chain3dMarchSettings other = ms;
  other.resume = &st;
  other.time_step = 2e-6;
  EXPECT_THROW(m.march(other), std::invalid_argument);
  Chain3dModel m2(beads(5));
  ASSERT_TRUE(m2.solve_normal().converged);
  other.time_step = ms.time_step;
  EXPECT_THROW(m2.march(other), std::invalid_argument);
  EXPECT_THROW(read_march_checkpoint((file.string() + ".missing")), std::exception);
  fs::remove(file);
}

} // namespace
} // namespace airgrain::chain
