// The 3D chain on several MPI ranks (vms_chain/chain_3d.h, MPI): the distributed solves must give
// the contacts of the serial model. Run by ctest as `mpiexec -np 2 chain_3d_mpi_test`; every rank
// also solves the serial model (MPI_COMM_SELF) and compares. Figures: docs/chain.md §8.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/measured.h"
#include "vms_chain/chain_3d.h"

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
