// The lowest eigenpairs of a symmetric pencil by LOBPCG (vms_chain/lowest_mode.h), against a
// dense generalized eigensolver (Eigen's, Cholesky of M and the symmetric QR algorithm): an
// indefinite A with a diagonal M, from a first guess that only has negative curvature (as the
// march's static response hands it over); the same with constrained entries projected out, which
// must give the eigenvalue of the pencil with those rows and columns removed; a block of four,
// which must give the four lowest; and a first guess that is a higher eigenvector, where a block
// of one stops at once at the wrong eigenvalue and a block of two finds the lowest.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/vector.h>

#include "vms_chain/lowest_mode.h"

namespace airgrain::chain {
namespace {

using namespace dealii;

struct Pencil {
  FullMatrix<double> a, m;
  Eigen::MatrixXd ea, em;
};

// A = Q diag(1, 2, ..., n) Q^T with one eigenvalue replaced by -3 (random orthogonal Q), and
// M = diag(1 + i / n): A's inertia is the pencil's (Sylvester), one negative eigenvalue
Pencil indefinite_pencil(unsigned n) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  Eigen::MatrixXd rnd(n, n);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) rnd(i, j) = g(rng);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(rnd).householderQ();
  Eigen::VectorXd ev(n);
  for (unsigned k = 0; k < n; ++k) ev(k) = 1.0 + k;
  ev(n / 2) = -3.0;
  Pencil p;
  p.ea = q * ev.asDiagonal() * q.transpose();
  p.em = Eigen::MatrixXd::Zero(n, n);
  for (unsigned i = 0; i < n; ++i) p.em(i, i) = 1.0 + double(i) / n;
  p.a.reinit(n, n);
  p.m.reinit(n, n);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      p.a(i, j) = p.ea(i, j);
      p.m(i, j) = p.em(i, j);
    }
  return p;
}

double dense_lowest(const Eigen::MatrixXd& a, const Eigen::MatrixXd& m) {
  return Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(a, m).eigenvalues()(0);
}

// a first guess with x . A x < 0 but far from the mode: the mode plus a large smooth error
Vector<double> rough_guess(const Pencil& p) {
  const unsigned n = p.a.m();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> s(p.ea, p.em);
  Vector<double> x(n);
  for (unsigned i = 0; i < n; ++i) x(i) = s.eigenvectors()(i, 0) + 0.3 * std::sin(0.7 * i);
  return x;
}

TEST(LowestMode, FindsTheNegativeEigenvalueOfAnIndefinitePencil) {
  const Pencil p = indefinite_pencil(40);
  const double reference = dense_lowest(p.ea, p.em);
  const LowestMode r = lowest_mode(
      p.a, p.m, PreconditionIdentity(), [](Vector<double>&) {}, rough_guess(p), 200, 1e-10);
  ASSERT_TRUE(r.converged);
  // the eigenvalue's error is of the order of the residual's square (1e-20 relative): the
  // rounding of the dense reference, about 1e-13 of the spectrum's width, is the tolerance
  EXPECT_NEAR(r.eigenvalue, reference, 1e-11 * 40);
  EXPECT_NEAR(reference, -3.0 / (1.0 + 0.5), 1.0); // the negative one, scaled by M's diagonal
  Vector<double> mx(40);
  p.m.vmult(mx, r.mode);
  EXPECT_NEAR(r.mode * mx, 1.0, 1e-12); // M-normalized
}

TEST(LowestMode, ProjectedEntriesGiveThePencilWithoutThem) {
  const unsigned n = 40;
  const Pencil p = indefinite_pencil(n);
  const std::vector<unsigned> fixed{0, 7, 19, 20};
  const auto project = [&](Vector<double>& v) {
    for (unsigned i : fixed) v(i) = 0;
  };
  // the condensed matrices keep a constrained row and column decoupled, with a diagonal
  Pencil c = p;
  for (unsigned i : fixed)
    for (unsigned j = 0; j < n; ++j) {
      c.a(i, j) = c.a(j, i) = i == j ? 1.0 : 0.0;
      c.m(i, j) = c.m(j, i) = i == j ? 1.0 : 0.0;
    }
  std::vector<unsigned> free;
  for (unsigned i = 0; i < n; ++i)
    if (std::find(fixed.begin(), fixed.end(), i) == fixed.end()) free.push_back(i);
  Eigen::MatrixXd ra(free.size(), free.size()), rm(free.size(), free.size());
  for (std::size_t i = 0; i < free.size(); ++i)
    for (std::size_t j = 0; j < free.size(); ++j) {
      ra(i, j) = p.ea(free[i], free[j]);
      rm(i, j) = p.em(free[i], free[j]);
    }
  const double reference = dense_lowest(ra, rm);
  const LowestMode r =
      lowest_mode(c.a, c.m, PreconditionIdentity(), project, rough_guess(p), 200, 1e-10);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.eigenvalue, reference, 1e-11 * n);
  for (unsigned i : fixed) EXPECT_EQ(r.mode(i), 0.0);
}

Eigen::VectorXd dense_eigenvalues(const Eigen::MatrixXd& a, const Eigen::MatrixXd& m) {
  return Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(a, m).eigenvalues();
}

// guesses with entries from a fixed-seed generator (what the march hands over beside CG's
// direction)
std::vector<Vector<double>> random_guesses(unsigned n, unsigned k) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vector<double>> x(k, Vector<double>(n));
  for (auto& v : x)
    for (unsigned i = 0; i < n; ++i) v(i) = u(rng);
  return x;
}

TEST(LowestModes, ABlockOfFourGivesTheFourLowestEigenpairs) {
  const unsigned n = 40;
  const Pencil p = indefinite_pencil(n);
  const Eigen::VectorXd reference = dense_eigenvalues(p.ea, p.em);
  const LowestModes r = lowest_modes(
      p.a, p.m, PreconditionIdentity(), [](Vector<double>&) {}, random_guesses(n, 4), 300, 1e-10);
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(r.modes.size(), 4u);
  for (unsigned j = 0; j < 4; ++j) {
    EXPECT_TRUE(r.mode_converged[j]);
    // as for one mode: the dense reference's rounding, 1e-13 of the spectrum's width
    EXPECT_NEAR(r.eigenvalues[j], reference(j), 1e-11 * n) << "mode " << j;
  }
  // two of them wanted, the other two guarding: the same two come back
  const LowestModes two = lowest_modes(
      p.a, p.m, PreconditionIdentity(), [](Vector<double>&) {}, random_guesses(n, 4), 300, 1e-10,
      2);
  ASSERT_TRUE(two.converged);
  ASSERT_EQ(two.modes.size(), 2u);
  for (unsigned j = 0; j < 2; ++j) EXPECT_NEAR(two.eigenvalues[j], reference(j), 1e-11 * n);
  // M-orthonormal: the Ritz vectors of an M-orthonormal basis, renormalized
  Vector<double> mx(n);
  for (unsigned i = 0; i < 4; ++i) {
    p.m.vmult(mx, r.modes[i]);
    for (unsigned j = 0; j < 4; ++j)
      EXPECT_NEAR(r.modes[j] * mx, i == j ? 1.0 : 0.0, 1e-9) << i << ", " << j;
  }
}

// The failure a block guards against (docs/chain.md Sec. 8i): from an exact eigenvector of the
// second eigenvalue the residual of a block of one is zero, and it reports that eigenvalue as
// converged; a block of two, that vector and a random one, converges to the lowest two.
TEST(LowestModes, ABlockFindsTheLowestModeWhereABlockOfOneStopsAtAHigherOne) {
  const unsigned n = 40;
  const Pencil p = indefinite_pencil(n);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(p.ea, p.em);
  Vector<double> second(n);
  for (unsigned i = 0; i < n; ++i) second(i) = dense.eigenvectors()(i, 1);
  const LowestMode one = lowest_mode(
      p.a, p.m, PreconditionIdentity(), [](Vector<double>&) {}, second, 300, 1e-8);
  EXPECT_TRUE(one.converged);
  EXPECT_NEAR(one.eigenvalue, dense.eigenvalues()(1), 1e-10 * n);
  std::vector<Vector<double>> guesses{second, random_guesses(n, 1)[0]};
  const LowestModes two = lowest_modes(
      p.a, p.m, PreconditionIdentity(), [](Vector<double>&) {}, guesses, 300, 1e-10);
  ASSERT_TRUE(two.converged);
  EXPECT_NEAR(two.eigenvalues[0], dense.eigenvalues()(0), 1e-11 * n);
  EXPECT_NEAR(two.eigenvalues[1], dense.eigenvalues()(1), 1e-11 * n);
  EXPECT_LT(two.eigenvalues[0], 0.0);
}

TEST(LowestModes, DependentGuessesGiveFewerModes) {
  const unsigned n = 40;
  const Pencil p = indefinite_pencil(n);
  std::vector<Vector<double>> guesses = random_guesses(n, 2);
  guesses.push_back(guesses[0]); // the same direction twice
  guesses.back() *= 3.0;
  const LowestModes r = lowest_modes(
      p.a, p.m, PreconditionIdentity(), [](Vector<double>&) {}, guesses, 300, 1e-10);
  EXPECT_EQ(r.modes.size(), 2u);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.eigenvalues[0], dense_lowest(p.ea, p.em), 1e-11 * n);
}

} // namespace
} // namespace airgrain::chain
