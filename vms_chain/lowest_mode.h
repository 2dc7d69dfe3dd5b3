#pragma once
// The lowest eigenpair of the symmetric pencil (A, M), A x = lambda M x with M positive definite,
// by the locally optimal block preconditioned conjugate gradient method with a block of one
// (LOBPCG; Knyazev 2001, SIAM J. Sci. Comput. 23, 517, Algorithm 4.1): each iteration minimizes
// the Rayleigh quotient rho(x) = x.Ax / x.Mx over span{x, T r, p}, with r = A x - rho M x the
// residual, T a preconditioner and p the last step, by the 3 x 3 Rayleigh-Ritz problem.
//
// In the lifetime march (chain_3d.cc) A = K + K_G and M the mass, both condensed with the
// prestress's ties: past a buckling load lambda_min < 0, and sigma = sqrt(-lambda_min) is the
// growth rate of the fastest unstable mode of the frozen-contact linearized chain, u ~ exp(sigma
// t). `project` zeroes a vector's constrained entries, so that every iterate is a displacement of
// the tied chain (the condensed matrices keep those entries decoupled, with diagonals of their
// own).
//
// Every MPI rank calls it with the same vectors and takes the same branches (replicated vectors,
// replicated_operator.h): the 3 x 3 problem is solved on every rank alike.
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include <deal.II/lac/vector.h>

namespace airgrain::chain {

struct LowestMode {
  bool converged = false;
  unsigned iterations = 0;
  double eigenvalue = std::numeric_limits<double>::quiet_NaN(); // lambda_min
  double relative_residual = 0; // |A x - lambda M x| / |A x| at the end
  dealii::Vector<double> mode;  // x, M-normalized (x . M x = 1)
};

// x0: the first guess (nonzero after projection). Stops where |A x - rho M x| <= tolerance |A x|;
// the eigenvalue's error is then of the order of the residual's square.
template <typename OperatorA, typename OperatorM, typename Preconditioner, typename Project>
LowestMode lowest_mode(const OperatorA& a, const OperatorM& m, const Preconditioner& t,
                       const Project& project, dealii::Vector<double> x0, unsigned max_iterations,
                       double tolerance) {
  using dealii::Vector;
  const std::size_t n = x0.size();
  LowestMode out;
  Vector<double> x(std::move(x0)), ax(n), mx(n), w(n), aw(n), mw(n), p(n), ap(n), mp(n), r(n);
  project(x);
  // x M-normalized, with A x and M x
  m.vmult(mx, x);
  const double xm = x * mx;
  if (!(xm > 0)) return out;
  x /= std::sqrt(xm);
  mx /= std::sqrt(xm);
  a.vmult(ax, x);
  double rho = x * ax;
  bool have_p = false;
  for (unsigned k = 1; k <= max_iterations; ++k) {
    out.iterations = k;
    r = ax;
    r.add(-rho, mx);
    out.relative_residual =
        r.l2_norm() / std::max(ax.l2_norm(), std::numeric_limits<double>::min());
    if (out.relative_residual <= tolerance) {
      out.converged = true;
      break;
    }
    t.vmult(w, r);
    project(w);
    // w M-orthogonal to x, then M-normalized (keeps the 3 x 3 Gram matrix well conditioned)
    w.add(-(w * mx), x);
    m.vmult(mw, w);
    const double wm = w * mw;
    if (!(wm > 0)) break;
    w /= std::sqrt(wm);
    mw /= std::sqrt(wm);
    a.vmult(aw, w);
    // the Rayleigh-Ritz problem on span{x, w, p}: the Gram matrices' upper triangles, mirrored
    const unsigned nb = have_p ? 3 : 2;
    const Vector<double>* v[3] = {&x, &w, &p};
    const Vector<double>* av[3] = {&ax, &aw, &ap};
    const Vector<double>* mv[3] = {&mx, &mw, &mp};
    Eigen::MatrixXd ga(nb, nb), gm(nb, nb);
    for (unsigned i = 0; i < nb; ++i)
      for (unsigned j = i; j < nb; ++j) {
        ga(i, j) = ga(j, i) = *v[i] * *av[j];
        gm(i, j) = gm(j, i) = *v[i] * *mv[j];
      }
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ritz(ga, gm);
    if (ritz.info() != Eigen::Success) {
      if (!have_p) break;
      have_p = false; // p nearly in span{x, w}: restart without it
      continue;
    }
    const Eigen::VectorXd c = ritz.eigenvectors().col(0); // the smallest Ritz value's
    // p = c1 w + c2 p, x = c0 x + p, and likewise their products
    const auto combine = [&](Vector<double>& pv, Vector<double>& xv, const Vector<double>& wv) {
      if (have_p)
        pv.sadd(c(2), c(1), wv);
      else
        pv.equ(c(1), wv);
      xv.sadd(c(0), 1.0, pv);
    };
    combine(p, x, w);
    combine(ap, ax, aw);
    combine(mp, mx, mw);
    have_p = true;
    // renormalize against drift: x . M x = 1 in exact arithmetic
    const double s = std::sqrt(x * mx);
    x /= s;
    ax /= s;
    mx /= s;
    rho = x * ax;
  }
  out.eigenvalue = rho;
  out.mode = x;
  return out;
}

} // namespace airgrain::chain
