#pragma once
// Block-triangular preconditioned FGMRES for the equal-order velocity-pressure system that
// VmsFlow assembles (node-interleaved unknowns u_1..u_dim, p at every node, and with
// PressureLevel::zero_mean one Lagrange multiplier last):
//
//   [A  B1] [u]   [f]        P = [A  B1]     P^-1 r:  y_p = S~^-1 r_p,
//   [B2 C ] [p] = [g],           [0  S~],             y_u = A^-1 (r_u - B1 y_p),
//
// the upper block factor of A's block LU (Elman, Silvester & Wathen, "Finite Elements and Fast
// Iterative Solvers", 2nd ed. 2014, §9.2): with the exact Schur complement S = C - B2 A^-1 B1,
// FGMRES with P converges in two iterations. A^-1 is one ML AMG V-cycle on the velocity block
// (dim equations per node: the Laplacian/Oseen operator of every velocity component), S~^-1 one
// V-cycle on an approximate Schur complement or, for the least-squares commutator, two solves
// with a sparse LU (SchurApproximation). The multiplier's residual
// passes through unchanged; a box with it has S~ pinned at one pressure (S~ would otherwise hold
// the constant in its null space). Every block is built from the assembled matrix alone.
#include <memory>

#include <Eigen/Sparse>

namespace airgrain::meshfree {

// The approximation S~ of the pressure Schur complement C - B2 A^-1 B1:
//  simple:       S~ = C - B2 D^-1 B1, D = diag(A) (SIMPLE: Patankar & Spalding 1972; as a
//                preconditioner Elman et al. 2008, J. Comput. Phys. 227, 1790). Exact in the
//                limit of a mass-dominated A (small time steps); under-weights the long waves of
//                a viscous-dominated A (steady Stokes) by ~(k h)^2.
//  viscous:      S~ = C - B2 D^-1 B1 + w I at the continuity rows, w = (1 - m / D) / mu with m the
//                mass term rho beta0 / dt of D (0 when steady): the steady-Stokes Schur complement
//                ~ I / mu (continuous: -div (-mu Lap)^-1 grad = I / mu on a periodic box) added to
//                SIMPLE's, so that the long waves of a viscous-dominated A are weighted too; w
//                fades where the mass term dominates D (small dt), where SIMPLE is right.
//  least_squares_commutator: the scaled least-squares commutator (BFBt: Elman, Howle, Shadid,
//                Shuttleworth & Tuminaro 2006, SIAM J. Sci. Comput. 27, 1651; Elman, Silvester &
//                Wathen 2014, §9.2.3), which approximates B2 A^-1 B1 by
//                (B2 D^-1 B1)(B2 D^-1 A D^-1 B1)^-1 (B2 D^-1 B1), exact when A commutes with the
//                gradient. With the stabilization C (a form of the stabilized LSC of Elman et al.
//                2007, SIAM J. Sci. Comput. 30, 290, chosen here: C unscaled in both factors)
//                  S~^-1 = L^-1 M L^-1,  L = C - B2 D^-1 B1 (SIMPLE's S~),
//                                        M = C - B2 D^-1 A D^-1 B1,
//                which is SIMPLE's L^-1 when A = D (M = L) and carries C's surface-pressure rows,
//                where S is C itself, exactly. It sees A's long waves without a mu or a rho.
//                L is factorized (sparse LU): one V-cycle on L is too weak for the product L M L
//                (measured: no convergence on the sphere array at 8 nodes per diameter), so the
//                LU of L, one pressure per node, bounds the size. One application: two solves
//                with L's LU and one product with A.
enum class SchurApproximation { simple, viscous, least_squares_commutator };

struct BlockSolverSettings {
  SchurApproximation schur = SchurApproximation::simple;
  int smoother_sweeps = 2;  // ILU smoothing sweeps of both AMG V-cycles
  double tolerance = 1e-10; // relative residual |b - A x| / |b|
  int max_iterations = 2000;
  int restart = 100;    // FGMRES basis size
  double viscosity = 0; // mu, Pa s: for SchurApproximation::viscous (must be > 0 there)
  double mass = 0;      // m = rho beta0 / dt of the momentum rows, kg/(m^3 s); 0 if steady
};

class BlockSchurKrylov {
public:
  // dim velocity components and a pressure per node, n_nodes nodes, extra trailing unknowns (0,
  // or 1 for the zero-mean multiplier); pin: a pressure node whose row of S~ becomes the
  // identity (>= 0 when extra > 0)
  BlockSchurKrylov(int dim, int n_nodes, int extra, int pin, BlockSolverSettings settings);
  ~BlockSchurKrylov();
  // splits the matrix into its blocks and builds both AMG hierarchies
  void compute(const Eigen::SparseMatrix<double>& a);
  // solves a x = b from the guess in x to the relative residual `tolerance` (0: the settings');
  // returns the FGMRES iterations (throws if not converged)
  int solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance = 0);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace airgrain::meshfree
