#pragma once
// MPI for solvers that keep the whole vector on every rank (replicated state; docs/chain.md §8):
// a row-distributed Trilinos matrix, and a preconditioner built on it, as operators on
// replicated deal.II vectors. A product copies this rank's rows of the replicated input into a
// distributed vector, multiplies there, and gathers the result to every rank; everything else of
// the solver (its Krylov vectors, a TiedOperator's ties, the contact bookkeeping) runs
// redundantly and identically on every rank. With one rank the products are the matrix's own
// and nothing is copied.
//
// The gather is exact (each entry comes from the one rank that owns it), so every rank holds
// bit-for-bit the same vectors and takes the same decisions; a decision that depends on a
// rank's own clock or signals must be agreed on with MPI (Chain3dModel::march's stop request).
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace airgrain::chain {

// Copies between replicated vectors and the rows this rank owns.
class ReplicatedVectors {
public:
  // owned: this rank's rows of n in all; with DoFRenumbering::subdomain_wise every rank's rows are
  // one range, in rank order, and the gather is one MPI_Allgatherv (else an MPI_Allreduce)
  ReplicatedVectors(const dealii::IndexSet& owned, MPI_Comm comm);

  bool serial() const { return n_ranks_ == 1; }
  MPI_Comm comm() const { return comm_; }
  dealii::types::global_dof_index size() const { return owned_.size(); }

  // d (reinitialised if its layout is not this one's) = this rank's entries of v
  void distribute(const dealii::Vector<double>& v, dealii::TrilinosWrappers::MPI::Vector& d) const;
  // v = the whole vector whose owned parts the ranks hold in d
  void gather(const dealii::TrilinosWrappers::MPI::Vector& d, dealii::Vector<double>& v) const;
  // v = the sum over the ranks of v (the right-hand sides each rank assembled on its cells)
  void sum(dealii::Vector<double>& v) const;

private:
  dealii::IndexSet owned_;
  MPI_Comm comm_;
  unsigned n_ranks_ = 1;
  bool ranges_ = false;              // every rank's rows one range, in rank order
  std::vector<int> counts_, starts_; // of every rank's range (ranges_)
};

// y = K x on replicated x, y, for K distributed by rows as in `rows`.
class ReplicatedMatrix {
public:
  // with_diagonal: gather K's diagonal once, for diag_element (TiedOperator needs it)
  ReplicatedMatrix(const dealii::TrilinosWrappers::SparseMatrix& k, const ReplicatedVectors& rows,
                   bool with_diagonal = false);

  dealii::types::global_dof_index m() const { return rows_.size(); }
  double diag_element(dealii::types::global_dof_index i) const {
    return rows_.serial() ? k_.diag_element(i) : diagonal_(i);
  }
  void vmult(dealii::Vector<double>& y, const dealii::Vector<double>& x) const;
  void vmult_add(dealii::Vector<double>& y, const dealii::Vector<double>& x) const;

private:
  const dealii::TrilinosWrappers::SparseMatrix& k_;
  const ReplicatedVectors& rows_;
  dealii::Vector<double> diagonal_;
  mutable dealii::TrilinosWrappers::MPI::Vector xd_, yd_;
  mutable dealii::Vector<double> y_;
};

// y = P^-1 x on replicated x, y, for a Trilinos preconditioner P of a distributed matrix.
template <typename Preconditioner> class ReplicatedPreconditioner {
public:
  ReplicatedPreconditioner(const Preconditioner& p, const ReplicatedVectors& rows)
      : p_(p), rows_(rows) {}
  void vmult(dealii::Vector<double>& y, const dealii::Vector<double>& x) const {
    if (rows_.serial()) return p_.vmult(y, x);
    rows_.distribute(x, xd_);
    if (yd_.size() != xd_.size()) yd_.reinit(xd_, true);
    p_.vmult(yd_, xd_);
    rows_.gather(yd_, y);
  }

private:
  const Preconditioner& p_;
  const ReplicatedVectors& rows_;
  mutable dealii::TrilinosWrappers::MPI::Vector xd_, yd_;
};

} // namespace airgrain::chain
