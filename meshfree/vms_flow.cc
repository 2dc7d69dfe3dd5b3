#include "meshfree/vms_flow.h"

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/UmfPackSupport>

#include "meshfree/block_preconditioner.h"
#include "meshfree/kd_tree.h"
#include "meshfree/trilinos_solver.h"

namespace airgrain::meshfree {

namespace {
// The error of a failed UMFPACK factorization: the system's size and what UMFPACK's status says
// (umfpack.h), so that a run that outgrows the direct solver says so and names the way out.
std::string umfpack_failure(const Eigen::UmfPackLU<Eigen::SparseMatrix<double>>& lu,
                            const Eigen::SparseMatrix<double>& a) {
  const int status = lu.umfpackFactorizeReturncode();
  std::string reason;
  switch (status) {
  case UMFPACK_ERROR_out_of_memory:
    // measured (docs/meshfree.md §6): on the packing of 39 816 unknowns that stops here, the
    // 64-bit-index umfpack_dl factorizes the same matrix with 4.3 GB (16 min, 24 GB machine)
    reason = "out of memory (the LU fill of this node cloud is beyond what the 32-bit-index "
             "UMFPACK can address, whatever the machine's memory)";
    break;
  case UMFPACK_WARNING_singular_matrix:
    reason = "the matrix is singular (a node without a working stencil, or no pressure level)";
    break;
  default:
    reason = "UMFPACK status " + std::to_string(status) + " (umfpack.h)";
  }
  return "VMS flow: sparse LU (UMFPACK) failed on the " + std::to_string(a.rows()) +
         "-unknown system with " + std::to_string(a.nonZeros()) + " nonzeros: " + reason +
         "; 'linear solver = trilinos block' solves it iteratively";
}
} // namespace

template <int dim>
VmsFlow<dim>::VmsFlow(const NodeCloud<dim>& cloud, const DifferentialOperators<dim>& ops,
                      FlowSettings settings)
    : cloud_(cloud), ops_(ops), settings_(settings) {
  const int n = static_cast<int>(cloud.size());
  for (int c = 0; c < dim; ++c) {
    u[c] = Eigen::VectorXd::Zero(n);
    fine_scale[c] = Eigen::VectorXd::Zero(n);
    residual_[c] = Eigen::VectorXd::Zero(n);
  }
  p = Eigen::VectorXd::Zero(n);
  tau = Eigen::VectorXd::Zero(n);
  div_grad_ = ops.gradient[0] * ops.gradient[0];
  for (int c = 1; c < dim; ++c) div_grad_ += SparseRows(ops.gradient[c] * ops.gradient[c]);
  near_surface_.assign(n, 0);
  for (int i = 0; i < n; ++i)
    for (SparseRows::InnerIterator it(ops.laplacian, i); it; ++it)
      near_surface_[i] |=
          cloud.kind[it.col()] == NodeKind::grain_surface || cloud.kind[it.col()] == NodeKind::wall;
  bool pressure_node = false;
  for (auto k : cloud.kind)
    pressure_node |= k == NodeKind::pressure_inlet || k == NodeKind::pressure_outlet;
  if (!pressure_node && settings_.pressure_level == PressureLevel::zero_mean)
    mean_zero_ = true; // p is defined up to a constant
  else if (!pressure_node)
    for (int i = 0; i < n && pinned_ < 0; ++i)
      if (cloud.kind[i] == NodeKind::pore) pinned_ = i; // p is defined up to a constant
  if (settings_.wall_pressure == WallPressure::extrapolation) {
    // the nearest pore nodes (periodic images included) of every no-slip node: a search of its
    // own, since between grains closer than h a node's stencil may hold almost no pore node
    const int want = static_cast<int>(
        std::lround(settings_.wall_pressure_stencil_factor * stencil_size(dim, ops.order)));
    std::vector<Point<dim>> all, pts;
    std::vector<int> all_owner, owner;
    periodic_images(cloud, (1.5 * std::pow(double(want), 1.0 / dim) + 2.0) * cloud.spacing(), all,
                    all_owner);
    for (std::size_t j = 0; j < all.size(); ++j)
      if (cloud.kind[all_owner[j]] == NodeKind::pore) {
        pts.push_back(all[j]);
        owner.push_back(all_owner[j]);
      }
    if (static_cast<int>(pts.size()) < want)
      throw std::runtime_error("VMS flow: too few pore nodes to extrapolate the wall pressure");
    const KdTree<dim> tree(pts);
    wall_extrapolation_.assign(n, {});
    std::vector<int> idx;
    std::vector<double> d2;
    for (int i = 0; i < n; ++i) {
      if (cloud.kind[i] != NodeKind::grain_surface && cloud.kind[i] != NodeKind::wall) continue;
      tree.nearest(cloud.x[i], want, idx, d2);
      std::vector<Point<dim>> off;
      for (int j : idx) off.push_back(pts[j] - cloud.x[i]);
      const int order =
          settings_.wall_pressure_order > 0 ? settings_.wall_pressure_order : ops.order;
      const Eigen::VectorXd w = interpolation_weights<dim>(off, order);
      for (std::size_t j = 0; j < idx.size(); ++j)
        wall_extrapolation_[i].emplace_back(owner[idx[j]], w[j]);
    }
  }
}

template <int dim> Point<dim> VmsFlow<dim>::boundary_velocity(int i) const {
  if (cloud_.kind[i] != NodeKind::grain_surface) return Point<dim>::Zero();
  const Grain<dim>& g = grains.at(cloud_.grain[i]);
  const Point<dim> r = cloud_.difference(cloud_.x[i], g.centre);
  Point<dim> v = g.velocity;
  // rigid motion U + omega x r
  if constexpr (dim == 3) {
    v += g.omega.cross(Eigen::Vector3d(r[0], r[1], r[2]));
  } else {
    v += g.omega.z() * Point<dim>(-r[1], r[0]);
  }
  return v;
}

template <int dim>
void VmsFlow<dim>::update_fine_scale(const std::array<Eigen::VectorXd, dim>& history,
                                     double beta0) {
  const auto& s = settings_;
  const double rho = s.density, mu = s.viscosity, nu = mu / rho, h = cloud_.spacing();
  const double inv_dt = s.dt > 0 ? 1.0 / s.dt : 0.0;
  const bool convect = s.model == FlowModel::navier_stokes;
  const int n = static_cast<int>(cloud_.size());
  std::array<Eigen::VectorXd, dim> a;
  for (int c = 0; c < dim; ++c)
    a[c] = convect ? Eigen::VectorXd(u[c] + (s.fine_scale_advection ? fine_scale[c] : 0 * u[c]))
                   : Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    double a2 = 0;
    for (int c = 0; c < dim; ++c) a2 += a[c][i] * a[c][i];
    // the inertial term with the time step bounded below by tau_dt_floor (vms_flow.h): below
    // the floor tau stays at its value at dt = floor instead of going to zero with dt
    const double t_dt = s.dt > 0 && s.tau_dt_floor > s.dt ? 2 * beta0 / s.tau_dt_floor
                                                          : 2 * beta0 * inv_dt,
                 t_adv = 2 * std::sqrt(a2) / h, t_vis = s.c_tau * nu / (h * h);
    tau[i] = 1.0 / std::sqrt(t_dt * t_dt + t_adv * t_adv + t_vis * t_vis);
  }
  // r_h = rho (beta0 u - history)/dt + rho a.grad u - mu Lap u - f
  for (int c = 0; c < dim; ++c) {
    Eigen::VectorXd r = -mu * (ops_.laplacian * u[c]);
    r.array() -= s.body_force[c];
    if (inv_dt > 0) r += rho * inv_dt * (beta0 * u[c] - history[c]);
    if (convect)
      for (int d = 0; d < dim; ++d) r += rho * a[d].cwiseProduct(ops_.gradient[d] * u[c]);
    residual_[c] = r;
  }
  for (int c = 0; c < dim; ++c) {
    const Eigen::VectorXd gp = ops_.gradient[c] * p;
    for (int i = 0; i < n; ++i)
      fine_scale[c][i] =
          cloud_.kind[i] == NodeKind::pore ? -tau[i] / rho * (residual_[c][i] + gp[i]) : 0.0;
  }
}

template <int dim>
void VmsFlow<dim>::right_hand_side(const std::array<Eigen::VectorXd, dim>& history,
                                   Eigen::VectorXd& b) const {
  const auto& s = settings_;
  const double rho = s.density, inv_dt = s.dt > 0 ? 1.0 / s.dt : 0.0;
  const int n = static_cast<int>(cloud_.size()), nf = dim + 1;
  b = Eigen::VectorXd::Zero(n * nf + (mean_zero_ ? 1 : 0));
  for (int i = 0; i < n; ++i) {
    const NodeKind kind = cloud_.kind[i];
    if (kind == NodeKind::pore) {
      // momentum: rho (beta0 u - history) / dt + ... = f
      for (int c = 0; c < dim; ++c) b[i * nf + c] = s.body_force[c] + rho * inv_dt * history[c][i];
    } else if (kind == NodeKind::grain_surface || kind == NodeKind::wall) {
      const Point<dim> ub = boundary_velocity(i); // no-slip with the rigid motion
      for (int c = 0; c < dim; ++c) b[i * nf + c] = ub[c];
      if (s.wall_pressure == WallPressure::normal_momentum) // n.(grad p - mu Lap u - f) = 0
        for (int c = 0; c < dim; ++c) b[i * nf + dim] += cloud_.normal[i][c] * s.body_force[c];
    } else { // pressure planes
      b[i * nf + dim] = kind == NodeKind::pressure_inlet ? s.p_inlet : s.p_outlet;
    }
  }
}

template <int dim>
void VmsFlow<dim>::assemble(const std::array<Eigen::VectorXd, dim>& history, double beta0,
                            Eigen::SparseMatrix<double>& a_mat, Eigen::VectorXd& b,
                            bool newton) const {
  const auto& s = settings_;
  const double rho = s.density, mu = s.viscosity;
  const double inv_dt = s.dt > 0 ? 1.0 / s.dt : 0.0;
  const bool convect = s.model == FlowModel::navier_stokes;
  const int n = static_cast<int>(cloud_.size()), nf = dim + 1;
  auto var = [nf](int node, int c) { return node * nf + c; };
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(n) * nf * (dim + 2) * cloud_.neighbours[0].size());
  // zero_mean: the multiplier m is the last unknown, its row sum_pore p = 0
  const int size = n * nf + (mean_zero_ ? 1 : 0);
  right_hand_side(history, b);
  using It = SparseRows::InnerIterator;
  for (int i = 0; i < n; ++i) {
    const NodeKind kind = cloud_.kind[i];
    const int prow = var(i, dim);
    if (kind == NodeKind::pore) {
      for (int c = 0; c < dim; ++c) {
        const int row = var(i, c);
        if (inv_dt > 0) t.emplace_back(row, row, rho * beta0 * inv_dt);
        if (convect)
          for (int d = 0; d < dim; ++d) {
            const double ad = u[d][i] + (s.fine_scale_advection ? fine_scale[d][i] : 0.0);
            for (It it(ops_.gradient[d], i); it; ++it)
              t.emplace_back(row, var(it.col(), c), rho * ad * it.value());
          }
        for (It it(ops_.laplacian, i); it; ++it)
          t.emplace_back(row, var(it.col(), c), -mu * it.value());
        for (It it(ops_.gradient[c], i); it; ++it)
          t.emplace_back(row, var(it.col(), dim), it.value());
        if (convect && newton) {
          // N(u) = rho (a.grad) u, a = u + u' (u' frozen), linearized at u_k:
          // N(u) ~ rho (a_k.grad) u + rho (u.grad) u_k - rho (u_k.grad) u_k
          for (int d = 0; d < dim; ++d) {
            double g = 0; // d u_k,c / d x_d at node i
            for (It it(ops_.gradient[d], i); it; ++it) g += it.value() * u[c][it.col()];
            t.emplace_back(row, var(i, d), rho * g);
            b[row] += rho * u[d][i] * g;
          }
        }
      }
      if (i == pinned_) { // pinned pressure
        t.emplace_back(prow, prow, 1.0);
        continue;
      }
      if (mean_zero_) {
        t.emplace_back(prow, n * nf, 1.0);
        t.emplace_back(n * nf, prow, 1.0);
      }
      // div(u_h + u') = 0
      for (int c = 0; c < dim; ++c)
        for (It it(ops_.gradient[c], i); it; ++it)
          t.emplace_back(prow, var(it.col(), c), it.value());
      // -(tau/rho)(Lap p - div grad p); next to no-slip nodes -f (tau/rho) Lap p
      // (PressureStabilization::laplacian_near_surfaces)
      const bool wide =
          s.pressure_stabilization == PressureStabilization::consistent || !near_surface_[i];
      const double c_lap = (wide ? 1.0 : s.near_surface_stabilization) * tau[i] / rho;
      for (It it(ops_.laplacian, i); it; ++it)
        t.emplace_back(prow, var(it.col(), dim), -c_lap * it.value());
      if (wide)
        for (It it(div_grad_, i); it; ++it)
          t.emplace_back(prow, var(it.col(), dim), tau[i] / rho * it.value());
    } else if (kind == NodeKind::grain_surface || kind == NodeKind::wall) {
      const Point<dim>& nrm = cloud_.normal[i];
      for (int c = 0; c < dim; ++c) t.emplace_back(var(i, c), var(i, c), 1.0);
      if (s.wall_pressure == WallPressure::extrapolation) {
        t.emplace_back(prow, prow, 1.0);
        for (const auto& [j, w] : wall_extrapolation_[i]) t.emplace_back(prow, var(j, dim), -w);
        continue;
      }
      // normal momentum: n.(grad p - mu Lap u - f) = 0 (wall acceleration neglected)
      for (int c = 0; c < dim; ++c) {
        for (It it(ops_.gradient[c], i); it; ++it)
          t.emplace_back(prow, var(it.col(), dim), nrm[c] * it.value());
        for (It it(ops_.laplacian, i); it; ++it)
          t.emplace_back(prow, var(it.col(), c), -mu * nrm[c] * it.value());
      }
    } else { // pressure inlet / outlet: p given, du/dn = 0
      const Point<dim>& nrm = cloud_.normal[i];
      for (int c = 0; c < dim; ++c)
        for (int d = 0; d < dim; ++d)
          for (It it(ops_.gradient[d], i); it; ++it)
            t.emplace_back(var(i, c), var(it.col(), c), nrm[d] * it.value());
      t.emplace_back(prow, prow, 1.0);
    }
  }
  a_mat.resize(size, size);
  a_mat.setFromTriplets(t.begin(), t.end());
}

template <int dim> int VmsFlow<dim>::advance() {
  const auto& s = settings_;
  const int n = static_cast<int>(cloud_.size()), nf = dim + 1;
  const bool steady = !(s.dt > 0);
  double beta0 = 1;
  std::array<Eigen::VectorXd, dim> history;
  for (int c = 0; c < dim; ++c) {
    if (steady) {
      history[c] = Eigen::VectorXd::Zero(n);
    } else if (steps == 0) {
      history[c] = u[c];
    } else { // BDF2: du/dt ~ (3/2 u - 2 u^n + 1/2 u^{n-1}) / dt
      beta0 = 1.5;
      history[c] = 2 * u[c] - 0.5 * u_old_[c];
    }
  }
  const auto u_n = u;
  const bool linear = s.model == FlowModel::stokes;
  const bool block_solver = s.solver == LinearSolver::trilinos_block;
  // Stokes: the slot's matrix and its LU or block preconditioner are kept (prepare_stokes)
  const bool keep = linear && (s.solver == LinearSolver::direct || block_solver);
  const int slot = beta0 == 1 ? 0 : 1;
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  Eigen::BiCGSTAB<Eigen::SparseMatrix<double>, Eigen::IncompleteLUT<double>> krylov;
  std::unique_ptr<TrilinosKrylov> trilinos;
  if (s.solver == LinearSolver::trilinos_ilu || s.solver == LinearSolver::trilinos_amg)
    trilinos = std::make_unique<TrilinosKrylov>(s.solver == LinearSolver::trilinos_ilu
                                                    ? TrilinosPreconditioner::ilu
                                                    : TrilinosPreconditioner::amg);
  std::unique_ptr<BlockSchurKrylov> block;
  if (block_solver && !keep) block = make_block_solver(beta0);
  Eigen::SparseMatrix<double> a_mat;
  Eigen::VectorXd b, x = Eigen::VectorXd::Zero(n * nf + (mean_zero_ ? 1 : 0));
  int used = -1;
  last_krylov_iterations_ = 0;
  // x = A^-1 b with the factorization or preconditioner computed last (x: the guess)
  auto solve = [&](const Eigen::VectorXd& rhs, Eigen::VectorXd& sol) {
    if (s.solver == LinearSolver::direct)
      sol = lu.solve(rhs);
    else if (trilinos)
      trilinos->solve(rhs, sol);
    else if (block)
      last_krylov_iterations_ += block->solve(rhs, sol);
    else
      sol = krylov.solveWithGuess(rhs, sol);
  };
  for (int it = 0; it < s.max_iterations; ++it) {
    // (a kept Stokes matrix needs neither tau nor u' of the iterate: its b is the BDF history)
    if (!keep) update_fine_scale(history, beta0);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < dim; ++c) x[i * nf + c] = u[c][i];
      x[i * nf + dim] = p[i];
    }
    // defect correction with the last LU: x += LU^-1 (b - A(x) x), A(x) the current Oseen matrix
    const bool newton = !linear && s.newton_after >= 0 && it >= s.newton_after;
    const bool reuse = !newton && !linear && it > 0 && s.solver == LinearSolver::direct &&
                       s.refactorization_interval > 1 && it % s.refactorization_interval != 0;
    if (keep) {
      // tau of a Stokes run does not change: the matrix is factorized once (and kept), a step
      // needs only its right-hand side
      prepare_stokes(slot);
      right_hand_side(history, b);
      stokes_solve(slot, b, x);
    } else if (reuse) {
      Eigen::SparseMatrix<double> current;
      assemble(history, beta0, current, b);
      const Eigen::VectorXd defect = b - current * x;
      x += lu.solve(defect);
    } else if (linear && it > 0) {
      // Stokes with an iterative solver: its matrix and preconditioner of the first iteration
      // serve, the iteration needs only the right-hand side
      right_hand_side(history, b);
      solve(b, x);
    } else {
      assemble(history, beta0, a_mat, b, newton);
      if (s.solver == LinearSolver::direct) {
        if (it == 0) lu.analyzePattern(a_mat);
        lu.factorize(a_mat);
        if (lu.info() != Eigen::Success) throw std::runtime_error(umfpack_failure(lu, a_mat));
      } else if (trilinos) {
        trilinos->compute(a_mat);
      } else if (block) {
        block->compute(a_mat);
      } else {
        krylov.preconditioner().setDroptol(1e-5);
        krylov.preconditioner().setFillfactor(20);
        krylov.setTolerance(1e-11);
        krylov.compute(a_mat);
      }
      solve(b, x);
    }
    double change = 0, scale = 1e-300;
    const double w = linear ? 1.0 : s.relaxation;
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < dim; ++c) {
        change = std::max(change, std::abs(x[i * nf + c] - u[c][i]));
        scale = std::max(scale, std::abs(x[i * nf + c]));
        u[c][i] += w * (x[i * nf + c] - u[c][i]);
      }
      p[i] += w * (x[i * nf + dim] - p[i]);
    }
    if (!x.allFinite()) throw std::runtime_error("VMS flow: non-finite solution");
    // a kept Stokes matrix: the step's one linear system is solved (to the LU's rounding, or to
    // the block solver's 1e-10 residual, from which a second solve would take no iteration)
    if (change <= s.tolerance * scale || keep) {
      used = it + 1;
      break;
    }
  }
  update_fine_scale(history, beta0);
  if (!steady) {
    u_old_ = u_n;
    time += s.dt;
  }
  ++steps;
  return used;
}

template <int dim>
std::unique_ptr<BlockSchurKrylov> VmsFlow<dim>::make_block_solver(double beta0) const {
  BlockSolverSettings bs;
  bs.viscosity = settings_.viscosity;
  bs.mass = settings_.dt > 0 ? settings_.density * beta0 / settings_.dt : 0.0;
  // measured (docs/meshfree.md §5): SIMPLE's S~ is right where the mass term dominates A (the
  // time steps of the moving-grain scene: 12-20 FGMRES iterations) and fails on the steady
  // problem (the long waves: no convergence on the sphere array at 12 nodes per diameter), where
  // the viscous correction converges (39, 94, 923 iterations at 8, 12, 16 per diameter) and the
  // least-squares commutator, the default, stays bounded (17, 36, 42)
  bs.schur = settings_.dt > 0 ? SchurApproximation::simple : settings_.steady_schur;
  // the zero-mean multiplier: the block preconditioner pins S~ at the first pore node
  int pin = -1;
  for (std::size_t i = 0; i < cloud_.size() && pin < 0 && mean_zero_; ++i)
    if (cloud_.kind[i] == NodeKind::pore) pin = static_cast<int>(i);
  return std::make_unique<BlockSchurKrylov>(dim, static_cast<int>(cloud_.size()),
                                            mean_zero_ ? 1 : 0, pin, bs);
}

template <int dim> void VmsFlow<dim>::prepare_stokes(int k) {
  if (stokes_slot_valid(k)) return;
  // update_fine_scale sets tau for this beta0 (and u', r_h: put back, the state is not changed)
  const double beta0 = k == 0 ? 1.0 : 1.5;
  const Eigen::VectorXd tau_kept = tau;
  const auto fine_kept = fine_scale, residual_kept = residual_;
  std::array<Eigen::VectorXd, dim> zero;
  for (int c = 0; c < dim; ++c)
    zero[c] = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(cloud_.size()));
  Eigen::VectorXd unused;
  update_fine_scale(zero, beta0);
  assemble(zero, beta0, stokes_matrix_[k], unused);
  tau = tau_kept;
  fine_scale = fine_kept;
  residual_ = residual_kept;
  stokes_lu_[k].reset();
  stokes_block_[k].reset();
  if (settings_.solver == LinearSolver::trilinos_block) {
    stokes_block_[k] = make_block_solver(beta0);
    stokes_block_[k]->compute(stokes_matrix_[k]);
  } else {
    stokes_lu_[k] = std::make_unique<Eigen::UmfPackLU<Eigen::SparseMatrix<double>>>();
    stokes_lu_[k]->analyzePattern(stokes_matrix_[k]);
    stokes_lu_[k]->factorize(stokes_matrix_[k]);
    if (stokes_lu_[k]->info() != Eigen::Success)
      throw std::runtime_error(umfpack_failure(*stokes_lu_[k], stokes_matrix_[k]));
  }
  stokes_dt_[k] = settings_.dt;
}

template <int dim>
void VmsFlow<dim>::stokes_solve(int k, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                double tolerance) {
  if (stokes_block_[k])
    last_krylov_iterations_ += stokes_block_[k]->solve(b, x, tolerance);
  else
    x = stokes_lu_[k]->solve(b);
}

template <int dim>
double VmsFlow<dim>::perturbation_growth(int steps, int window, unsigned seed,
                                         Eigen::VectorXd* mode) {
  const auto& s = settings_;
  if (s.model != FlowModel::stokes || !(s.dt > 0) ||
      (s.solver != LinearSolver::direct && s.solver != LinearSolver::trilinos_block))
    throw std::logic_error(
        "VmsFlow::perturbation_growth: unsteady Stokes, direct or block solver only");
  if (!(window > 0 && window < steps))
    throw std::logic_error("VmsFlow::perturbation_growth: need 0 < window < steps");
  const int n = static_cast<int>(cloud_.size()), nf = dim + 1;
  // the step matrices of BDF1 and BDF2 (for Stokes they depend on dt and beta0 only, tau too),
  // factorized into the slots that the next advance() steps use
  std::array<Eigen::VectorXd, dim> zero;
  for (int c = 0; c < dim; ++c) zero[c] = Eigen::VectorXd::Zero(n);
  prepare_stokes(0);
  prepare_stokes(1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::array<Eigen::VectorXd, dim> un = zero, uold = zero;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < dim; ++c)
      if (cloud_.kind[i] == NodeKind::pore) un[c][i] = normal(rng);
  std::vector<double> norms;
  const double scale = s.density / s.dt;
  // The block solver stops at 1e-6 of the right-hand side instead of 1e-10 (and starts from the
  // step before): measured on the 240-grain settled bed, 529 FGMRES iterations for the 60 steps
  // instead of 917 (1e-8: 712; the warm start alone saves 2 %), and the growth over the window
  // as with the direct solver to 7e-6 on a decaying cloud and 2.6e-3 on a growing one (x17.6;
  // meshfree_block_solver_test), far inside the gap that the check decides on (stable clouds
  // x0.80-0.88, growing ones above x1.8 over the window, docs/meshfree.md §7b)
  constexpr double check_tolerance = 1e-6;
  last_krylov_iterations_ = 0;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(stokes_matrix_[0].rows());
  for (int k = 0; k < steps; ++k) {
    // homogeneous right-hand side: rho/dt times the BDF history at the pore momentum rows, zero
    // boundary velocities, pressures and body force
    Eigen::VectorXd b = Eigen::VectorXd::Zero(stokes_matrix_[0].rows());
    for (int i = 0; i < n; ++i)
      if (cloud_.kind[i] == NodeKind::pore)
        for (int c = 0; c < dim; ++c)
          b[i * nf + c] = scale * (k == 0 ? un[c][i] : 2 * un[c][i] - 0.5 * uold[c][i]);
    stokes_solve(k == 0 ? 0 : 1, b, x, check_tolerance);
    uold = un;
    double n2 = 0;
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < dim; ++c) {
        un[c][i] = x[i * nf + c];
        if (cloud_.kind[i] == NodeKind::pore) n2 += un[c][i] * un[c][i];
      }
    norms.push_back(std::sqrt(n2));
  }
  if (mode) { // |u| of the last step per node, over its largest
    *mode = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < dim; ++c) (*mode)[i] += un[c][i] * un[c][i];
    *mode = mode->cwiseSqrt() / std::max(mode->cwiseSqrt().maxCoeff(), 1e-300);
  }
  return norms[steps - 1] / norms[steps - 1 - window];
}

template <int dim> double VmsFlow<dim>::stokes_growth_rate() const {
  const int n = static_cast<int>(cloud_.size()), nf = dim + 1;
  // a copy with the Stokes settings of the steady problem: its tau (dt = 0) and matrix
  VmsFlow<dim> stokes(cloud_, ops_, settings_);
  stokes.settings_.model = FlowModel::stokes;
  stokes.settings_.dt = 0;
  stokes.grains = grains;
  std::array<Eigen::VectorXd, dim> zero;
  for (int c = 0; c < dim; ++c) zero[c] = Eigen::VectorXd::Zero(n);
  stokes.update_fine_scale(zero, 1.0);
  Eigen::SparseMatrix<double> a_mat;
  Eigen::VectorXd unused;
  stokes.assemble(zero, 1.0, a_mat, unused);
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu(a_mat);
  if (lu.info() != Eigen::Success) throw std::runtime_error(umfpack_failure(lu, a_mat));
  // B = P A^-1 M P^T on the pore velocities P (M = rho there): B x = x / lambda
  std::vector<int> dofs;
  for (int i = 0; i < n; ++i)
    if (cloud_.kind[i] == NodeKind::pore)
      for (int c = 0; c < dim; ++c) dofs.push_back(i * nf + c);
  const int m = static_cast<int>(dofs.size());
  Eigen::MatrixXd b(m, m);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(a_mat.rows());
  for (int j = 0; j < m; ++j) {
    e[dofs[j]] = settings_.density;
    const Eigen::VectorXd x = lu.solve(e);
    e[dofs[j]] = 0;
    for (int i = 0; i < m; ++i) b(i, j) = x[dofs[i]];
  }
  const Eigen::VectorXcd mu_eig = Eigen::EigenSolver<Eigen::MatrixXd>(b, false).eigenvalues();
  double fastest = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) fastest = std::max(fastest, -(1.0 / mu_eig[i]).real());
  const double h = cloud_.spacing(), nu = settings_.viscosity / settings_.density;
  return fastest * h * h / nu;
}

template class VmsFlow<2>;
template class VmsFlow<3>;

} // namespace airgrain::meshfree
