// The 3D chain on several MPI ranks (vms_chain/chain_3d.h, MPI): the distributed solves must give
// the contacts of the serial model. Run by ctest as `mpiexec -np 2 chain_3d_mpi_test`; every rank
// also solves the serial model (MPI_COMM_SELF) and compares. Figures: docs/chain.md §8.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/measured.h"
#include "vms_chain/chain_3d.h"
#include "vms_chain/chain_3d_dynamics.h"

using namespace airgrain::chain;

// Three beads (overlap 2e-4 sigma, h = a/2, mu 0.6), prestressed, then the air load of 2e4 Pa
// (10^3 x the paper's, so that the pairs near the contact edges slip and the friction path of the
// active set runs too), on all ranks of MPI_COMM_WORLD and on each rank alone.
TEST(Chain3dMpi, DistributedSolvesGiveTheSerialContacts) {
  const unsigned ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  // on one rank both models would be serial and the comparison empty
  ASSERT_GE(ranks, 2u) << "run under mpiexec -np 2 (ctest does)";
  Chain3dSettings s;
  s.n_beads = 3;
  s.overlap = 2e-4 * 2 * s.radius;
  s.cells_per_contact_radius = 2;
  s.friction = 0.6;
  s.air_pressure = 2e4;
  Chain3dModel parallel(s, MPI_COMM_WORLD), serial(s, MPI_COMM_SELF);
  const Chain3dResult pre_p = parallel.solve_normal(), pre_s = serial.solve_normal();
  const Chain3dResult air_p = parallel.solve_shift(0), air_s = serial.solve_shift(0);
  ASSERT_TRUE(pre_p.converged && pre_s.converged && air_p.converged && air_s.converged);
  EXPECT_EQ(pre_p.mpi_ranks, ranks);
  EXPECT_EQ(pre_s.mpi_ranks, 1u);
  // the partition must cut through a contact, so that its constraints couple two ranks' rows
  std::printf("contact pairs with their nodes on different ranks: %u of %u\n",
              pre_p.pairs_across_ranks, pre_p.n_pairs);
  EXPECT_GT(pre_p.pairs_across_ranks, 0u);
  std::printf("%u ranks: prestress %.2f s (serial %.2f s), air load %.2f s (serial %.2f s), %u "
              "dofs; CG iterations %u (serial %u)\n",
              ranks, pre_p.wall_seconds, pre_s.wall_seconds, air_p.wall_seconds, air_s.wall_seconds,
              pre_p.n_dofs, pre_p.cg_iterations, pre_s.cg_iterations);
  double worst = 0;
  for (const auto* pair : {&pre_p, &air_p}) {
    const Chain3dResult& p = *pair;
    const Chain3dResult& q = pair == &pre_p ? pre_s : air_s;
    ASSERT_EQ(p.contacts.size(), q.contacts.size());
    for (std::size_t k = 0; k < p.contacts.size(); ++k) {
      const Contact3dResult &a = p.contacts[k], &b = q.contacts[k];
      std::printf("contact %zu: F %.10e / %.10e N, T %.6e / %.6e N, a %.6e / %.6e m, active %u / "
                  "%u, slip %u / %u\n",
                  k, a.normal_force, b.normal_force, a.tangential_force, b.tangential_force,
                  a.contact_radius, b.contact_radius, a.n_active, b.n_active, a.n_slip, b.n_slip);
      // the same active set, and forces equal to the CG tolerance (1e-10 of |b|; the AMG
      // hierarchies of the partitioned and the serial matrix differ, so the iterates do)
      EXPECT_EQ(a.n_active, b.n_active);
      EXPECT_EQ(a.n_stick, b.n_stick);
      EXPECT_EQ(a.n_slip, b.n_slip);
      worst = std::max({worst, std::abs(a.normal_force / b.normal_force - 1),
                        std::abs(a.contact_radius / b.contact_radius - 1),
                        std::abs(a.peak_pressure / b.peak_pressure - 1),
                        std::abs(a.tangential_force - b.tangential_force) / b.normal_force});
    }
  }
  // one line for the validation table (every rank checks)
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    airgrain::testing::report_measured("chain 3D: MPI against serial, worst relative difference",
                                       worst, 0, 1e-6, "the same discrete problem (CG tolerance)");
  EXPECT_LT(worst, 1e-6);
  // the air load makes pairs slip, so the friction path of the active set ran in parallel
  unsigned slipping = 0;
  for (const Contact3dResult& c : air_p.contacts) slipping += c.n_slip;
  EXPECT_GT(slipping, 0u);
}

namespace {

// The case file's march (active set, finite rotations) on five beads at h = a/1.5
Chain3dSettings five_beads(double pressure_difference) {
  Chain3dSettings s;
  s.n_beads = 5;
  s.overlap = 2e-4 * 2 * s.radius;
  s.cells_per_contact_radius = 1;
  s.candidate_radius = 4;
  s.air_pressure = pressure_difference;
  return s;
}
Chain3dMarchSettings active_set_march(double dt, double end_time) {
  Chain3dMarchSettings ms;
  ms.contacts = MarchContacts::active_set;
  ms.kinematics = ContactKinematics::finite_rotations;
  ms.time_step = dt;
  ms.end_time = end_time;
  ms.output_interval = dt;
  return ms;
}
// the largest difference of the bead centres' displacements over the whole history, relative to
// the largest displacement of the serial march
double history_difference(const Chain3dMarchResult& p, const Chain3dMarchResult& q) {
  EXPECT_EQ(p.centre_displacement.size(), q.centre_displacement.size());
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < std::min(p.centre_displacement.size(), q.centre_displacement.size());
       ++i)
    for (std::size_t k = 0; k < q.centre_displacement[i].size(); ++k)
      for (unsigned c = 0; c < 2; ++c) {
        diff = std::max(diff,
                        std::abs(p.centre_displacement[i][k][c] - q.centre_displacement[i][k][c]));
        scale = std::max(scale, std::abs(q.centre_displacement[i][k][c]));
      }
  return diff / scale;
}

} // namespace

// The lifetime march on all ranks (the matrices and the AMG distributed, the vectors replicated)
// against the serial march on each rank: Delta p = 32 kPa, 1600 x the paper's, dt 1 us, so that
// contacts open, slip and roll through ~20 steps to the breach (the hard case of
// chain_3d_hard_cases_test, t_chain 19.3 us).
TEST(Chain3dMpi, MarchOnAllRanksGivesTheSerialMarch) {
  ASSERT_GE(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u);
  const Chain3dSettings s = five_beads(32e3);
  Chain3dModel parallel(s, MPI_COMM_WORLD), serial(s, MPI_COMM_SELF);
  ASSERT_TRUE(parallel.solve_normal().converged && serial.solve_normal().converged);
  const Chain3dMarchSettings ms = active_set_march(1e-6, 2e-4);
  const Chain3dMarchResult p = parallel.march(ms), q = serial.march(ms);
  std::printf("march: t_chain %.10e / %.10e s, steps %u / %u, active-set iterations %lu / %lu, "
              "cut %u / %u, CG iterations %lu / %lu, %.2f / %.2f s\n",
              p.chain_lifetime, q.chain_lifetime, p.steps, q.steps, p.contact_iterations,
              q.contact_iterations, p.cut_steps, q.cut_steps, p.cg_iterations, q.cg_iterations,
              p.wall_seconds, q.wall_seconds);
  ASSERT_TRUE(p.breached && q.breached);
  ASSERT_FALSE(p.diverged || q.diverged || p.linear_solver_failed || q.linear_solver_failed);
  // the same steps and active-set decisions; the states differ by the CG tolerance (1e-10 of
  // |b|) only, since the AMG of the partitioned matrix is not the serial one
  EXPECT_EQ(p.steps, q.steps);
  EXPECT_EQ(p.contact_iterations, q.contact_iterations);
  EXPECT_EQ(p.cut_steps, q.cut_steps);
  EXPECT_EQ(p.active_pairs, q.active_pairs);
  EXPECT_EQ(p.slip_pairs, q.slip_pairs);
  const double dt_rel = std::abs(p.chain_lifetime / q.chain_lifetime - 1);
  const double hist = history_difference(p, q);
  std::printf("t_chain relative difference %.3e, history %.3e\n", dt_rel, hist);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    airgrain::testing::report_measured("chain 3D march: MPI against serial, t_chain relative "
                                       "difference",
                                       dt_rel, 0, 1e-6, "the same discrete march (CG tolerance)");
  EXPECT_LT(dt_rel, 1e-6);
  EXPECT_LT(hist, 1e-6);
}

// A stop request (a signal) that only one rank sees stops every rank at the same step, with a
// checkpoint on each, and the march resumed from it on all ranks ends where the march that did
// not stop ends. Without the agreement the ranks would stop in different steps and the others
// wait forever in the next product.
TEST(Chain3dMpi, StopSeenByOneRankStopsAllRanksAtTheSameStep) {
  const unsigned rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  const Chain3dSettings s = five_beads(20);
  Chain3dModel chain(s, MPI_COMM_WORLD);
  ASSERT_TRUE(chain.solve_normal().converged);
  Chain3dMarchSettings ms = active_set_march(5e-6, 4e-5);
  const Chain3dMarchResult whole = chain.march(ms);
  Chain3dMarchState saved;
  unsigned polls = 0;
  ms.checkpoint = [&](const Chain3dMarchState& st) { saved = st; };
  ms.stop_requested = [&] { return rank == 1 && ++polls >= 3; };
  const Chain3dMarchResult stopped = chain.march(ms);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.steps, 3u);
  EXPECT_EQ(saved.step, 3u);
  // every rank stopped at the same step
  EXPECT_EQ(dealii::Utilities::MPI::max(saved.step, MPI_COMM_WORLD),
            dealii::Utilities::MPI::min(saved.step, MPI_COMM_WORLD));
  ms.stop_requested = nullptr;
  ms.checkpoint = nullptr;
  ms.resume = &saved;
  const Chain3dMarchResult resumed = chain.march(ms);
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.steps, whole.steps);
  // resumed, the AMG is built for the state's tie set (chain_3d_dynamics.h): the same solution
  // to the CG tolerance
  EXPECT_LT(history_difference(resumed, whole), 1e-6);
}
