#pragma once
// Sparse solves of the monolithic velocity-pressure system through Trilinos (deal.II wrappers):
// restarted GMRES preconditioned with Ifpack ILU(k) or ML algebraic multigrid on the whole
// system (node-interleaved unknowns). Measured against UMFPACK in docs/meshfree.md.
#include <memory>

#include <Eigen/Sparse>

namespace dealii::TrilinosWrappers {
class SparseMatrix;
}

namespace airgrain::meshfree {

// copies an Eigen sparse matrix into a (serial, MPI_COMM_SELF) Trilinos matrix
void copy_to_trilinos(const Eigen::SparseMatrix<double>& a,
                      dealii::TrilinosWrappers::SparseMatrix& out);

enum class TrilinosPreconditioner { ilu, amg };

class TrilinosKrylov {
public:
  explicit TrilinosKrylov(TrilinosPreconditioner kind, int ilu_fill = 2, double tolerance = 1e-10);
  ~TrilinosKrylov();
  // copies the matrix and builds the preconditioner
  void compute(const Eigen::SparseMatrix<double>& a);
  // solves a x = b from the guess in x; returns the GMRES iterations (throws if not converged)
  int solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace airgrain::meshfree
