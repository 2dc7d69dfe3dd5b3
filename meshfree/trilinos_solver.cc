#include "meshfree/trilinos_solver.h"

#include <deal.II/base/index_set.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include "core/mpi_session.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace airgrain::meshfree {

void copy_to_trilinos(const Eigen::SparseMatrix<double>& a,
                      dealii::TrilinosWrappers::SparseMatrix& out) {
  ensure_mpi_started();
  dealii::DynamicSparsityPattern dsp(static_cast<dealii::types::global_dof_index>(a.rows()),
                                     static_cast<dealii::types::global_dof_index>(a.cols()));
  for (int c = 0; c < a.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, c); it; ++it) dsp.add(it.row(), c);
  out.reinit(dsp);
  for (int c = 0; c < a.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, c); it; ++it)
      out.set(it.row(), c, it.value());
  out.compress(dealii::VectorOperation::insert);
}

struct TrilinosKrylov::Impl {
  TrilinosPreconditioner kind;
  int fill;
  double tolerance;
  dealii::TrilinosWrappers::SparseMatrix matrix;
  dealii::TrilinosWrappers::PreconditionILU ilu;
  dealii::TrilinosWrappers::PreconditionAMG amg;
  dealii::TrilinosWrappers::MPI::Vector x, b;
};

TrilinosKrylov::TrilinosKrylov(TrilinosPreconditioner kind, int ilu_fill, double tolerance)
    : impl_((ensure_mpi_started(), std::make_unique<Impl>())) {
  impl_->kind = kind;
  impl_->fill = ilu_fill;
  impl_->tolerance = tolerance;
}

TrilinosKrylov::~TrilinosKrylov() = default;

void TrilinosKrylov::compute(const Eigen::SparseMatrix<double>& a) {
  Impl& m = *impl_;
  const auto n = static_cast<dealii::types::global_dof_index>(a.rows());
  copy_to_trilinos(a, m.matrix);
  if (m.kind == TrilinosPreconditioner::ilu) {
    dealii::TrilinosWrappers::PreconditionILU::AdditionalData data(m.fill);
    m.ilu.initialize(m.matrix, data);
  } else {
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = false;
    data.smoother_type = "ILU";
    data.smoother_sweeps = 1;
    m.amg.initialize(m.matrix, data);
  }
  const dealii::IndexSet all = dealii::complete_index_set(n);
  m.x.reinit(all, MPI_COMM_SELF);
  m.b.reinit(all, MPI_COMM_SELF);
}

int TrilinosKrylov::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  Impl& m = *impl_;
  const int n = static_cast<int>(b.size());
  for (int i = 0; i < n; ++i) {
    m.b[i] = b[i];
    m.x[i] = x[i];
  }
  m.b.compress(dealii::VectorOperation::insert);
  m.x.compress(dealii::VectorOperation::insert);
  dealii::SolverControl control(3000, m.tolerance * m.b.l2_norm(), false, false);
  dealii::SolverGMRES<dealii::TrilinosWrappers::MPI::Vector>::AdditionalData gd(150);
  dealii::SolverGMRES<dealii::TrilinosWrappers::MPI::Vector> gmres(control, gd);
  try {
    if (m.kind == TrilinosPreconditioner::ilu)
      gmres.solve(m.matrix, m.x, m.b, m.ilu);
    else
      gmres.solve(m.matrix, m.x, m.b, m.amg);
  } catch (const dealii::SolverControl::NoConvergence& e) {
    throw std::runtime_error("VMS flow: Trilinos GMRES did not converge in " +
                             std::to_string(e.last_step) + " iterations (residual " +
                             std::to_string(e.last_residual) + ")");
  }
  for (int i = 0; i < n; ++i) x[i] = m.x[i];
  return static_cast<int>(control.last_step());
}

} // namespace airgrain::meshfree
