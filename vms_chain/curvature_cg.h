#pragma once
// Preconditioned conjugate gradients that stop at the first direction of negative curvature
// (the static response of the lifetime march, chain_3d.cc). For A x = b with A symmetric, CG
// computes p_k . A p_k in every iteration. A symmetric positive definite A has p . A p > 0 for
// every p != 0; so a direction with p . A p <= 0 proves A not positive definite, and CG stops
// there instead of running on (Steihaug 1983, the truncated CG of trust-region methods, uses the
// same test). The certificate holds for any preconditioner: it is A's own curvature along p.
//
// Why it is not a mere speed-up: on an indefinite A, PCG from x = 0 has b . x_k =
// sum_i (r_i . z_i)^2 / (p_i . A p_i) (p_i . r_0 = r_i . z_i), so the load's work b . x can come
// out negative only after some p_i . A p_i < 0. The old test (CG converged and b . x > 0) could
// therefore pass an indefinite A whose positive terms outweigh its negative ones; this one cannot.
#include <cmath>

#include <deal.II/lac/vector.h>

namespace airgrain::chain {

struct CurvatureCgResult {
  enum class Outcome {
    converged,          // |b - A x| <= tolerance, every p . A p > 0 on the way
    negative_curvature, // p . A p <= 0 in iteration `iterations`: A is not positive definite
    no_convergence      // the iteration limit, or r . P^-1 r <= 0 (P not positive definite)
  };
  Outcome outcome = Outcome::no_convergence;
  unsigned iterations = 0;
  dealii::Vector<double> direction; // p of the negative curvature (negative_curvature only)
};

// x starts from 0, whatever it holds on entry. Operator: vmult(y, x) on
// dealii::Vector<double> (a ReplicatedMatrix, a TiedOperator); Preconditioner likewise. Every MPI
// rank calls it with the same vectors and takes the same branches (replicated_operator.h).
template <typename Operator, typename Preconditioner>
CurvatureCgResult
solve_cg_or_find_negative_curvature(const Operator& a, dealii::Vector<double>& x,
                                    const dealii::Vector<double>& b, const Preconditioner& p,
                                    unsigned max_iterations, double absolute_tolerance) {
  using dealii::Vector;
  CurvatureCgResult out;
  x.reinit(b.size());
  Vector<double> r(b), z(b.size()), d(b.size()), q(b.size());
  if (r.l2_norm() <= absolute_tolerance) {
    out.outcome = CurvatureCgResult::Outcome::converged;
    return out;
  }
  p.vmult(z, r);
  d = z;
  double rz = r * z;
  if (!(rz > 0)) return out; // P^-1 not positive definite on r
  for (unsigned k = 1; k <= max_iterations; ++k) {
    out.iterations = k;
    a.vmult(q, d);
    const double curvature = d * q;
    if (!(curvature > 0)) {
      out.outcome = CurvatureCgResult::Outcome::negative_curvature;
      out.direction = d;
      return out;
    }
    const double alpha = rz / curvature;
    x.add(alpha, d);
    r.add(-alpha, q);
    if (r.l2_norm() <= absolute_tolerance) {
      out.outcome = CurvatureCgResult::Outcome::converged;
      return out;
    }
    p.vmult(z, r);
    const double rz_next = r * z;
    if (!(rz_next > 0)) return out;
    d.sadd(rz_next / rz, 1.0, z); // d = z + beta d
    rz = rz_next;
  }
  return out;
}

} // namespace airgrain::chain
