#include "meshfree/block_preconditioner.h"

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <Eigen/SparseLU>

#include "core/mpi_session.h"
#include "meshfree/trilinos_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace airgrain::meshfree {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Map = Eigen::Map<Eigen::VectorXd>;
using ConstMap = Eigen::Map<const Eigen::VectorXd>;

// the whole system as a deal.II matrix: y = a x through Eigen
struct SystemOperator {
  const SparseMatrix* a;
  void vmult(dealii::Vector<double>& dst, const dealii::Vector<double>& src) const {
    Map(dst.data(), dst.size()) = *a * ConstMap(src.data(), src.size());
  }
};

} // namespace

struct BlockSchurKrylov::Impl {
  int dim, n, extra, pin;
  BlockSolverSettings settings;
  const SparseMatrix* a = nullptr;
  SparseMatrix b1; // velocity rows, pressure columns
  dealii::TrilinosWrappers::SparseMatrix velocity, schur;
  dealii::TrilinosWrappers::PreconditionAMG velocity_amg, schur_amg;
  // least_squares_commutator: M = C - B2 D^-1 A D^-1 B1 as its factors, and L's LU
  SparseMatrix b2, stabilization, va; // B2, C (without the pinned row), A
  Eigen::VectorXd dinv;
  Eigen::SparseLU<SparseMatrix> schur_lu;
  double pin_diagonal = 0; // L at the pinned node
  // work vectors of the preconditioner
  mutable dealii::Vector<double> ru, yu, rp, yp;

  // y_p = S~^-1 r_p: one V-cycle on S~, or for the least-squares commutator L^-1 M L^-1
  void schur_vmult(dealii::Vector<double>& y, const dealii::Vector<double>& r) const {
    if (settings.schur != SchurApproximation::least_squares_commutator) {
      schur_amg.vmult(y, r);
      return;
    }
    Map yv(y.begin(), n);
    yv = schur_lu.solve(ConstMap(r.begin(), n));
    Eigen::VectorXd z =
        stabilization * yv - b2 * (dinv.asDiagonal() * (va * (dinv.asDiagonal() * (b1 * yv))));
    if (extra > 0) z[pin] = pin_diagonal * yv[pin]; // M = L at the pinned node
    yv = schur_lu.solve(z);
  }

  int velocity_index(int row) const { return (row / (dim + 1)) * dim + row % (dim + 1); }
  bool is_pressure(int row) const { return row < n * (dim + 1) && row % (dim + 1) == dim; }
  bool is_velocity(int row) const { return row < n * (dim + 1) && row % (dim + 1) < dim; }

  // P^-1 r: y_p = S~^-1 r_p, y_u = A^-1 (r_u - B1 y_p); the multiplier passes through
  void vmult(dealii::Vector<double>& dst, const dealii::Vector<double>& src) const {
    const int nf = dim + 1;
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < dim; ++c) ru[i * dim + c] = src[i * nf + c];
      rp[i] = src[i * nf + dim];
    }
    schur_vmult(yp, rp);
    const Eigen::VectorXd b1y = b1 * ConstMap(yp.begin(), n);
    for (int k = 0; k < n * dim; ++k) ru[k] -= b1y[k];
    velocity_amg.vmult(yu, ru);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < dim; ++c) dst[i * nf + c] = yu[i * dim + c];
      dst[i * nf + dim] = yp[i];
    }
    for (int e = 0; e < extra; ++e) dst[n * nf + e] = src[n * nf + e];
  }
};

BlockSchurKrylov::BlockSchurKrylov(int dim, int n_nodes, int extra, int pin,
                                   BlockSolverSettings settings)
    : impl_((ensure_mpi_started(), std::make_unique<Impl>())) {
  Impl& m = *impl_;
  m.dim = dim;
  m.n = n_nodes;
  m.extra = extra;
  m.pin = pin;
  m.settings = settings;
  if (extra > 0 && pin < 0)
    throw std::logic_error("BlockSchurKrylov: a system with a multiplier needs a pinned node");
  if (settings.schur == SchurApproximation::viscous && !(settings.viscosity > 0))
    throw std::logic_error("BlockSchurKrylov: the viscous Schur approximation needs mu > 0");
}

BlockSchurKrylov::~BlockSchurKrylov() = default;

void BlockSchurKrylov::compute(const Eigen::SparseMatrix<double>& a) {
  Impl& m = *impl_;
  const int dim = m.dim, n = m.n, nf = dim + 1;
  if (a.rows() != n * nf + m.extra || a.cols() != a.rows())
    throw std::logic_error("BlockSchurKrylov: matrix size does not match the layout");
  m.a = &a;
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> ta, tb1, tb2, tc;
  Eigen::VectorXd diag = Eigen::VectorXd::Ones(n * dim);
  for (int col = 0; col < a.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(a, col); it; ++it) {
      const int row = static_cast<int>(it.row());
      if (m.is_velocity(row) && m.is_velocity(col)) {
        ta.emplace_back(m.velocity_index(row), m.velocity_index(col), it.value());
        if (row == col) diag[m.velocity_index(row)] = it.value();
      } else if (m.is_velocity(row) && m.is_pressure(col)) {
        tb1.emplace_back(m.velocity_index(row), col / nf, it.value());
      } else if (m.is_pressure(row) && m.is_velocity(col)) {
        tb2.emplace_back(row / nf, m.velocity_index(col), it.value());
      } else if (m.is_pressure(row) && m.is_pressure(col)) {
        if (m.extra > 0 && row / nf == m.pin) continue; // S~ pinned there (set below)
        tc.emplace_back(row / nf, col / nf, it.value());
      }
    }
  SparseMatrix va(n * dim, n * dim), b2(n, n * dim), schur(n, n);
  va.setFromTriplets(ta.begin(), ta.end());
  m.b1.resize(n * dim, n);
  m.b1.setFromTriplets(tb1.begin(), tb1.end());
  b2.setFromTriplets(tb2.begin(), tb2.end());
  schur.setFromTriplets(tc.begin(), tc.end());
  // S~ = C - B2 D^-1 B1 (+ w I at the continuity rows: SchurApproximation::viscous)
  Eigen::VectorXd dinv(n * dim);
  for (int k = 0; k < n * dim; ++k) dinv[k] = 1.0 / diag[k];
  const SparseMatrix simple = b2 * dinv.asDiagonal() * m.b1;
  const bool commutator = m.settings.schur == SchurApproximation::least_squares_commutator;
  if (commutator) { // M's factors (C without the pinned row: M = L there)
    m.b2 = b2;
    m.stabilization = schur;
    m.va = va;
    m.dinv = dinv;
  } else {
    m.b2 = m.stabilization = m.va = SparseMatrix();
    m.dinv.resize(0);
  }
  schur -= simple;
  if (m.settings.schur == SchurApproximation::viscous) {
    // the continuity rows are those of B2 with entries (surface, plane and pinned rows have none)
    const Eigen::SparseMatrix<double, Eigen::RowMajor> b2row(b2);
    std::vector<Triplet> tw;
    for (int i = 0; i < n; ++i) {
      if (b2row.outerIndexPtr()[i + 1] == b2row.outerIndexPtr()[i]) continue;
      const double d = diag[i * dim];
      const double w = std::max(0.0, 1.0 - m.settings.mass / d) / m.settings.viscosity;
      tw.emplace_back(i, i, w);
    }
    SparseMatrix wi(n, n);
    wi.setFromTriplets(tw.begin(), tw.end());
    schur += wi;
  }
  if (m.extra > 0) { // the pinned row of S~: its diagonal, scaled like the others
    const int pin = m.pin;
    schur.prune([pin](Eigen::Index r, Eigen::Index c, double v) {
      return v != 0.0 && (r != pin || c == pin);
    });
    schur.coeffRef(pin, pin) = schur.diagonal().cwiseAbs().sum() / n;
    m.pin_diagonal = schur.coeff(pin, pin);
  } else {
    schur.prune(0.0);
  }
  if (commutator) { // L = S~ of SIMPLE, factorized (a V-cycle on it is too weak for L M L)
    m.schur_lu.compute(schur);
    if (m.schur_lu.info() != Eigen::Success)
      throw std::runtime_error("VMS flow: the LU of the least-squares commutator's pressure "
                               "operator failed (" +
                               std::to_string(n) + " pressure unknowns)");
  }
  // the old hierarchies (their smoothers point into the old matrices) go before the matrices do
  m.velocity_amg.clear();
  m.schur_amg.clear();
  copy_to_trilinos(va, m.velocity);
  if (!commutator) copy_to_trilinos(schur, m.schur);
  // ML smoothed aggregation for non-symmetric operators (elliptic = false: NSSA), ILU smoothing
  {
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = false;
    data.smoother_type = "ILU";
    data.smoother_sweeps = m.settings.smoother_sweeps;
    data.constant_modes.assign(dim, std::vector<bool>(n * dim, false));
    for (int k = 0; k < n * dim; ++k) data.constant_modes[k % dim][k] = true;
    m.velocity_amg.initialize(m.velocity, data);
  }
  if (!commutator) {
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = false;
    data.smoother_type = "ILU";
    data.smoother_sweeps = m.settings.smoother_sweeps;
    m.schur_amg.initialize(m.schur, data);
  }
  m.ru.reinit(n * dim);
  m.yu.reinit(n * dim);
  m.rp.reinit(n);
  m.yp.reinit(n);
}

int BlockSchurKrylov::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance) {
  Impl& m = *impl_;
  const auto size = static_cast<unsigned int>(b.size());
  dealii::Vector<double> db(size), dx(size);
  Map(db.data(), size) = b;
  Map(dx.data(), size) = x;
  const double relative = tolerance > 0 ? tolerance : m.settings.tolerance;
  dealii::SolverControl control(m.settings.max_iterations, relative * db.l2_norm(), false, false);
  dealii::SolverFGMRES<dealii::Vector<double>> fgmres(
      control, dealii::SolverFGMRES<dealii::Vector<double>>::AdditionalData(m.settings.restart));
  try {
    fgmres.solve(SystemOperator{m.a}, dx, db, m);
  } catch (const dealii::SolverControl::NoConvergence& e) {
    throw std::runtime_error("VMS flow: block-preconditioned FGMRES did not converge in " +
                             std::to_string(e.last_step) + " iterations (residual " +
                             std::to_string(e.last_residual) + ")");
  }
  x = ConstMap(dx.data(), size);
  return static_cast<int>(control.last_step());
}

} // namespace airgrain::meshfree
