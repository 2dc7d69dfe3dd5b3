#pragma once
// The lowest eigenpairs of the symmetric pencil (A, M), A x = lambda M x with M positive
// definite, by the locally optimal block preconditioned conjugate gradient method (LOBPCG;
// Knyazev 2001, SIAM J. Sci. Comput. 23, 517, Algorithm 5.1): each iteration takes the k lowest
// Ritz pairs of the pencil on span{X, T R, P}, with X the k current vectors, R = A X - M X Lambda
// their residuals, T a preconditioner and P the last steps (the Rayleigh-Ritz problem of at most
// 3k x 3k). The basis is M-orthonormalized block by block (X, then T R against X, then P against
// both; classical Gram-Schmidt twice, and an eigen-decomposition of each block's Gram matrix that
// drops the directions it has lost, as in Hetmaniuk & Lehoucq 2006, J. Comput. Phys. 218, 324),
// so that the small problem stays well conditioned for any k. Columns whose residual is below
// the tolerance stay in X but add no more directions (soft locking).
//
// Why a block: with k = 1 the iteration converges to an eigenpair, as a rule the lowest, but it
// can pause near a higher one when the first guess has little of the lowest (docs/chain.md Sec.
// 8i saw 500 iterations at a higher mode of the 7-bead chain). A block of k converges to the k
// lowest pairs, at a rate set by the gap to lambda_(k+1), and its lowest Ritz value lies below
// that of any of its columns alone.
//
// In the lifetime march (chain_3d.cc) A = K + K_G and M the mass, both condensed with the
// prestress's ties: past a buckling load lambda_min < 0, and sigma_j = sqrt(-lambda_j) are the
// growth rates of the frozen-contact linearized chain's unstable modes, u ~ exp(sigma t).
// `project` zeroes a vector's constrained entries, so that every iterate is a displacement of
// the tied chain (the condensed matrices keep those entries decoupled, with diagonals of their
// own).
//
// Every MPI rank calls it with the same vectors and takes the same branches (replicated vectors,
// replicated_operator.h): the small problems are solved on every rank alike.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include <deal.II/lac/vector.h>

namespace airgrain::chain {

struct LowestModes {
  bool converged = false; // every mode's residual below the tolerance
  unsigned iterations = 0;
  std::vector<double> eigenvalues;           // ascending: lambda_1 <= lambda_2 <= ...
  std::vector<double> relative_residuals;    // |A x_j - lambda_j M x_j| / |A x_j| at the end
  std::vector<bool> mode_converged;          // each mode's residual below the tolerance
  std::vector<dealii::Vector<double>> modes; // M-orthonormal: x_i . M x_j = delta_ij
};

struct LowestMode {
  bool converged = false;
  unsigned iterations = 0;
  double eigenvalue = std::numeric_limits<double>::quiet_NaN(); // lambda_min
  double relative_residual = 0; // |A x - lambda M x| / |A x| at the end
  dealii::Vector<double> mode;  // x, M-normalized (x . M x = 1)
};

namespace lobpcg_detail {

using dealii::Vector;

// vectors with their products by A and M, kept together through every linear combination
struct Block {
  std::vector<Vector<double>> v, av, mv;
  std::size_t size() const { return v.size(); }
  void push_back(Vector<double> x, Vector<double> ax, Vector<double> mx) {
    v.push_back(std::move(x));
    av.push_back(std::move(ax));
    mv.push_back(std::move(mx));
  }
};

// sum_i s_i c(i, j) for the columns j of c
inline std::vector<Vector<double>> combine(const std::vector<const Vector<double>*>& s,
                                           const Eigen::MatrixXd& c) {
  std::vector<Vector<double>> out(c.cols(), Vector<double>(s.empty() ? 0 : s[0]->size()));
  for (Eigen::Index j = 0; j < c.cols(); ++j)
    for (std::size_t i = 0; i < s.size(); ++i)
      if (c(i, j) != 0) out[j].add(c(i, j), *s[i]);
  return out;
}

inline std::vector<const Vector<double>*> pointers(const std::vector<Vector<double>>& x) {
  std::vector<const Vector<double>*> p;
  for (const auto& y : x) p.push_back(&y);
  return p;
}

// b <- b c, with its products by M (and by A where with_a)
inline void transform(Block& b, const Eigen::MatrixXd& c, bool with_a) {
  b.v = combine(pointers(b.v), c);
  b.mv = combine(pointers(b.mv), c);
  if (with_a) b.av = combine(pointers(b.av), c);
}

// The M-orthonormalization below works on v and M v only, and A v is computed afresh after it
// (refresh_a). Taking A v through the same combinations would lose it to cancellation: A's
// spectrum spans 10-11 orders of magnitude here (the elastic waves of the smallest cells against
// the chain's buckling), and a direction that survives the orthogonalization with a small norm
// is scaled up by 1/norm, and A v's rounding with it (a block of three on the 7-bead chain then
// found a Ritz value of -1e15 1/s^2, 5 000 times below the true lowest).
//
// y <- y - q (q^T M y) for an M-orthonormal q, twice (classical Gram-Schmidt loses
// orthogonality once; twice is enough, Giraud et al. 2005)
inline void orthogonalize_against(Block& y, const Block& q) {
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t j = 0; j < y.size(); ++j)
      for (std::size_t i = 0; i < q.size(); ++i) {
        const double c = q.mv[i] * y.v[j];
        y.v[j].add(-c, q.v[i]);
        y.mv[j].add(-c, q.mv[i]);
      }
}

// y M-orthonormal: each column scaled to y . M y = 1, then y <- y V L^(-1/2) from the Gram
// matrix's eigen-decomposition y^T M y = V L V^T, dropping the eigenvalues below `drop`: those
// directions are lost to rounding (the columns had them only in the span of what came before)
inline void orthonormalize(Block& y, double drop) {
  Block kept;
  for (std::size_t j = 0; j < y.size(); ++j) {
    const double n = y.v[j] * y.mv[j];
    if (n > 0 && std::isfinite(n)) {
      const double s = 1 / std::sqrt(n);
      y.v[j] *= s;
      y.mv[j] *= s;
      kept.push_back(std::move(y.v[j]), Vector<double>(), std::move(y.mv[j]));
    }
  }
  y = std::move(kept);
  if (y.size() == 0) return;
  const Eigen::Index n = y.size();
  Eigen::MatrixXd g(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i; j < n; ++j) g(i, j) = g(j, i) = y.v[i] * y.mv[j];
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e(g);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = n - 1; i >= 0; --i)
    if (e.eigenvalues()(i) > drop) keep.push_back(i);
  Eigen::MatrixXd c(n, keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k)
    c.col(k) = e.eigenvectors().col(keep[k]) / std::sqrt(e.eigenvalues()(keep[k]));
  transform(y, c, false);
}

template <typename OperatorA> void refresh_a(Block& y, const OperatorA& a) {
  y.av.resize(y.size());
  for (std::size_t j = 0; j < y.size(); ++j) {
    y.av[j].reinit(y.v[j].size());
    a.vmult(y.av[j], y.v[j]);
  }
}

} // namespace lobpcg_detail

// x0: the block's first guesses (k >= 1 of them, linearly independent after projection); the
// lowest `wanted` of the k pairs are sought (0: all k), the others guard them: the wanted pairs
// converge at a rate set by the gap to lambda_(k+1), not lambda_(wanted+1) (on the 7-bead chain
// two wanted modes took 3 042 iterations in a block of two, 117 in a block of four). Stops where
// every wanted |A x_j - lambda_j M x_j| <= tolerance |A x_j|; an eigenvalue's error is then of
// the order of its residual's square. Returns the wanted pairs; fewer if the guesses span fewer
// directions.
template <typename OperatorA, typename OperatorM, typename Preconditioner, typename Project>
LowestModes lowest_modes(const OperatorA& a, const OperatorM& m, const Preconditioner& t,
                         const Project& project, std::vector<dealii::Vector<double>> x0,
                         unsigned max_iterations, double tolerance, unsigned wanted = 0) {
  using dealii::Vector;
  using lobpcg_detail::Block;
  // a direction whose Gram eigenvalue, of columns of unit M-norm, is below this is rounding
  constexpr double drop = 1e-12;
  LowestModes out;
  if (x0.empty()) return out;
  const std::size_t n = x0[0].size();
  // a new direction, projected, with its M product (its A product comes after the
  // orthonormalization: refresh_a)
  const auto add_direction = [&](Block& b, Vector<double> x) {
    project(x);
    Vector<double> mx(n);
    m.vmult(mx, x);
    b.push_back(std::move(x), Vector<double>(), std::move(mx));
  };
  Block x, w, p;
  for (auto& v : x0) add_direction(x, std::move(v));
  lobpcg_detail::orthonormalize(x, drop);
  lobpcg_detail::refresh_a(x, a);
  const std::size_t k = x.size();
  if (k == 0) return out;
  const std::size_t kw = wanted == 0 ? k : std::min<std::size_t>(wanted, k);

  // the Rayleigh-Ritz problem on the M-orthonormal basis s (the blocks in order): the k lowest
  // Ritz pairs; M's Gram matrix is kept (not taken as I) so that rounding in the
  // orthonormalization does not bias the Ritz values
  std::vector<double> rho(k);
  const auto rayleigh_ritz = [&](const std::vector<const Block*>& blocks, Eigen::MatrixXd& c) {
    std::vector<const Vector<double>*> v, av, mv;
    for (const Block* b : blocks)
      for (std::size_t j = 0; j < b->size(); ++j) {
        v.push_back(&b->v[j]);
        av.push_back(&b->av[j]);
        mv.push_back(&b->mv[j]);
      }
    const Eigen::Index nb = v.size();
    Eigen::MatrixXd ga(nb, nb), gm(nb, nb);
    for (Eigen::Index i = 0; i < nb; ++i)
      for (Eigen::Index j = i; j < nb; ++j) {
        ga(i, j) = ga(j, i) = 0.5 * (*v[i] * *av[j] + *v[j] * *av[i]);
        gm(i, j) = gm(j, i) = *v[i] * *mv[j];
      }
    // Eigen's generalized solver does not report a Cholesky of gm that failed: checked here
    if (Eigen::LLT<Eigen::MatrixXd>(gm).info() != Eigen::Success) return false;
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ritz(ga, gm);
    if (ritz.info() != Eigen::Success || !ritz.eigenvectors().allFinite()) return false;
    c = ritz.eigenvectors().leftCols(k);
    for (std::size_t j = 0; j < k; ++j) rho[j] = ritz.eigenvalues()(j);
    return true;
  };
  const auto all_of = [](const std::vector<const Block*>& blocks,
                         std::vector<Vector<double>> Block::*member) {
    std::vector<const Vector<double>*> out;
    for (const Block* b : blocks)
      for (const auto& y : b->*member) out.push_back(&y);
    return out;
  };
  // X <- the Ritz vectors of span{x}
  {
    Eigen::MatrixXd c;
    if (!rayleigh_ritz({&x}, c)) return out;
    lobpcg_detail::transform(x, c, true);
  }

  out.relative_residuals.assign(k, 0);
  out.mode_converged.assign(k, false);
  for (unsigned it = 1; it <= max_iterations; ++it) {
    out.iterations = it;
    // the residuals; the columns not yet converged give the new directions
    Block w_new;
    bool all = true;
    for (std::size_t j = 0; j < k; ++j) {
      Vector<double> r = x.av[j];
      r.add(-rho[j], x.mv[j]);
      out.relative_residuals[j] =
          r.l2_norm() / std::max(x.av[j].l2_norm(), std::numeric_limits<double>::min());
      out.mode_converged[j] = out.relative_residuals[j] <= tolerance;
      if (out.mode_converged[j]) continue;
      if (j < kw) all = false;
      Vector<double> tr(n);
      t.vmult(tr, r);
      add_direction(w_new, std::move(tr));
    }
    if (all) {
      out.converged = true;
      break;
    }
    w = std::move(w_new);
    lobpcg_detail::orthogonalize_against(w, x);
    lobpcg_detail::orthonormalize(w, drop);
    if (w.size() == 0) break; // the preconditioned residuals lie in span{x}: nothing to add
    lobpcg_detail::refresh_a(w, a);
    lobpcg_detail::orthogonalize_against(p, x);
    lobpcg_detail::orthogonalize_against(p, w);
    lobpcg_detail::orthonormalize(p, drop);
    lobpcg_detail::refresh_a(p, a);
    Eigen::MatrixXd c;
    if (!rayleigh_ritz({&x, &w, &p}, c)) {
      p = Block(); // P nearly in span{x, w}: go on without it
      if (!rayleigh_ritz({&x, &w}, c)) break;
    }
    // P <- [W P] C_(W,P), X <- X C_X + P (Knyazev's Algorithm 5.1), with their products
    const Eigen::Index nx = x.size();
    const Eigen::MatrixXd cwp = c.bottomRows(c.rows() - nx);
    const std::vector<const Block*> wp{&w, &p};
    Block p_new;
    p_new.v = lobpcg_detail::combine(all_of(wp, &Block::v), cwp);
    p_new.av = lobpcg_detail::combine(all_of(wp, &Block::av), cwp);
    p_new.mv = lobpcg_detail::combine(all_of(wp, &Block::mv), cwp);
    // (the basis is M-orthonormal, so C is well conditioned and A x may be combined)
    lobpcg_detail::transform(x, c.topRows(nx), true);
    for (std::size_t j = 0; j < k; ++j) {
      x.v[j] += p_new.v[j];
      x.av[j] += p_new.av[j];
      x.mv[j] += p_new.mv[j];
    }
    p = std::move(p_new);
    // against drift (the Ritz vectors are M-orthonormal in exact arithmetic): Gram-Schmidt in
    // their order, which leaves each one's direction as it is to rounding
    for (std::size_t j = 0; j < k; ++j) {
      for (int pass = 0; pass < 2; ++pass)
        for (std::size_t i = 0; i < j; ++i) {
          const double cij = x.mv[i] * x.v[j];
          x.v[j].add(-cij, x.v[i]);
          x.av[j].add(-cij, x.av[i]);
          x.mv[j].add(-cij, x.mv[i]);
        }
      const double s = std::sqrt(x.v[j] * x.mv[j]);
      x.v[j] /= s;
      x.av[j] /= s;
      x.mv[j] /= s;
      rho[j] = x.v[j] * x.av[j];
    }
  }
  rho.resize(kw);
  x.v.resize(kw);
  out.relative_residuals.resize(kw);
  out.mode_converged.resize(kw);
  out.eigenvalues = rho;
  out.modes = std::move(x.v);
  return out;
}

// the lowest eigenpair from one first guess: lowest_modes with a block of one
template <typename OperatorA, typename OperatorM, typename Preconditioner, typename Project>
LowestMode lowest_mode(const OperatorA& a, const OperatorM& m, const Preconditioner& t,
                       const Project& project, dealii::Vector<double> x0, unsigned max_iterations,
                       double tolerance) {
  std::vector<dealii::Vector<double>> guesses;
  guesses.push_back(std::move(x0));
  LowestModes r = lowest_modes(a, m, t, project, std::move(guesses), max_iterations, tolerance);
  LowestMode out;
  out.converged = r.converged;
  out.iterations = r.iterations;
  if (!r.modes.empty()) {
    out.eigenvalue = r.eigenvalues[0];
    out.relative_residual = r.relative_residuals.empty() ? 0 : r.relative_residuals[0];
    out.mode = std::move(r.modes[0]);
  }
  return out;
}

} // namespace airgrain::chain
