// The CG of the lifetime march's static response (vms_chain/curvature_cg.h): on a symmetric
// positive definite matrix it is CG (the solution to the tolerance, within n iterations in exact
// arithmetic); on an indefinite one it stops at a direction p with p . A p <= 0, which proves the
// matrix not positive definite; and it finds such a direction where the old test (CG converged and
// b . x > 0) would have called the matrix positive definite.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/vector.h>

#include "vms_chain/curvature_cg.h"

namespace airgrain::chain {
namespace {

using namespace dealii;
using Outcome = CurvatureCgResult::Outcome;

// A = Q diag(eigenvalues) Q^T with a random orthogonal Q (Gram-Schmidt of random columns)
FullMatrix<double> symmetric_with_eigenvalues(const std::vector<double>& eigenvalues) {
  const unsigned n = eigenvalues.size();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  FullMatrix<double> q(n, n);
  for (unsigned j = 0; j < n; ++j) {
    for (unsigned i = 0; i < n; ++i) q(i, j) = u(rng);
    for (unsigned k = 0; k < j; ++k) {
      double dot = 0;
      for (unsigned i = 0; i < n; ++i) dot += q(i, j) * q(i, k);
      for (unsigned i = 0; i < n; ++i) q(i, j) -= dot * q(i, k);
    }
    double norm = 0;
    for (unsigned i = 0; i < n; ++i) norm += q(i, j) * q(i, j);
    for (unsigned i = 0; i < n; ++i) q(i, j) /= std::sqrt(norm);
  }
  FullMatrix<double> a(n, n);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j)
      for (unsigned k = 0; k < n; ++k) a(i, j) += q(i, k) * eigenvalues[k] * q(j, k);
  return a;
}

Vector<double> load(unsigned n) {
  Vector<double> b(n);
  for (unsigned i = 0; i < n; ++i) b(i) = std::cos(0.3 + i);
  return b;
}

// A x = b for the matrix of the given spectrum and b = load(n), unpreconditioned, to 1e-12
struct Solved {
  FullMatrix<double> a;
  Vector<double> b, x;
  CurvatureCgResult r;
};
Solved solve_with_spectrum(const std::vector<double>& eigenvalues) {
  Solved s{symmetric_with_eigenvalues(eigenvalues), load(eigenvalues.size()), {}, {}};
  s.r = solve_cg_or_find_negative_curvature(s.a, s.x, s.b, PreconditionIdentity(), 100, 1e-12);
  return s;
}

TEST(CurvatureCg, SolvesAPositiveDefiniteSystem) {
  std::vector<double> ev;
  for (unsigned k = 0; k < 20; ++k) ev.push_back(1.0 + 9.0 * k / 19); // condition number 10
  const Solved s = solve_with_spectrum(ev);
  ASSERT_EQ(s.r.outcome, Outcome::converged);
  EXPECT_LE(s.r.iterations, 20u); // n in exact arithmetic; 20 well-separated eigenvalues
  Vector<double> res(20);
  s.a.vmult(res, s.x);
  res -= s.b;
  EXPECT_LT(res.l2_norm(), 1e-12); // the tolerance asked for, on the true residual
}

TEST(CurvatureCg, StopsAtNegativeCurvatureOfAnIndefiniteSystem) {
  std::vector<double> ev;
  for (unsigned k = 0; k < 20; ++k) ev.push_back(1.0 + k);
  ev[7] = -0.5; // one negative eigenvalue among 19 positive ones
  const Solved s = solve_with_spectrum(ev);
  const CurvatureCgResult& r = s.r;
  ASSERT_EQ(r.outcome, Outcome::negative_curvature);
  ASSERT_EQ(r.direction.size(), 20u);
  Vector<double> ad(20);
  s.a.vmult(ad, r.direction);
  const double rayleigh = (r.direction * ad) / (r.direction * r.direction);
  EXPECT_LE(rayleigh, 0.0);
  // the Rayleigh quotient lies in [lambda_min, lambda_max]: a bound on the negative eigenvalue
  EXPECT_GE(rayleigh, -0.5 * (1 + 1e-12));
}

// A = diag(1, -10) and b = (1, 0.1): the first CG direction b has b . A b = 0.9 > 0, CG converges
// in 2 steps to x = (1, -0.01) with b . x = 0.999 > 0, which the old test took for positive
// definite. The two directions are A-conjugate, so by Sylvester's law of inertia one of them has
// negative curvature: the second, where this CG stops.
TEST(CurvatureCg, CatchesAnIndefiniteMatrixThatTheLoadsWorkMisses) {
  FullMatrix<double> a(2, 2);
  a(0, 0) = 1;
  a(1, 1) = -10;
  Vector<double> b(2);
  b(0) = 1;
  b(1) = 0.1;
  Vector<double> x;
  const CurvatureCgResult r =
      solve_cg_or_find_negative_curvature(a, x, b, PreconditionIdentity(), 10, 1e-14);
  EXPECT_EQ(r.outcome, Outcome::negative_curvature);
  EXPECT_EQ(r.iterations, 2u);
  // the old test on the exact solution: converged, and the load's work positive
  EXPECT_GT(b(0) * b(0) / 1.0 + b(1) * b(1) / -10.0, 0.0);
}

TEST(CurvatureCg, ReportsNoConvergenceAtTheIterationLimit) {
  std::vector<double> ev;
  for (unsigned k = 0; k < 50; ++k) ev.push_back(std::pow(10.0, 6.0 * k / 49)); // condition 1e6
  const FullMatrix<double> a = symmetric_with_eigenvalues(ev);
  Vector<double> x;
  const CurvatureCgResult r =
      solve_cg_or_find_negative_curvature(a, x, load(50), PreconditionIdentity(), 3, 1e-14);
  EXPECT_EQ(r.outcome, Outcome::no_convergence);
  EXPECT_EQ(r.iterations, 3u);
}

} // namespace
} // namespace airgrain::chain
