#pragma once
// Equality ties x_b = x_a + v between pairs of dofs, applied to a fixed matrix without forming
// the tied matrix (issue #6: the 3D lifetime march whose contacts open, close and slip,
// Chain3dModel::march with MarchContacts::active_set; docs/chain.md Sec. 8c).
//
// With the tie map C, x = C y + g (x_b = y_a + v_b for a tied slave b, x_i = y_i otherwise; g
// holds the values v on the slaves), the tied form of A x = f is
//   (C^T A C + D) y = C^T (f - A g),   x = C y + g,
// D the diagonal of A on the slave rows (where y_b = 0), so that the operator stays symmetric
// positive definite for a symmetric positive definite A. This is what condensing A with deal.II's
// AffineConstraints does (the deal.II step-6 tutorial, "hanging node constraints"), as an
// operator: the tie set of the contacts changes at every active-set iteration while A does not,
// and one product costs a matrix-vector product and two passes over the ties.
// Every slave is tied to one master, and no master is itself a slave (the contact pairs: b on
// bead k+1, a its mirror on bead k).
#include <stdexcept>
#include <vector>

#include <deal.II/base/types.h>
#include <deal.II/lac/vector.h>

namespace airgrain::chain {

struct DofTie {
  dealii::types::global_dof_index slave = 0, master = 0;
  double value = 0; // x_slave - x_master
};

template <typename Matrix> class TiedOperator {
public:
  // Throws std::invalid_argument where a slave is tied twice or a master is a slave.
  TiedOperator(const Matrix& a, const std::vector<DofTie>& ties) : a_(a), ties_(ties) {
    const auto n = a.m();
    std::vector<char> role(n, 0); // 1 slave, 2 master
    for (const DofTie& t : ties_) {
      if (t.slave >= n || t.master >= n || t.slave == t.master)
        throw std::invalid_argument("TiedOperator: a tie's dofs must be two distinct rows");
      if (role[t.slave] != 0 || role[t.master] == 1)
        throw std::invalid_argument("TiedOperator: a slave is tied twice or is a master");
      role[t.slave] = 1;
      role[t.master] = 2;
    }
    diagonal_.reserve(ties_.size());
    for (const DofTie& t : ties_) diagonal_.push_back(a.diag_element(t.slave));
  }

  // dst = (C^T A C + D) src
  void vmult(dealii::Vector<double>& dst, const dealii::Vector<double>& src) const {
    tmp_ = src;
    for (const DofTie& t : ties_) tmp_(t.slave) = tmp_(t.master);
    a_.vmult(dst, tmp_);
    fold(dst);
    for (std::size_t i = 0; i < ties_.size(); ++i)
      dst(ties_[i].slave) = diagonal_[i] * src(ties_[i].slave);
  }

  // rhs = C^T (f - A g)
  void condense_rhs(const dealii::Vector<double>& f, dealii::Vector<double>& rhs) const {
    tmp_.reinit(f.size());
    for (const DofTie& t : ties_) tmp_(t.slave) = t.value;
    a_.vmult(rhs, tmp_);
    rhs.sadd(-1.0, 1.0, f);
    fold(rhs);
    for (const DofTie& t : ties_) rhs(t.slave) = 0;
  }

  // the reduced unknown of x (its slave entries 0): a starting guess for the tied system
  void restrict(dealii::Vector<double>& x) const {
    for (const DofTie& t : ties_) x(t.slave) = 0;
  }
  // x = C y + g, in place
  void expand(dealii::Vector<double>& y) const {
    for (const DofTie& t : ties_) y(t.slave) = y(t.master) + t.value;
  }

  const std::vector<DofTie>& ties() const { return ties_; }

private:
  // C^T on a vector: each slave row added into its master's, the slave row then 0
  void fold(dealii::Vector<double>& v) const {
    for (const DofTie& t : ties_) {
      v(t.master) += v(t.slave);
      v(t.slave) = 0;
    }
  }

  const Matrix& a_;
  std::vector<DofTie> ties_;
  std::vector<double> diagonal_;
  mutable dealii::Vector<double> tmp_;
};

} // namespace airgrain::chain
