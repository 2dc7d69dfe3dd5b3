// The lowest eigenpair of a symmetric pencil by LOBPCG (vms_chain/lowest_mode.h), against a dense
// generalized eigensolver (Eigen's, Cholesky of M and the symmetric QR algorithm): an indefinite
// A with a diagonal M, from a first guess that only has negative curvature (as the march's
// static response hands it over), and the same with constrained entries projected out, which
// must give the eigenvalue of the pencil with those rows and columns removed.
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

} // namespace
} // namespace airgrain::chain
