#include "vms_chain/replicated_operator.h"

#include <algorithm>

namespace airgrain::chain {

using namespace dealii;

ReplicatedVectors::ReplicatedVectors(const IndexSet& owned, MPI_Comm comm)
    : owned_(owned), comm_(comm), n_ranks_(Utilities::MPI::n_mpi_processes(comm)) {
  if (n_ranks_ == 1) return;
  const int first = owned_.n_elements() > 0 ? int(owned_.nth_index_in_set(0)) : 0;
  const int count = int(owned_.n_elements());
  counts_ = Utilities::MPI::all_gather(comm_, count);
  starts_ = Utilities::MPI::all_gather(comm_, first);
  // one range per rank, the ranges one after the other in rank order, covering all rows
  bool ok = owned_.is_contiguous() || count == 0;
  int next = 0;
  for (unsigned r = 0; r < n_ranks_; ++r) {
    if (counts_[r] > 0 && starts_[r] != next) ok = false;
    starts_[r] = next;
    next += counts_[r];
  }
  ranges_ = Utilities::MPI::min(ok ? 1 : 0, comm_) == 1 && next == int(owned_.size());
}

void ReplicatedVectors::distribute(const Vector<double>& v,
                                   TrilinosWrappers::MPI::Vector& d) const {
  if (d.size() != owned_.size() || d.locally_owned_size() != owned_.n_elements())
    d.reinit(owned_, comm_, true);
  if (ranges_) {
    const auto first = owned_.n_elements() > 0 ? owned_.nth_index_in_set(0) : 0;
    std::copy(v.begin() + first, v.begin() + first + owned_.n_elements(), d.begin());
  } else {
    for (const auto i : owned_) d[i] = v[i];
    d.compress(VectorOperation::insert);
  }
}

void ReplicatedVectors::gather(const TrilinosWrappers::MPI::Vector& d, Vector<double>& v) const {
  if (v.size() != owned_.size()) v.reinit(owned_.size(), true);
  if (ranges_) {
    // each rank's range straight into its place on every rank
    const int ierr = MPI_Allgatherv(d.begin(), int(owned_.n_elements()), MPI_DOUBLE, v.begin(),
                                    counts_.data(), starts_.data(), MPI_DOUBLE, comm_);
    AssertThrowMPI(ierr);
    return;
  }
  v = 0;
  for (const auto i : owned_) v[i] = d[i];
  sum(v);
}

void ReplicatedVectors::sum(Vector<double>& v) const {
  if (n_ranks_ == 1) return;
  const int ierr =
      MPI_Allreduce(MPI_IN_PLACE, v.begin(), int(v.size()), MPI_DOUBLE, MPI_SUM, comm_);
  AssertThrowMPI(ierr);
}

ReplicatedMatrix::ReplicatedMatrix(const TrilinosWrappers::SparseMatrix& k,
                                   const ReplicatedVectors& rows, bool with_diagonal)
    : k_(k), rows_(rows) {
  if (rows_.serial() || !with_diagonal) return;
  TrilinosWrappers::MPI::Vector d;
  rows_.distribute(Vector<double>(rows_.size()), d);
  for (const auto i : d.locally_owned_elements()) d[i] = k_.diag_element(i);
  d.compress(VectorOperation::insert);
  rows_.gather(d, diagonal_);
}

void ReplicatedMatrix::vmult(Vector<double>& y, const Vector<double>& x) const {
  if (rows_.serial()) return k_.vmult(y, x);
  rows_.distribute(x, xd_);
  if (yd_.size() != xd_.size()) yd_.reinit(xd_, true);
  k_.vmult(yd_, xd_);
  rows_.gather(yd_, y);
}

void ReplicatedMatrix::vmult_add(Vector<double>& y, const Vector<double>& x) const {
  if (rows_.serial()) return k_.vmult_add(y, x);
  vmult(y_, x);
  y += y_;
}

} // namespace airgrain::chain
