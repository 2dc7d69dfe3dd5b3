// The tied operator of the 3D march (vms_chain/tied_operator.h) against the definition of a tied
// solution: x_b - x_a = v on every tie, the equations of the free rows hold, and on every tie the
// two rows' equations hold summed (the tie's force is internal: what row b gets, row a gives).
// The same solution as deal.II's AffineConstraints condensation of the assembled matrix.
#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>

#include "vms_chain/tied_operator.h"

namespace airgrain::chain {
namespace {

using namespace dealii;

// A = L L^T + n I on a full pattern: symmetric positive definite, of size n
struct Spd {
  SparsityPattern pattern;
  SparseMatrix<double> a;
  explicit Spd(unsigned n) {
    DynamicSparsityPattern dsp(n, n);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) dsp.add(i, j);
    pattern.copy_from(dsp);
    a.reinit(pattern);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    FullMatrix<double> l(n, n);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j <= i; ++j) l(i, j) = u(rng);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) {
        double v = i == j ? n : 0.0;
        for (unsigned k = 0; k < n; ++k) v += l(i, k) * l(j, k);
        a.set(i, j, v);
      }
  }
};

TEST(TiedOperator, SolvesTheTiedSystem) {
  const unsigned n = 12;
  const Spd m(n);
  const std::vector<DofTie> ties{{3, 1, 0.25}, {7, 2, -0.5}, {11, 1, 1.0}};
  Vector<double> f(n);
  for (unsigned i = 0; i < n; ++i) f(i) = std::sin(1.0 + i);
  const TiedOperator<SparseMatrix<double>> op(m.a, ties);
  Vector<double> rhs(n), x(n);
  op.condense_rhs(f, rhs);
  SolverControl control(200, 1e-13 * rhs.l2_norm());
  SolverCG<Vector<double>> cg(control);
  cg.solve(op, x, rhs, PreconditionIdentity());
  op.expand(x);
  for (const DofTie& t : ties) EXPECT_NEAR(x(t.slave) - x(t.master), t.value, 1e-14);
  Vector<double> r(n);
  m.a.vmult(r, x);
  r -= f;
  // free rows (neither master nor slave): 0, to the CG tolerance (relative 1e-13 of ~n |f|)
  for (const unsigned i : {0u, 4u, 5u, 6u, 8u, 9u, 10u}) EXPECT_NEAR(r(i), 0.0, 1e-10) << i;
  // master 1 with its slaves 3 and 11, master 2 with slave 7
  EXPECT_NEAR(r(1) + r(3) + r(11), 0.0, 1e-10);
  EXPECT_NEAR(r(2) + r(7), 0.0, 1e-10);
  EXPECT_GT(std::abs(r(3)), 1e-3); // the tie carries a force

  // the same as condensing the matrix with AffineConstraints and solving directly
  AffineConstraints<double> c;
  for (const DofTie& t : ties) {
    c.add_line(t.slave);
    c.add_entry(t.slave, t.master, 1.0);
    c.set_inhomogeneity(t.slave, t.value);
  }
  c.close();
  DynamicSparsityPattern dsp(n, n);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) dsp.add(i, j);
  SparsityPattern sp;
  sp.copy_from(dsp);
  SparseMatrix<double> ac(sp);
  Vector<double> fc(n);
  FullMatrix<double> full(n, n);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) full(i, j) = m.a(i, j);
  std::vector<types::global_dof_index> all(n);
  for (unsigned i = 0; i < n; ++i) all[i] = i;
  c.distribute_local_to_global(full, f, all, ac, fc, true);
  SparseDirectUMFPACK direct;
  direct.initialize(ac);
  Vector<double> xc(n);
  direct.vmult(xc, fc);
  c.distribute(xc);
  for (unsigned i = 0; i < n; ++i) EXPECT_NEAR(x(i), xc(i), 1e-11) << i;
}

TEST(TiedOperator, IsSymmetric) {
  const unsigned n = 9;
  const Spd m(n);
  const TiedOperator<SparseMatrix<double>> op(m.a, {{4, 0, 1.0}, {8, 5, 2.0}});
  Vector<double> x(n), y(n), ax(n), ay(n);
  for (unsigned i = 0; i < n; ++i) x(i) = std::cos(0.3 * i), y(i) = 1.0 / (1 + i);
  op.restrict(x);
  op.restrict(y);
  op.vmult(ax, x);
  op.vmult(ay, y);
  EXPECT_NEAR(y * ax, x * ay, 1e-12 * std::abs(y * ax)); // round-off
  EXPECT_GT(x * ax, 0.0);
}

TEST(TiedOperator, RefusesTiesItCannotFold) {
  const Spd m(5);
  using Op = TiedOperator<SparseMatrix<double>>;
  EXPECT_THROW(Op(m.a, {{1, 0, 0}, {1, 2, 0}}), std::invalid_argument); // a slave tied twice
  EXPECT_THROW(Op(m.a, {{1, 0, 0}, {2, 1, 0}}), std::invalid_argument); // a master is a slave
  EXPECT_THROW(Op(m.a, {{3, 3, 0}}), std::invalid_argument);
  EXPECT_THROW(Op(m.a, {{7, 0, 0}}), std::invalid_argument);
}

} // namespace
} // namespace airgrain::chain
