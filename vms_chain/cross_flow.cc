#include "vms_chain/cross_flow.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/block_sparsity_pattern.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_block_sparse_matrix.h>
#include <deal.II/lac/trilinos_parallel_block_vector.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <fstream>

#include "analysis/plot.h"
#include "core/series_csv.h"

namespace airgrain::chain {

using namespace dealii;
using BlockVec = TrilinosWrappers::MPI::BlockVector;

namespace {

// The block upper-triangular preconditioner P^-1 of the saddle-point system
// [[A, B^T], [B, 0]]: y_p = S^-1 x_p with S = -B A^-1 B^T ≈ -M_p / mu (steady) or, for the
// time-dependent system, S^-1 ≈ -(mu M_p^-1 + rho alpha L_p^-1) (Cahouet & Chabard 1988), then
// y_u = A^-1 (x_u - B^T y_p), A^-1 one AMG V-cycle, M_p^-1 one ILU application, L_p^-1 one AMG
// V-cycle (all fixed linear operators, so FGMRES sees a constant preconditioner).
struct BlockPreconditioner {
  const TrilinosWrappers::SparseMatrix* bt;
  const TrilinosWrappers::PreconditionAMG* a_inv;
  const TrilinosWrappers::PreconditionILU* mp_inv;
  double mu;
  const TrilinosWrappers::PreconditionAMG* lp_inv = nullptr; // time-dependent only
  double rho_alpha = 0;                                      // rho alpha [kg/(m^3 s)]
  mutable TrilinosWrappers::MPI::Vector tmp, tmp_p;
  void vmult(BlockVec& dst, const BlockVec& src) const {
    mp_inv->vmult(dst.block(1), src.block(1));
    dst.block(1) *= -mu;
    if (lp_inv) {
      tmp_p.reinit(src.block(1), true);
      lp_inv->vmult(tmp_p, src.block(1));
      dst.block(1).add(-rho_alpha, tmp_p);
    }
    tmp.reinit(src.block(0), true);
    bt->vmult(tmp, dst.block(1));
    tmp.sadd(-1.0, 1.0, src.block(0));
    a_inv->vmult(dst.block(0), tmp);
  }
};

// What one linear system is linearized about: the advecting velocity w (nullptr: Stokes), Newton
// terms, the load factor and, for a time step, the BDF coefficient alpha [1/s] with the history
// h [m/s^2] (du/dt ≈ alpha u - h) and the SUPG switch.
struct Linearization {
  const BlockVec* w = nullptr;
  bool newton = false;
  double load = 1;
  double alpha = 0;
  const BlockVec* history = nullptr;
  double time_step = 0;
  bool supg = false;
  // pseudo-transient steady solve: tau of the steady flow (no (2/dt)^2 term), so that the
  // converged state does not depend on the pseudo time step
  bool steady_tau = false;
  // > 0 (pseudo-transient, inexact Newton): FGMRES stops when the residual of the linear system
  // falls below this times its value at the initial guess (the steady residual), or below
  // `residual_floor`, not at the default relative tolerance on the right-hand side
  double residual_reduction = 0, residual_floor = 0;
};

// Eq. of the header: h_K = (6|K|/pi)^(1/3) / degree, the P2 velocity's length scale.
double cell_length(double volume) {
  return 0.5 * std::cbrt(6 * volume / M_PI);
}

} // namespace

struct CrossFlow::Impl {
  CrossFlowSettings s;
  Triangulation<3> tria;
  FESystem<3> fe{FE_SimplexP<3>(2), 3, FE_SimplexP<3>(1), 1};
  MappingFE<3> mapping{FE_SimplexP<3>(1)};
  DoFHandler<3> dof{tria};
  AffineConstraints<double> constraints;
  TrilinosWrappers::BlockSparseMatrix matrix, mass, laplace; // laplace: L_p (bdf2)
  AffineConstraints<double> pressure_constraints;     // p = 0 on the traction boundaries (L_p)
  TrilinosWrappers::PreconditionAMG laplace_amg, amg; // L_p; the velocity block
  TrilinosWrappers::PreconditionILU mass_ilu;
  bool mass_ready = false, amg_built = false;
  unsigned amg_age = 0, amg_base_iterations = 0, last_iterations = 0;
  static constexpr unsigned amg_reuse_steps = 20;
  Linearization current;       // of the last solve (for the reactions)
  BlockVec advection, history; // w and h of the current time step
  double last_courant = 0;
  // cell dof of velocity component c of scalar P2 shape function a, of pressure shape function k
  std::array<std::array<unsigned, 10>, 3> u_dof{};
  std::array<unsigned, 4> p_dof{};
  std::vector<int> dof_owner; // find_dof_owners()
  // the velocity shape functions' second derivatives (SUPG), at one point of the cell
  mutable FEValues<3> hessian_values{mapping, fe, QGaussSimplex<3>(1), update_hessians};
  // The cell systems of the cells with a bead or wall dof, kept by a time step's assembly for its
  // reactions (forces()): slot of an active cell (-1: none), the kept k and f; valid while
  // `current` is the linearization they were assembled with.
  std::vector<int> reaction_slot;
  std::vector<FullMatrix<double>> kept_k;
  std::vector<Vector<double>> kept_f;
  bool kept_valid = false;
  double amg_alpha = 0; // the BDF coefficient of the matrix the AMG was built from
  BlockVec solution, rhs;
  std::vector<IndexSet> partition;
  CrossFlowResult result;
  CrossFlowMeshInfo mesh;
  const FEValuesExtractors::Vector vel{0};
  const FEValuesExtractors::Scalar pre{3};

  explicit Impl(const CrossFlowSettings& settings) : s(settings) {
    for (unsigned i = 0; i < fe.n_dofs_per_cell(); ++i) {
      const auto [c, a] = fe.system_to_component_index(i);
      if (c < 3)
        u_dof[c][a] = i;
      else
        p_dof[a] = i;
    }
  }

  unsigned n_beads() const { return unsigned(s.geometry.centres.size()); }
  // the time-dependent solve, or the pseudo-transient steady one (their systems have a mass term
  // and the Cahouet–Chabard Schur part)
  bool uses_time_steps() const {
    return s.time_scheme == CrossFlowTimeScheme::bdf2 ||
           (!s.stokes && s.steady_method == CrossFlowSteadyMethod::pseudo_transient);
  }

  void setup() {
    mesh = make_cross_flow_mesh(s.geometry, tria);
    dof.distribute_dofs(fe);
    DoFRenumbering::Cuthill_McKee(dof);
    DoFRenumbering::component_wise(dof, std::vector<unsigned>{0, 0, 0, 1});
    const std::vector<types::global_dof_index> n =
        DoFTools::count_dofs_per_fe_block(dof, {0, 0, 0, 1});
    partition = {complete_index_set(n[0]), complete_index_set(n[1])};

    constraints.clear();
    const ComponentMask all(4, true);
    ComponentMask ux(4, false), uy(4, false), uz(4, false), u(4, false);
    ux.set(0, true), uy.set(1, true), uz.set(2, true);
    for (unsigned c = 0; c < 3; ++c) u.set(c, true);
    ComponentMask uxz = ux;
    uxz.set(2, true);
    const Functions::ZeroFunction<3> zero(4);
    for (unsigned b = 0; b < n_beads(); ++b)
      VectorTools::interpolate_boundary_values(mapping, dof, types::boundary_id(b), zero,
                                               constraints, u);
    if (s.drive == CrossFlowDrive::uniform_stream) {
      Vector<double> v(4);
      v[1] = s.stream_velocity;
      const Functions::ConstantFunction<3> stream(v);
      for (const unsigned id : {cross_flow_inlet, cross_flow_side_wall, cross_flow_end_wall})
        VectorTools::interpolate_boundary_values(mapping, dof, types::boundary_id(id), stream,
                                                 constraints, u);
    } else {
      for (const unsigned id : {cross_flow_inlet, cross_flow_outlet})
        VectorTools::interpolate_boundary_values(mapping, dof, types::boundary_id(id), zero,
                                                 constraints, uxz);
      VectorTools::interpolate_boundary_values(mapping, dof, cross_flow_side_wall, zero,
                                               constraints, s.slip_side_walls ? uz : u);
      VectorTools::interpolate_boundary_values(mapping, dof, cross_flow_end_wall, zero, constraints,
                                               s.slip_end_walls ? ux : u);
    }
    constraints.close();

    BlockDynamicSparsityPattern dsp(n, n);
    Table<2, DoFTools::Coupling> coupling(4, 4);
    for (unsigned i = 0; i < 4; ++i)
      for (unsigned j = 0; j < 4; ++j)
        coupling[i][j] = (i == 3 && j == 3) ? DoFTools::none : DoFTools::always;
    DoFTools::make_sparsity_pattern(dof, coupling, dsp, constraints, false);
    matrix.reinit(dsp);
    BlockDynamicSparsityPattern msp(n, n);
    for (unsigned i = 0; i < 4; ++i)
      for (unsigned j = 0; j < 4; ++j)
        coupling[i][j] = (i == 3 && j == 3) ? DoFTools::always : DoFTools::none;
    DoFTools::make_sparsity_pattern(dof, coupling, msp, constraints, false);
    mass.reinit(msp);
    if (uses_time_steps()) {
      ComponentMask pm(4, false);
      pm.set(3, true);
      pressure_constraints.clear();
      const std::vector<types::boundary_id> traction =
          s.drive == CrossFlowDrive::uniform_stream
              ? std::vector<types::boundary_id>{cross_flow_outlet}
              : std::vector<types::boundary_id>{cross_flow_inlet, cross_flow_outlet};
      for (const auto i :
           DoFTools::extract_boundary_dofs(dof, pm, {traction.begin(), traction.end()}))
        pressure_constraints.add_line(i);
      pressure_constraints.close();
      laplace.reinit(msp);
      assemble_pressure_laplacian();
    }
    solution.reinit(partition, MPI_COMM_SELF);
    rhs.reinit(partition, MPI_COMM_SELF);
    result.n_cells = tria.n_active_cells();
    result.n_dofs = dof.n_dofs();
    result.mesh_seconds = mesh.mesh_seconds;
  }

  // beta of the inflow face term (beta rho/2)|min(w·n,0)| u·v on boundary `id` (header): the
  // outlet's backflow stabilization, 1 on the inlet when p_in is the total pressure, else 0.
  double inflow_face_beta(unsigned id) const {
    if (id == cross_flow_outlet) return s.backflow_stabilization;
    if (id == cross_flow_inlet && s.inlet_total_pressure &&
        s.drive == CrossFlowDrive::pressure_drop)
      return 1.0;
    return 0.0;
  }

  // The cell matrix and right-hand side of the Oseen system linearized as `lin` says (advection
  // velocity w at the quadrature points, zero for Stokes; the time-step terms and SUPG); pressure
  // mass matrix in `mp`.
  void cell_system(const typename DoFHandler<3>::active_cell_iterator& cell, FEValues<3>& fv,
                   FEFaceValues<3>& ffv, const Linearization& lin, FullMatrix<double>& k,
                   Vector<double>& f, FullMatrix<double>* mp) const {
    const unsigned nq = fv.n_quadrature_points;
    const BlockVec* w = lin.w;
    const bool newton = lin.newton, unsteady = lin.history != nullptr;
    fv.reinit(cell);
    k = 0, f = 0;
    if (mp) *mp = 0;
    // Every shape function of the Taylor–Hood system is primitive: velocity dof (c, a) is
    // phi_a e_c (scalar P2 phi_a, gradient g_a; dof index u_dof[c][a]), pressure dof k is the
    // scalar P1 psi_k (p_dof[k]). The forms in components, test (c, a), trial (d, b):
    //   2 mu eps(phi_b e_d):eps(phi_a e_c) = mu (g_a·g_b delta_cd + g_a[d] g_b[c]),
    //   div(phi_b e_d) = g_b[d],  (w·∇)(phi_b e_d)·(phi_a e_c) = delta_cd (w·g_b) phi_a,
    //   ((phi_b e_d)·∇)w·(phi_a e_c) = (∇w)[c][d] phi_b phi_a,
    // so the scalar products are formed once per pair (a, b) and spread over the 3 x 3 components.
    constexpr unsigned nu_s = 10, np_s = 4; // P2 and P1 shape functions of a tetrahedron
    std::vector<Tensor<1, 3>> wq(nq), hq(nq);
    std::vector<Tensor<2, 3>> gwq(nq);
    std::array<double, nu_s> va, wga, ta, lap;
    std::array<Tensor<1, 3>, nu_s> ga;
    std::array<Tensor<2, 3>, nu_s> hess; // SUPG: second derivatives of phi_b
    std::array<double, np_s> vp;
    std::array<Tensor<1, 3>, np_s> gp;
    if (w) fv[vel].get_function_values(*w, wq);
    if (w && newton) fv[vel].get_function_gradients(*w, gwq);
    // Temam's skew-symmetric form (time steps): + (rho/2)(div w) u·v (header)
    const bool skew = w && unsteady && s.skew_symmetric_advection;
    std::vector<double> divw(nq, 0.0);
    if (skew) fv[vel].get_function_divergences(*w, divw);
    if (unsteady) fv[vel].get_function_values(*lin.history, hq);
    const double mu = s.viscosity, rho = s.density, alpha = lin.alpha;
    const bool supg = lin.supg && w && unsteady;
    const double hk = cell_length(cell->measure()), nu = mu / rho;
    // P2 on an affine (P1-mapped) cell: the second derivatives are constant, one point suffices
    if (supg) {
      hessian_values.reinit(cell);
      for (unsigned b = 0; b < nu_s; ++b) {
        hess[b] = hessian_values.shape_hessian_component(u_dof[0][b], 0, 0);
        lap[b] = trace(hess[b]);
      }
    }
    for (unsigned iq = 0; iq < nq; ++iq) {
      const double dx = fv.JxW(iq);
      // SUPG (header): tau (w·∇v)·[rho (alpha u - h) + rho (w·∇)u - div(2 mu eps(u)) + ∇p]
      double tau = 0;
      if (supg) {
        const double wn = wq[iq].norm();
        const double t_dt = lin.steady_tau ? 0.0 : 2 / lin.time_step, t_adv = 2 * wn / hk,
                     t_vis = 4 * nu / (hk * hk);
        tau = 1 / std::sqrt(t_dt * t_dt + t_adv * t_adv + 9 * t_vis * t_vis);
      }
      for (unsigned a = 0; a < nu_s; ++a) {
        va[a] = fv.shape_value_component(u_dof[0][a], iq, 0);
        ga[a] = fv.shape_grad_component(u_dof[0][a], iq, 0);
        wga[a] = w ? wq[iq] * ga[a] : 0.0;
        ta[a] = va[a] + tau * wga[a]; // the test function's weight: phi_a + tau (w·∇)phi_a
      }
      for (unsigned kk = 0; kk < np_s; ++kk) {
        vp[kk] = fv.shape_value_component(p_dof[kk], iq, 3);
        if (supg) gp[kk] = fv.shape_grad_component(p_dof[kk], iq, 3);
      }
      const Tensor<2, 3> nw = newton ? rho * gwq[iq] : Tensor<2, 3>();
      // right-hand side: Newton rho (w·∇)w, the time step's rho h (with SUPG's tau (w·∇v)·)
      Tensor<1, 3> rhs_q;
      if (newton) rhs_q += nw * wq[iq];
      const Tensor<1, 3> hist_q = unsteady ? rho * hq[iq] : Tensor<1, 3>();
      for (unsigned a = 0; a < nu_s; ++a) {
        for (unsigned c = 0; c < 3; ++c)
          f(u_dof[c][a]) += (rhs_q[c] * va[a] + hist_q[c] * ta[a]) * dx;
        for (unsigned b = 0; b < nu_s; ++b) {
          // the component-diagonal part: viscous g_a·g_b, rho (alpha phi_b + (w·∇)phi_b) tested
          // with phi_a + tau (w·∇)phi_a, SUPG's -mu Δphi_b
          double diag = mu * (ga[a] * ga[b]) + rho * (alpha * va[b] + wga[b]) * ta[a];
          if (skew) diag += 0.5 * rho * divw[iq] * va[a] * va[b];
          const double sv = supg ? tau * wga[a] * mu : 0.0; // SUPG weight of -mu D^2 phi_b
          diag -= sv * lap[b];
          const double vv = va[a] * va[b];
          for (unsigned c = 0; c < 3; ++c) {
            const unsigned i = u_dof[c][a];
            for (unsigned d = 0; d < 3; ++d) {
              double val = mu * ga[a][d] * ga[b][c] + nw[c][d] * vv;
              if (supg) val -= sv * hess[b][c][d]; // -mu ∇ div(phi_b e_d), component c
              if (c == d) val += diag;
              k(i, u_dof[d][b]) += val * dx;
            }
          }
        }
        // -p div v (+ SUPG's tau (w·∇)v·∇p)
        for (unsigned kk = 0; kk < np_s; ++kk)
          for (unsigned c = 0; c < 3; ++c)
            k(u_dof[c][a], p_dof[kk]) +=
                (-vp[kk] * ga[a][c] + (supg ? tau * wga[a] * gp[kk][c] : 0.0)) * dx;
      }
      // continuity rows -psi_k div u, and the pressure mass matrix
      for (unsigned kk = 0; kk < np_s; ++kk) {
        for (unsigned b = 0; b < nu_s; ++b)
          for (unsigned d = 0; d < 3; ++d) k(p_dof[kk], u_dof[d][b]) -= vp[kk] * ga[b][d] * dx;
        if (mp)
          for (unsigned l = 0; l < np_s; ++l) (*mp)(p_dof[kk], p_dof[l]) += vp[kk] * vp[l] * dx;
      }
    }
    if (!cell->at_boundary()) return;
    const double load = lin.load;
    const unsigned nd = fe.n_dofs_per_cell();
    std::vector<Tensor<1, 3>> wf(ffv.n_quadrature_points);
    for (const unsigned fi : cell->face_indices()) {
      if (!cell->face(fi)->at_boundary()) continue;
      const unsigned id = cell->face(fi)->boundary_id();
      if (id == cross_flow_inlet && s.drive == CrossFlowDrive::pressure_drop) {
        ffv.reinit(cell, fi);
        for (unsigned iq = 0; iq < ffv.n_quadrature_points; ++iq)
          for (unsigned i = 0; i < nd; ++i)
            f(i) += load * s.inlet_pressure * ffv[vel].value(i, iq)[1] * ffv.JxW(iq);
      }
      const double b_face = inflow_face_beta(id);
      if (b_face > 0 && w) {
        // backflow stabilization (header): (beta rho / 2) |min(w·n, 0)| u·v on the outlet
        ffv.reinit(cell, fi);
        ffv[vel].get_function_values(*w, wf);
        for (unsigned iq = 0; iq < ffv.n_quadrature_points; ++iq) {
          const double wn = wf[iq] * ffv.normal_vector(iq);
          if (wn >= 0) continue;
          const double coef = -0.5 * b_face * rho * wn * ffv.JxW(iq);
          for (unsigned a = 0; a < 10; ++a) {
            const double va_f = ffv.shape_value_component(u_dof[0][a], iq, 0);
            if (va_f == 0) continue;
            for (unsigned b = 0; b < 10; ++b) {
              const double m = coef * va_f * ffv.shape_value_component(u_dof[0][b], iq, 0);
              for (unsigned c = 0; c < 3; ++c) k(u_dof[c][a], u_dof[c][b]) += m;
            }
          }
        }
      }
    }
  }

  // L_p: ∫ ∇q_i·∇q_j dV with p = 0 on the traction boundaries (the Cahouet–Chabard Schur part).
  void assemble_pressure_laplacian() {
    laplace = 0;
    const QGaussSimplex<3> quad(2);
    FEValues<3> fv(mapping, fe, quad, update_gradients | update_JxW_values);
    const unsigned nd = fe.n_dofs_per_cell();
    FullMatrix<double> lp(nd, nd);
    std::vector<types::global_dof_index> idx(nd);
    for (const auto& cell : dof.active_cell_iterators()) {
      fv.reinit(cell);
      lp = 0;
      for (unsigned iq = 0; iq < quad.size(); ++iq)
        for (unsigned i = 0; i < nd; ++i)
          for (unsigned j = 0; j < nd; ++j)
            lp(i, j) += fv[pre].gradient(i, iq) * fv[pre].gradient(j, iq) * fv.JxW(iq);
      cell->get_dof_indices(idx);
      pressure_constraints.distribute_local_to_global(lp, idx, laplace);
    }
    laplace.compress(VectorOperation::add);
    TrilinosWrappers::PreconditionAMG::AdditionalData ad;
    ad.elliptic = true;
    ad.smoother_sweeps = 2;
    laplace_amg.initialize(laplace.block(1, 1), ad);
  }

  void build_velocity_amg(const Linearization& lin) {
    TrilinosWrappers::PreconditionAMG::AdditionalData ad;
    std::vector<std::vector<bool>> modes;
    ComponentMask u(4, false);
    for (unsigned c = 0; c < 3; ++c) u.set(c, true);
    DoFTools::extract_constant_modes(dof, u, modes);
    ad.constant_modes = modes;
    // advection-dominated time steps: ML's non-symmetric smoothed aggregation
    ad.elliptic = !(lin.w && lin.history);
    ad.higher_order_elements = true;
    ad.smoother_sweeps = 2;
    ad.aggregation_threshold = 0.02;
    amg.initialize(matrix.block(0, 0), ad);
    amg_built = true;
    amg_alpha = lin.alpha;
    amg_age = 0;
    amg_base_iterations = 0; // set by the first solve with it
    ++result.amg_builds;
  }

  // `residual`: when given, ||K x0 - f|| over the unconstrained rows of the assembled system at
  // the initial guess x0 (pseudo-transient steps: the steady residual of x0, header).
  unsigned assemble_and_solve(const Linearization& lin, const BlockVec* guess = nullptr,
                              double* residual = nullptr) {
    const BlockVec* w = lin.w;
    current = lin;
    // the pressure mass matrix and its ILU do not change: assembled with the first system
    const bool with_mass = !mass_ready;
    const auto t_start = std::chrono::steady_clock::now();
    matrix = 0, rhs = 0;
    const QGaussSimplex<3> quad(3);
    const QGaussSimplex<2> fquad(3);
    FEValues<3> fv(mapping, fe, quad, update_values | update_gradients | update_JxW_values);
    FEFaceValues<3> ffv(mapping, fe, fquad,
                        update_values | update_JxW_values | update_normal_vectors);
    const unsigned nd = fe.n_dofs_per_cell();
    FullMatrix<double> k(nd, nd), mp(nd, nd);
    Vector<double> f(nd);
    std::vector<types::global_dof_index> idx(nd);
    // a time step keeps the cell systems its reactions need (the steady solve's reactions use
    // the Picard form about the converged u, a different system)
    kept_valid = lin.history != nullptr;
    if (kept_valid && reaction_slot.empty()) find_reaction_cells();
    for (const auto& cell : dof.active_cell_iterators()) {
      cell_system(cell, fv, ffv, lin, k, f, with_mass ? &mp : nullptr);
      cell->get_dof_indices(idx);
      if (kept_valid && reaction_slot[cell->active_cell_index()] >= 0) {
        const int slot = reaction_slot[cell->active_cell_index()];
        kept_k[slot] = k, kept_f[slot] = f;
      }
      constraints.distribute_local_to_global(k, f, idx, matrix, rhs);
      if (with_mass) constraints.distribute_local_to_global(mp, idx, mass);
    }
    matrix.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);
    if (with_mass) {
      mass.compress(VectorOperation::add);
      mass_ilu.initialize(mass.block(1, 1));
      mass_ready = true;
    }

    // The AMG hierarchy of the velocity block: rebuilt for every steady solve; in a time-dependent
    // solve kept while FGMRES needs at most 1.5 x (+5) the iterations of the step that built it,
    // and at most amg_reuse_steps steps (the block changes with w only; a stale hierarchy is still
    // a fixed linear operator, so FGMRES stays exact, only slower).
    const bool reuse = lin.history && amg_built && amg_age < amg_reuse_steps &&
                       lin.alpha == amg_alpha && last_iterations <= 1.5 * amg_base_iterations + 5;
    const auto t_assembled = std::chrono::steady_clock::now();
    if (!reuse) build_velocity_amg(lin);
    ++amg_age;
    const auto t_amg = std::chrono::steady_clock::now();
    BlockPreconditioner prec{&matrix.block(0, 1), &amg, &mass_ilu, s.viscosity};
    if (lin.history) prec.lp_inv = &laplace_amg, prec.rho_alpha = s.density * lin.alpha;

    BlockVec x(partition, MPI_COMM_SELF);
    if (guess)
      x = *guess;
    else if (w)
      x = *w;
    constraints.set_zero(x);
    double r_guess = 0;
    if (residual || lin.residual_reduction > 0) {
      BlockVec r(partition, MPI_COMM_SELF);
      matrix.vmult(r, x);
      r -= rhs;
      constraints.set_zero(r);
      r_guess = r.l2_norm();
      if (residual) *residual = r_guess;
    }
    // Every nonlinear (Picard/Newton) step and every time step is solved to max(linear_tolerance,
    // nonlinear_linear_tolerance): the iteration, or the time discretization error, is larger; the
    // steady Stokes solve uses linear_tolerance.
    const double tol = w || lin.history ? std::max(s.linear_tolerance, s.nonlinear_linear_tolerance)
                                        : s.linear_tolerance;
    SolverControl control(s.max_linear_iterations,
                          lin.residual_reduction > 0
                              ? std::max(lin.residual_reduction * r_guess, lin.residual_floor)
                              : tol * rhs.l2_norm());
    SolverFGMRES<BlockVec> gmres(control, SolverFGMRES<BlockVec>::AdditionalData(150));
    const BlockVec x0 = x;
    try {
      gmres.solve(matrix, x, rhs, prec); // throws SolverControl::NoConvergence
    } catch (const SolverControl::NoConvergence&) {
      if (!reuse) throw;
      // the kept hierarchy was too stale: once more with a fresh one
      build_velocity_amg(lin);
      amg_age = 1;
      x = x0;
      gmres.solve(matrix, x, rhs, prec);
    }
    constraints.distribute(x);
    solution = x;
    const auto t_end = std::chrono::steady_clock::now();
    const auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    result.assembly_seconds += sec(t_start, t_assembled);
    result.amg_seconds += sec(t_assembled, t_amg);
    result.krylov_seconds += sec(t_amg, t_end);
    last_iterations = control.last_step();
    if (amg_base_iterations == 0) amg_base_iterations = std::max(1u, last_iterations);
    return last_iterations;
  }

  // Velocity dofs on the bead and wall surfaces: dof_owner[i] = the bead, -1 for the walls, -2
  // for none (a dof on the edge between two beads' patches goes to the first; the sum over the
  // beads is unaffected).
  void find_dof_owners() {
    dof_owner.assign(dof.n_dofs(), -2);
    ComponentMask u(4, false);
    for (unsigned c = 0; c < 3; ++c) u.set(c, true);
    const auto mark = [&](const std::set<types::boundary_id>& ids, int owner) {
      for (const auto i : DoFTools::extract_boundary_dofs(dof, u, ids))
        if (dof_owner[i] == -2) dof_owner[i] = owner;
    };
    for (unsigned b = 0; b < n_beads(); ++b) mark({types::boundary_id(b)}, int(b));
    mark({types::boundary_id(cross_flow_side_wall), types::boundary_id(cross_flow_end_wall)}, -1);
  }

  // The cells with a bead or wall velocity dof (their reactions) and storage for their systems.
  void find_reaction_cells() {
    if (dof_owner.empty()) find_dof_owners();
    reaction_slot.assign(tria.n_active_cells(), -1);
    std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
    int n = 0;
    for (const auto& cell : dof.active_cell_iterators()) {
      cell->get_dof_indices(idx);
      bool touches = false;
      for (const auto i : idx) touches = touches || dof_owner[i] != -2;
      if (touches) reaction_slot[cell->active_cell_index()] = n++;
    }
    const unsigned nd = fe.n_dofs_per_cell();
    kept_k.assign(n, FullMatrix<double>(nd, nd));
    kept_f.assign(n, Vector<double>(nd));
  }

  void forces() {
    const unsigned nb = n_beads();
    result.bead_force.assign(nb, CrossFlowForce{});
    result.bead_traction.assign(nb, {});
    result.wall_force = {0, 0, 0};
    result.wall_reaction = {0, 0, 0};
    if (dof_owner.empty()) find_dof_owners();
    const QGaussSimplex<3> quad(3);
    const QGaussSimplex<2> fquad(3);
    FEValues<3> fv(mapping, fe, quad,
                   update_values | update_gradients | update_JxW_values | update_quadrature_points);
    FEFaceValues<3> ffv(mapping, fe, fquad,
                        update_values | update_gradients | update_JxW_values |
                            update_normal_vectors | update_quadrature_points);
    const unsigned nd = fe.n_dofs_per_cell();
    FullMatrix<double> k(nd, nd);
    Vector<double> f(nd), x(nd), r(nd);
    std::vector<types::global_dof_index> idx(nd);
    std::vector<Tensor<1, 3>> uq(fquad.size()), uv(quad.size()), wv(quad.size()), hv(quad.size());
    std::vector<Tensor<2, 3>> gv(quad.size()), gw(quad.size());
    std::vector<SymmetricTensor<2, 3>> eq(fquad.size());
    std::vector<double> pq(fquad.size());
    std::vector<Tensor<1, 3>> wq(fquad.size());
    result.outlet_backflow = 0, result.inlet_dynamic = 0;
    result.max_velocity = 0, result.convective_flux = 0, result.flow_rate = 0,
    result.inlet_area = 0, result.inertia = 0;
    double courant = 0;
    const Linearization& lin = current;
    const bool skew = lin.w && lin.history && s.skew_symmetric_advection;
    std::vector<double> dv(quad.size(), 0.0);
    for (const auto& cell : dof.active_cell_iterators()) {
      fv.reinit(cell);
      fv[vel].get_function_values(solution, uv);
      fv[vel].get_function_gradients(solution, gv);
      if (lin.w) fv[vel].get_function_values(*lin.w, wv);
      if (lin.history) fv[vel].get_function_values(*lin.history, hv);
      if (skew) fv[vel].get_function_divergences(*lin.w, dv);
      if (lin.w && lin.newton) fv[vel].get_function_gradients(*lin.w, gw);
      double cell_max = 0;
      for (unsigned iq = 0; iq < quad.size(); ++iq) {
        cell_max = std::max(cell_max, uv[iq].norm());
        // the advection of the solved system: (w·∇)u (steady Newton: w = u at convergence)
        if (lin.w) result.convective_flux += s.density * (gv[iq] * wv[iq])[1] * fv.JxW(iq);
        if (skew) result.convective_flux += 0.5 * s.density * dv[iq] * uv[iq][1] * fv.JxW(iq);
        // Newton's linearization about w: + rho ((u - w)·∇)w, zero at convergence
        if (lin.w && lin.newton)
          result.convective_flux += s.density * (gw[iq] * (uv[iq] - wv[iq]))[1] * fv.JxW(iq);
        if (lin.history)
          result.inertia += s.density * (lin.alpha * uv[iq] - hv[iq])[1] * fv.JxW(iq);
      }
      if (cell_max > result.max_velocity) {
        result.max_velocity = cell_max;
        const Point<3> c = cell->center();
        result.max_velocity_at = {c[0], c[1], c[2]};
      }
      if (lin.history)
        courant = std::max(courant, cell_max * lin.time_step / cell_length(cell->measure()));
      cell->get_dof_indices(idx);
      bool touches = false;
      for (const auto i : idx) touches = touches || dof_owner[i] != -2;
      if (touches) {
        // consistent reaction: F = -R(u, p; e_k phi), R = K x - f (unconstrained cell system,
        // kept from the assembly of a time step)
        const int slot = kept_valid ? reaction_slot[cell->active_cell_index()] : -1;
        if (slot < 0) cell_system(cell, fv, ffv, lin, k, f, nullptr);
        for (unsigned i = 0; i < nd; ++i) x(i) = solution(idx[i]);
        (slot < 0 ? k : kept_k[slot]).vmult(r, x);
        r -= slot < 0 ? f : kept_f[slot];
        for (unsigned i = 0; i < nd; ++i) {
          const int owner = dof_owner[idx[i]];
          const unsigned comp = fe.system_to_component_index(i).first;
          if (owner == -2 || comp > 2) continue;
          if (owner >= 0)
            result.bead_force[owner].total[comp] -= r(i);
          else
            result.wall_reaction[comp] -= r(i);
        }
      }
      if (!cell->at_boundary()) continue;
      for (const unsigned fi : cell->face_indices()) {
        if (!cell->face(fi)->at_boundary()) continue;
        const unsigned id = cell->face(fi)->boundary_id();
        ffv.reinit(cell, fi);
        ffv[vel].get_function_values(solution, uq);
        ffv[vel].get_function_symmetric_gradients(solution, eq);
        ffv[pre].get_function_values(solution, pq);
        const double b_face = inflow_face_beta(id);
        const bool backflow = lin.w && b_face > 0;
        if (backflow) ffv[vel].get_function_values(*lin.w, wq);
        for (unsigned iq = 0; iq < fquad.size(); ++iq) {
          const Tensor<1, 3> n = ffv.normal_vector(iq); // out of the air
          const double da = ffv.JxW(iq);
          if (id == cross_flow_outlet) result.flow_rate += uq[iq] * n * da;
          // the backflow stabilization's traction on the outlet (y), (beta rho/2)|min(w·n,0)| u_y
          if (backflow && wq[iq] * n < 0)
            (id == cross_flow_outlet ? result.outlet_backflow : result.inlet_dynamic) +=
                -0.5 * b_face * s.density * (wq[iq] * n) * uq[iq][1] * da;
          if (id == cross_flow_inlet) result.inlet_area += da;
          // force of the air on the solid: ∮ sigma n_b, n_b = -n
          const Tensor<1, 3> fp = pq[iq] * n * da, fvis = -2 * s.viscosity * (eq[iq] * n) * da;
          if (id < n_beads()) {
            BeadTractionSample t;
            for (unsigned c = 0; c < 3; ++c) {
              t.position[c] = ffv.quadrature_point(iq)[c];
              t.traction[c] = (fp[c] + fvis[c]) / da;
            }
            t.area = da;
            result.bead_traction[id].push_back(t);
          }
          for (unsigned c = 0; c < 3; ++c) {
            if (id < n_beads()) {
              result.bead_force[id].pressure[c] += fp[c];
              result.bead_force[id].viscous[c] += fvis[c];
            } else if (id == cross_flow_side_wall || id == cross_flow_end_wall) {
              result.wall_force[c] += fp[c] + fvis[c];
            }
          }
        }
      }
    }
    result.mean_outlet_velocity = result.flow_rate / std::max(result.inlet_area, 1e-300);
    result.max_courant = std::max(result.max_courant, courant);
    last_courant = courant;
  }

  void solve() {
    const auto t0 = std::chrono::steady_clock::now();
    result = CrossFlowResult{};
    try {
      if (dof.n_dofs() == 0) setup();
      // Continuation on the load (Navier–Stokes): Delta p_k = Delta p r^(K-k), k = 1..K; at each
      // level a Picard step (robust far from the solution), then Newton steps until the relative
      // change of u is below the tolerance. Stokes: one linear solve.
      const unsigned levels = s.stokes ? 1 : std::max(1u, s.continuation_steps);
      if (s.time_scheme == CrossFlowTimeScheme::bdf2) {
        march();
        finish(t0);
        return;
      }
      if (!s.stokes && s.steady_method == CrossFlowSteadyMethod::pseudo_transient) {
        pseudo_transient();
        finish(t0);
        return;
      }
      Linearization first;
      first.load = std::pow(s.continuation_ratio, -double(levels - 1));
      result.linear_iterations += assemble_and_solve(first);
      result.picard_iterations = 1;
      result.converged = s.stokes;
      for (unsigned lv = 0; lv < levels && !s.stokes; ++lv) {
        const double load = std::pow(s.continuation_ratio, -double(levels - 1 - lv));
        result.converged = false;
        for (unsigned it = 0; it < s.max_picard_iterations; ++it) {
          const BlockVec previous = solution;
          Linearization lin;
          lin.w = &previous, lin.newton = it > 0, lin.load = load;
          result.linear_iterations += assemble_and_solve(lin);
          ++result.picard_iterations;
          BlockVec diff = solution;
          diff.block(0) -= previous.block(0);
          result.picard_change =
              diff.block(0).l2_norm() / std::max(solution.block(0).l2_norm(), 1e-300);
          if (s.verbose)
            std::fprintf(stderr, "cross flow: load %.4g, iteration %u (%s), change %.3e\n", load,
                         it + 1, it > 0 ? "Newton" : "Picard", result.picard_change);
          if (result.picard_change < s.picard_tolerance) {
            result.converged = true;
            break;
          }
        }
        if (!result.converged) {
          result.message = "the nonlinear iteration did not converge in " +
                           std::to_string(s.max_picard_iterations) + " iterations at load " +
                           std::to_string(load) + " (relative change " +
                           std::to_string(result.picard_change) + ")";
          break;
        }
      }
      if (result.converged) {
        // the reactions of the converged state: the Picard form about u itself
        current = Linearization{};
        kept_valid = false;
        if (!s.stokes) current.w = &solution;
        forces();
      }
    } catch (const SolverControl::NoConvergence& e) {
      result.converged = false;
      result.message = "FGMRES did not converge: " + std::to_string(e.last_step) +
                       " iterations, residual " + std::to_string(e.last_residual);
    } catch (const std::exception& e) {
      result.converged = false;
      result.message = e.what();
    }
    finish(t0);
  }

  void finish(std::chrono::steady_clock::time_point t0) {
    result.n_cells = tria.n_active_cells();
    result.n_dofs = dof.n_dofs();
    result.mesh_seconds = mesh.mesh_seconds;
    result.n_bead_faces = mesh.n_bead_faces;
    result.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // After a solved step: the reactions and flow figures, one history sample (time, step, FGMRES
  // iterations, the steady residual of a pseudo step); false (with the message) when the flow
  // is no longer finite or the blow-up guard trips.
  bool record_step(double time, double step, unsigned its, const char* kind,
                   double steady_residual = 0) {
    const auto t_forces = std::chrono::steady_clock::now();
    forces();
    result.force_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_forces).count();
    const unsigned nb = n_beads();
    CrossFlowSample smp;
    smp.time = time;
    for (unsigned b = 0; b < nb; ++b) {
      smp.bead_force_y += result.bead_force[b].total[1];
      smp.bead_force.push_back(result.bead_force[b].total);
    }
    smp.first_bead_force_y = result.bead_force.front().total[1];
    smp.middle_bead_force_y = result.bead_force[nb / 2].total[1];
    smp.wall_force_y = result.wall_reaction[1];
    smp.inertia_y = result.inertia;
    smp.convective_flux = result.convective_flux;
    smp.outlet_backflow_y = result.outlet_backflow;
    smp.inlet_dynamic_y = result.inlet_dynamic;
    smp.flow_rate = result.flow_rate;
    smp.max_velocity = result.max_velocity;
    smp.max_velocity_at = result.max_velocity_at;
    smp.max_courant = last_courant;
    smp.linear_iterations = its;
    smp.time_step = step;
    smp.steady_residual = steady_residual;
    result.history.push_back(smp);
    if (s.verbose)
      std::fprintf(
          stderr,
          "cross flow: %s, step %zu, t %.4g s, dt %.3g s, %u FGMRES iterations, bead force %.4g "
          "N, max |u| %.4g m/s at (%.0f, %.0f, %.0f) um, Courant %.3g, steady residual "
          "%.3g (so far: assembly %.1f s, AMG %.1f s [%u], FGMRES %.1f s, forces %.1f s)\n",
          kind, result.history.size(), smp.time, step, its, smp.bead_force_y, smp.max_velocity,
          1e6 * smp.max_velocity_at[0], 1e6 * smp.max_velocity_at[1], 1e6 * smp.max_velocity_at[2],
          last_courant, steady_residual, result.assembly_seconds, result.amg_seconds,
          result.amg_builds, result.krylov_seconds, result.force_seconds);
    if (!std::isfinite(smp.bead_force_y) || !std::isfinite(smp.max_velocity)) {
      result.message = std::string("the ") + kind + " blew up at t = " + std::to_string(smp.time);
      return false;
    }
    // the blow-up guard (Navier–Stokes): the Bernoulli speed sqrt(2 p_in / rho) bounds the
    // steady speeds a pressure difference drives; far above it the march is unstable
    if (!s.stokes && s.blow_up_speed > 0) {
      const double ref = s.drive == CrossFlowDrive::pressure_drop
                             ? std::sqrt(2 * std::abs(s.inlet_pressure) / s.density)
                             : std::abs(s.stream_velocity);
      if (smp.max_velocity > s.blow_up_speed * ref) {
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "the Navier-Stokes %s went unstable at t = %.6g s: max |u| = %.4g m/s at "
                      "(%.4g, %.4g, %.4g) m exceeds %.3g x the reference speed %.4g m/s (Cross "
                      "flow/blow-up speed)",
                      kind, smp.time, smp.max_velocity, smp.max_velocity_at[0],
                      smp.max_velocity_at[1], smp.max_velocity_at[2], s.blow_up_speed, ref);
        result.message = buf;
        return false;
      }
    }
    return true;
  }

  // Steady Navier–Stokes by pseudo-transient continuation (header).
  void pseudo_transient() {
    if (s.start_from_stokes) {
      result.linear_iterations += assemble_and_solve(Linearization{});
    } else {
      solution = 0;
      constraints.distribute(solution);
    }
    BlockVec u_k = solution;
    history.reinit(solution);
    const double dtau0 = s.time_step;
    double r0 = 0, c = 1, tau = 0, eta_ratio = 1;
    unsigned failures = 0;
    result.converged = false;
    while (result.pseudo_steps < s.max_pseudo_steps) {
      // dtau_k = dtau_0 (R_0/R_k) c, rounded down to dtau_0 2^n, capped (header); R_k is known
      // only after the assembly, so the step's dtau is that of R_(k-1) (SER with one step lag)
      const double ratio = result.steady_residual > 0 ? c / result.steady_residual : c;
      const double dtau =
          std::min(dtau0 * std::exp2(std::floor(std::log2(ratio) + 1e-9)), s.max_pseudo_time_step);
      Linearization lin;
      lin.alpha = 1 / dtau;
      history = u_k;
      history *= 1 / dtau;
      lin.history = &history;
      lin.time_step = dtau;
      lin.steady_tau = true;
      lin.supg = s.supg;
      lin.w = &u_k;
      lin.newton = true;
      // inexact Newton (Eisenstat & Walker 1996, choice 2): the linear residual reduced by
      // eta = 0.9 (R_k / R_(k-1))^2 within [1e-4, 0.1], and at least to a tenth of the target
      lin.residual_reduction = std::clamp(0.9 * eta_ratio * eta_ratio, 1e-4, 0.1);
      lin.residual_floor = 0.1 * s.steady_tolerance * r0;
      double r = 0;
      unsigned its = 0;
      try {
        its = assemble_and_solve(lin, &u_k, &r);
      } catch (const SolverControl::NoConvergence& e) {
        // the step is redone with a quarter of the pseudo time step
        if (++failures > 8) throw;
        c *= 0.25;
        if (s.verbose)
          std::fprintf(stderr,
                       "cross flow: pseudo step with dtau %.3g s: FGMRES failed (%u "
                       "iterations); dtau x 1/4\n",
                       dtau, e.last_step);
        solution = u_k;
        continue;
      }
      result.linear_iterations += its;
      if (r0 == 0) r0 = std::max(r, 1e-300);
      if (result.pseudo_steps > 0) eta_ratio = std::min(1.0, r / r0 / result.steady_residual);
      result.steady_residual = r / r0;
      // the pseudo time step stops growing (c halved) when FGMRES needs more than a quarter of
      // its iteration limit: a failed step costs the whole limit
      if (its > s.max_linear_iterations / 4) c *= 0.5;
      ++result.pseudo_steps;
      tau += dtau;
      if (!record_step(tau, dtau, its, "pseudo-transient solve", result.steady_residual)) return;
      if (result.steady_residual < s.steady_tolerance) {
        result.converged = true;
        return;
      }
      u_k = solution;
    }
    result.message = "the pseudo-transient steady solve did not converge in " +
                     std::to_string(s.max_pseudo_steps) + " pseudo steps (relative residual " +
                     std::to_string(result.steady_residual) + ")";
  }

  // The time-dependent solve (header): from the air at rest (or the Stokes state) to end_time in
  // steps of dt, BDF1 then BDF2 with w = 2u^n - u^(n-1); after every step the reactions, one
  // history sample, and the running mean of the bead forces over the averaging window.
  void march() {
    const double dt = s.time_step;
    const unsigned steps = unsigned(std::ceil(s.end_time / dt - 1e-9));
    if (s.start_from_stokes) {
      result.linear_iterations += assemble_and_solve(Linearization{});
    } else {
      solution = 0;
      constraints.distribute(solution); // the boundary values (uniform stream)
    }
    BlockVec u_n = solution, u_nm1 = solution;
    advection.reinit(solution), history.reinit(solution);
    const unsigned nb = n_beads();
    std::vector<CrossFlowForce> sum(nb);
    std::array<double, 3> wall_sum{0, 0, 0};
    std::vector<std::vector<BeadTractionSample>> traction_sum;
    result.converged = false;
    for (unsigned n = 0; n < steps; ++n) {
      const bool first = n == 0;
      Linearization lin;
      lin.alpha = first ? 1 / dt : 1.5 / dt;
      history = u_n;
      if (first) {
        history *= 1 / dt;
        advection = u_n;
      } else {
        history.sadd(2 / dt, -0.5 / dt, u_nm1); // (4u^n - u^(n-1)) / (2dt)
        advection = u_n;
        advection.sadd(2.0, -1.0, u_nm1); // 2u^n - u^(n-1)
      }
      lin.history = &history;
      lin.time_step = dt;
      lin.supg = s.supg;
      if (!s.stokes) lin.w = &advection;
      // the initial guess of FGMRES is w (Stokes: u^n)
      if (s.stokes) advection = u_n;
      const unsigned its = assemble_and_solve(lin, &advection);
      result.linear_iterations += its;
      u_nm1 = u_n;
      u_n = solution;
      ++result.time_steps;
      const double time = (n + 1) * dt;
      if (!record_step(time, dt, its, "time-dependent solve")) return;
      if (time >= s.average_from * s.end_time - 1e-12 * s.end_time) {
        ++result.averaged_steps;
        for (unsigned b = 0; b < nb; ++b)
          for (unsigned c = 0; c < 3; ++c) {
            sum[b].total[c] += result.bead_force[b].total[c];
            sum[b].pressure[c] += result.bead_force[b].pressure[c];
            sum[b].viscous[c] += result.bead_force[b].viscous[c];
          }
        for (unsigned c = 0; c < 3; ++c) wall_sum[c] += result.wall_reaction[c];
        // the traction samples: the same face quadrature points at every step
        if (traction_sum.empty())
          traction_sum = result.bead_traction;
        else
          for (unsigned b = 0; b < nb; ++b)
            for (std::size_t i = 0; i < traction_sum[b].size(); ++i)
              for (unsigned c = 0; c < 3; ++c)
                traction_sum[b][i].traction[c] += result.bead_traction[b][i].traction[c];
      }
    }
    if (result.averaged_steps > 0) {
      const double inv = 1.0 / result.averaged_steps;
      for (unsigned b = 0; b < nb; ++b)
        for (unsigned c = 0; c < 3; ++c) {
          result.bead_force[b].total[c] = sum[b].total[c] * inv;
          result.bead_force[b].pressure[c] = sum[b].pressure[c] * inv;
          result.bead_force[b].viscous[c] = sum[b].viscous[c] * inv;
        }
      for (unsigned c = 0; c < 3; ++c) result.wall_reaction[c] = wall_sum[c] * inv;
      for (auto& bead : traction_sum)
        for (auto& t : bead)
          for (double& c : t.traction) c *= inv;
      result.bead_traction = std::move(traction_sum);
    }
    result.converged = true;
  }
};

CrossFlow::CrossFlow(const CrossFlowSettings& s) : impl_(std::make_unique<Impl>(s)) {}
CrossFlow::~CrossFlow() = default;
const CrossFlowResult& CrossFlow::solve() {
  impl_->solve();
  return impl_->result;
}
const CrossFlowResult& CrossFlow::result() const {
  return impl_->result;
}

CrossFlow::Raster CrossFlow::raster(int nx, int ny, double x_lo, double x_hi, double y_lo,
                                    double y_hi, double z0) const {
  const Impl& m = *impl_;
  Raster out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.speed.assign(std::size_t(nx) * ny, nan);
  out.pressure.assign(std::size_t(nx) * ny, nan);
  if (m.dof.n_dofs() == 0) return out;
  const double dx = (x_hi - x_lo) / nx, dy = (y_hi - y_lo) / ny;
  const unsigned nd = m.fe.n_dofs_per_cell();
  Vector<double> local(nd);
  for (const auto& cell : m.dof.active_cell_iterators()) {
    Point<3> v[4];
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (unsigned k = 0; k < 4; ++k) {
      v[k] = cell->vertex(k);
      for (unsigned c = 0; c < 3; ++c)
        lo[c] = std::min(lo[c], v[k][c]), hi[c] = std::max(hi[c], v[k][c]);
    }
    if (z0 < lo[2] || z0 > hi[2]) continue;
    // the affine map x = v0 + J xi of the P1 mapping
    Tensor<2, 3> j;
    for (unsigned c = 0; c < 3; ++c)
      for (unsigned k = 0; k < 3; ++k) j[c][k] = v[k + 1][c] - v[0][c];
    const Tensor<2, 3> jinv = invert(j);
    cell->get_dof_values(m.solution, local);
    const int i0 = std::max(0, int(std::floor((lo[0] - x_lo) / dx - 0.5)));
    const int i1 = std::min(nx - 1, int(std::ceil((hi[0] - x_lo) / dx - 0.5)));
    const int j0 = std::max(0, int(std::floor((lo[1] - y_lo) / dy - 0.5)));
    const int j1 = std::min(ny - 1, int(std::ceil((hi[1] - y_lo) / dy - 0.5)));
    for (int iy = j0; iy <= j1; ++iy)
      for (int ix = i0; ix <= i1; ++ix) {
        const Point<3> p(x_lo + (ix + 0.5) * dx, y_lo + (iy + 0.5) * dy, z0);
        const Tensor<1, 3> xi = jinv * (p - v[0]);
        const double e = -1e-10;
        if (xi[0] < e || xi[1] < e || xi[2] < e || xi[0] + xi[1] + xi[2] > 1 - e) continue;
        const Point<3> ref(xi[0], xi[1], xi[2]);
        double u[4] = {0, 0, 0, 0};
        for (unsigned i = 0; i < nd; ++i) {
          const unsigned c = m.fe.system_to_component_index(i).first;
          u[c] += local(i) * m.fe.shape_value(i, ref);
        }
        const std::size_t idx = std::size_t(iy) * nx + ix;
        out.speed[idx] = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        out.pressure[idx] = u[3];
      }
  }
  return out;
}

void CrossFlow::write_vtu(const std::string& path) const {
  const Impl& m = *impl_;
  DataOut<3> out;
  out.attach_dof_handler(m.dof);
  std::vector<std::string> names{"velocity", "velocity", "velocity", "pressure"};
  std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds(
      3, DataComponentInterpretation::component_is_part_of_vector);
  kinds.push_back(DataComponentInterpretation::component_is_scalar);
  out.add_data_vector(m.solution, names, DataOut<3>::type_dof_data, kinds);
  out.build_patches(m.mapping);
  std::ofstream f(path);
  out.write_vtu(f);
}

std::vector<std::string> write_cross_flow_pictures(const CrossFlow& flow,
                                                   const CrossFlowGeometry& g,
                                                   const std::string& prefix) {
  const int cols = 1400;
  const int rows = std::max(60, int(std::lround(cols * (g.y_hi - g.y_lo) / (g.x_hi - g.x_lo))));
  const CrossFlow::Raster r = flow.raster(cols, rows, g.x_lo, g.x_hi, g.y_lo, g.y_hi, 0.0);
  std::vector<double> y_values(rows);
  for (int j = 0; j < rows; ++j)
    y_values[j] = 1e6 * (g.y_lo + (j + 0.5) * (g.y_hi - g.y_lo) / rows);
  std::vector<std::string> written;
  for (const bool speed : {true, false}) {
    std::vector<std::vector<double>> v(rows, std::vector<double>(cols));
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < cols; ++i)
        v[j][i] = (speed ? r.speed : r.pressure)[std::size_t(j) * cols + i];
    const std::string title = speed ? "AIR SPEED |U| (M/S) ACROSS THE CHAIN, PLANE Z = 0"
                                    : "AIR PRESSURE (PA) ACROSS THE CHAIN, PLANE Z = 0";
    const Image img = analysis::heat_map(v, 1e6 * g.x_lo, 1e6 * g.x_hi, y_values, false, title,
                                         "X ALONG THE CHAIN (UM)", "Y, FLOW DIRECTION (UM)",
                                         cols + 120, std::max(200, rows + 90));
    const std::string file = prefix + (speed ? "cross_flow_speed.png" : "cross_flow_pressure.png");
    img.write_png(file);
    written.push_back(file);
  }
  return written;
}

std::vector<std::string> write_cross_flow_history(const CrossFlowResult& r,
                                                  const std::string& prefix) {
  if (r.history.empty()) return {};
  // the pseudo-transient steady solve: its history is one row per pseudo step
  const bool pseudo = r.pseudo_steps > 0;
  const std::string csv_file = prefix + "cross_flow_history.csv";
  {
    SeriesCsv csv(csv_file,
                  {"time [s]", "F_y beads [N]", "F_y first bead [N]", "F_y middle bead [N]",
                   "F_y walls [N]", "inertia_y [N]", "convective flux_y [N]",
                   "outlet backflow stabilization_y [N]", "inlet dynamic pressure term_y [N]",
                   "flow rate [m^3/s]", "max |u| [m/s]", "max |u| at x [m]", "at y [m]", "at z [m]",
                   "max Courant", "FGMRES iterations", "time step [s]",
                   "steady residual (relative)"});
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const CrossFlowSample& h : r.history)
      csv.row({h.time, h.bead_force_y, h.first_bead_force_y, h.middle_bead_force_y, h.wall_force_y,
               h.inertia_y, h.convective_flux, h.outlet_backflow_y, h.inlet_dynamic_y, h.flow_rate,
               h.max_velocity, h.max_velocity_at[0], h.max_velocity_at[1], h.max_velocity_at[2],
               h.max_courant, double(h.linear_iterations), h.time_step,
               pseudo ? h.steady_residual : nan});
  }
  std::vector<double> t, beads, first, middle;
  for (const CrossFlowSample& h : r.history) {
    t.push_back(1e3 * h.time);
    beads.push_back(1e6 * h.bead_force_y);
    first.push_back(1e6 * h.first_bead_force_y * double(r.bead_force.size()));
    middle.push_back(1e6 * h.middle_bead_force_y * double(r.bead_force.size()));
  }
  analysis::Plot plot(pseudo ? "AIR FORCE ON THE CHAIN (Y) OVER THE PSEUDO STEPS TO THE STEADY FLOW"
                             : "AIR FORCE ON THE CHAIN ACROSS IT (Y), TIME-DEPENDENT FLOW",
                      pseudo ? "PSEUDO TIME (MS)" : "TIME (MS)", "FORCE (UN)");
  plot.add_line(t, beads, "ALL BEADS", 0);
  plot.add_line(t, first, "END BEAD X N", 1);
  plot.add_line(t, middle, "MIDDLE BEAD X N", 2);
  const std::string png_file = prefix + "cross_flow_force_history.png";
  plot.write_png(png_file);
  if (!pseudo) return {csv_file, png_file};
  std::vector<double> step, residual;
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    step.push_back(double(k + 1));
    residual.push_back(r.history[k].steady_residual);
  }
  analysis::Plot conv("STEADY NAVIER-STOKES BY PSEUDO-TRANSIENT CONTINUATION", "PSEUDO STEP",
                      "STEADY RESIDUAL / INITIAL");
  conv.log_y();
  conv.add_line(step, residual, "RESIDUAL BEFORE THE STEP", 0);
  const std::string conv_file = prefix + "cross_flow_steady_residual.png";
  conv.write_png(conv_file);
  return {csv_file, png_file, conv_file};
}

} // namespace airgrain::chain
