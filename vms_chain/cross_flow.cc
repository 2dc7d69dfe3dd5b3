#include "vms_chain/cross_flow.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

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

namespace airgrain::chain {

using namespace dealii;
using BlockVec = TrilinosWrappers::MPI::BlockVector;

namespace {

// The block upper-triangular preconditioner P^-1 of the saddle-point system
// [[A, B^T], [B, 0]]: y_p = S^-1 x_p with S = -B A^-1 B^T ≈ -M_p / mu, then
// y_u = A^-1 (x_u - B^T y_p), A^-1 one AMG V-cycle, M_p^-1 one ILU application (both fixed linear
// operators, so FGMRES sees a constant preconditioner).
struct BlockPreconditioner {
  const TrilinosWrappers::SparseMatrix* bt;
  const TrilinosWrappers::PreconditionAMG* a_inv;
  const TrilinosWrappers::PreconditionILU* mp_inv;
  double mu;
  mutable TrilinosWrappers::MPI::Vector tmp;
  void vmult(BlockVec& dst, const BlockVec& src) const {
    mp_inv->vmult(dst.block(1), src.block(1));
    dst.block(1) *= -mu;
    tmp.reinit(src.block(0), true);
    bt->vmult(tmp, dst.block(1));
    tmp.sadd(-1.0, 1.0, src.block(0));
    a_inv->vmult(dst.block(0), tmp);
  }
};

} // namespace

struct CrossFlow::Impl {
  CrossFlowSettings s;
  Triangulation<3> tria;
  FESystem<3> fe{FE_SimplexP<3>(2), 3, FE_SimplexP<3>(1), 1};
  MappingFE<3> mapping{FE_SimplexP<3>(1)};
  DoFHandler<3> dof{tria};
  AffineConstraints<double> constraints;
  TrilinosWrappers::BlockSparseMatrix matrix, mass;
  BlockVec solution, rhs;
  std::vector<IndexSet> partition;
  CrossFlowResult result;
  CrossFlowMeshInfo mesh;
  const FEValuesExtractors::Vector vel{0};
  const FEValuesExtractors::Scalar pre{3};

  explicit Impl(const CrossFlowSettings& settings) : s(settings) {}

  unsigned n_beads() const { return unsigned(s.geometry.centres.size()); }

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
    solution.reinit(partition, MPI_COMM_WORLD);
    rhs.reinit(partition, MPI_COMM_WORLD);
    result.n_cells = tria.n_active_cells();
    result.n_dofs = dof.n_dofs();
    result.mesh_seconds = mesh.mesh_seconds;
  }

  // The cell matrix and right-hand side of the Oseen system with advection velocity w (previous
  // iterate at the quadrature points; zero for Stokes); pressure mass matrix in `mp`.
  void cell_system(const typename DoFHandler<3>::active_cell_iterator& cell, FEValues<3>& fv,
                   FEFaceValues<3>& ffv, const BlockVec* w, FullMatrix<double>& k,
                   Vector<double>& f, FullMatrix<double>* mp, bool newton = false,
                   double load = 1) const {
    const unsigned nd = fe.n_dofs_per_cell(), nq = fv.n_quadrature_points;
    fv.reinit(cell);
    k = 0, f = 0;
    if (mp) *mp = 0;
    std::vector<Tensor<1, 3>> wq(nq), phi(nd);
    std::vector<Tensor<2, 3>> gwq(nq);
    std::vector<SymmetricTensor<2, 3>> eps(nd);
    std::vector<Tensor<2, 3>> grad(nd);
    std::vector<double> div(nd), q(nd);
    if (w) fv[vel].get_function_values(*w, wq);
    if (w && newton) fv[vel].get_function_gradients(*w, gwq);
    const double mu = s.viscosity, rho = s.density;
    for (unsigned iq = 0; iq < nq; ++iq) {
      for (unsigned i = 0; i < nd; ++i) {
        phi[i] = fv[vel].value(i, iq);
        grad[i] = fv[vel].gradient(i, iq);
        eps[i] = fv[vel].symmetric_gradient(i, iq);
        div[i] = fv[vel].divergence(i, iq);
        q[i] = fv[pre].value(i, iq);
      }
      const double dx = fv.JxW(iq);
      // Newton about w: rho [(w·∇)u + (u·∇)w] on the left, rho (w·∇)w on the right
      if (w && newton)
        for (unsigned i = 0; i < nd; ++i) f(i) += rho * ((gwq[iq] * wq[iq]) * phi[i]) * dx;
      for (unsigned i = 0; i < nd; ++i)
        for (unsigned j = 0; j < nd; ++j) {
          double a = 2 * mu * (eps[j] * eps[i]) - q[j] * div[i] - q[i] * div[j];
          if (w) a += rho * ((grad[j] * wq[iq]) * phi[i]);
          if (w && newton) a += rho * ((gwq[iq] * phi[j]) * phi[i]);
          k(i, j) += a * dx;
          if (mp) (*mp)(i, j) += q[i] * q[j] * dx;
        }
    }
    if (s.drive == CrossFlowDrive::pressure_drop && cell->at_boundary())
      for (const unsigned fi : cell->face_indices())
        if (cell->face(fi)->at_boundary() && cell->face(fi)->boundary_id() == cross_flow_inlet) {
          ffv.reinit(cell, fi);
          for (unsigned iq = 0; iq < ffv.n_quadrature_points; ++iq)
            for (unsigned i = 0; i < nd; ++i)
              f(i) += load * s.inlet_pressure * ffv[vel].value(i, iq)[1] * ffv.JxW(iq);
        }
  }

  unsigned assemble_and_solve(const BlockVec* w, bool newton = false, double load = 1) {
    matrix = 0, mass = 0, rhs = 0;
    const QGaussSimplex<3> quad(3);
    const QGaussSimplex<2> fquad(3);
    FEValues<3> fv(mapping, fe, quad, update_values | update_gradients | update_JxW_values);
    FEFaceValues<3> ffv(mapping, fe, fquad, update_values | update_JxW_values);
    const unsigned nd = fe.n_dofs_per_cell();
    FullMatrix<double> k(nd, nd), mp(nd, nd);
    Vector<double> f(nd);
    std::vector<types::global_dof_index> idx(nd);
    for (const auto& cell : dof.active_cell_iterators()) {
      cell_system(cell, fv, ffv, w, k, f, &mp, newton, load);
      cell->get_dof_indices(idx);
      constraints.distribute_local_to_global(k, f, idx, matrix, rhs);
      constraints.distribute_local_to_global(mp, idx, mass);
    }
    matrix.compress(VectorOperation::add);
    mass.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);

    TrilinosWrappers::PreconditionAMG amg;
    TrilinosWrappers::PreconditionAMG::AdditionalData ad;
    std::vector<std::vector<bool>> modes;
    ComponentMask u(4, false);
    for (unsigned c = 0; c < 3; ++c) u.set(c, true);
    DoFTools::extract_constant_modes(dof, u, modes);
    ad.constant_modes = modes;
    ad.elliptic = true;
    ad.higher_order_elements = true;
    ad.smoother_sweeps = 2;
    ad.aggregation_threshold = 0.02;
    amg.initialize(matrix.block(0, 0), ad);
    TrilinosWrappers::PreconditionILU ilu;
    ilu.initialize(mass.block(1, 1));
    const BlockPreconditioner prec{&matrix.block(0, 1), &amg, &ilu, s.viscosity, {}};

    BlockVec x(partition, MPI_COMM_WORLD);
    if (w) x = *w;
    constraints.set_zero(x);
    // Every nonlinear (Picard/Newton) step is an inexact solve to max(linear_tolerance,
    // nonlinear_linear_tolerance): the iteration itself removes the rest; the Stokes solve uses
    // linear_tolerance.
    const double tol =
        w ? std::max(s.linear_tolerance, s.nonlinear_linear_tolerance) : s.linear_tolerance;
    SolverControl control(s.max_linear_iterations, tol * rhs.l2_norm());
    SolverFGMRES<BlockVec> gmres(control, SolverFGMRES<BlockVec>::AdditionalData(150));
    gmres.solve(matrix, x, rhs, prec); // throws SolverControl::NoConvergence
    constraints.distribute(x);
    solution = x;
    return control.last_step();
  }

  void forces() {
    const unsigned nb = n_beads();
    result.bead_force.assign(nb, CrossFlowForce{});
    result.wall_force = {0, 0, 0};
    result.wall_reaction = {0, 0, 0};
    // Velocity dofs on the bead and wall surfaces (a dof on the edge between two beads' patches
    // goes to the first; the sum over the beads is unaffected).
    std::map<types::global_dof_index, int> owner; // bead index, or -1 for the walls
    ComponentMask u(4, false);
    for (unsigned c = 0; c < 3; ++c) u.set(c, true);
    for (unsigned b = 0; b < nb; ++b)
      for (const auto i : DoFTools::extract_boundary_dofs(dof, u, {types::boundary_id(b)}))
        owner.emplace(i, int(b));
    for (const auto i : DoFTools::extract_boundary_dofs(
             dof, u,
             {types::boundary_id(cross_flow_side_wall), types::boundary_id(cross_flow_end_wall)}))
      owner.emplace(i, -1);

    const QGaussSimplex<3> quad(3);
    const QGaussSimplex<2> fquad(3);
    FEValues<3> fv(mapping, fe, quad,
                   update_values | update_gradients | update_JxW_values | update_quadrature_points);
    FEFaceValues<3> ffv(mapping, fe, fquad,
                        update_values | update_gradients | update_JxW_values |
                            update_normal_vectors);
    const unsigned nd = fe.n_dofs_per_cell();
    FullMatrix<double> k(nd, nd);
    Vector<double> f(nd), x(nd), r(nd);
    std::vector<types::global_dof_index> idx(nd);
    std::vector<Tensor<1, 3>> uq(fquad.size()), uv(quad.size());
    std::vector<Tensor<2, 3>> gv(quad.size());
    std::vector<SymmetricTensor<2, 3>> eq(fquad.size());
    std::vector<double> pq(fquad.size());
    result.max_velocity = 0, result.convective_flux = 0, result.flow_rate = 0,
    result.inlet_area = 0;
    for (const auto& cell : dof.active_cell_iterators()) {
      fv.reinit(cell);
      fv[vel].get_function_values(solution, uv);
      fv[vel].get_function_gradients(solution, gv);
      for (unsigned iq = 0; iq < quad.size(); ++iq) {
        result.max_velocity = std::max(result.max_velocity, uv[iq].norm());
        if (!s.stokes) result.convective_flux += s.density * (gv[iq] * uv[iq])[1] * fv.JxW(iq);
      }
      cell->get_dof_indices(idx);
      bool touches = false;
      for (const auto i : idx) touches = touches || owner.count(i);
      if (touches) {
        // consistent reaction: F = -R(u, p; e_k phi), R = K x - f (unconstrained cell system)
        cell_system(cell, fv, ffv, s.stokes ? nullptr : &solution, k, f, nullptr);
        for (unsigned i = 0; i < nd; ++i) x(i) = solution(idx[i]);
        k.vmult(r, x);
        r -= f;
        for (unsigned i = 0; i < nd; ++i) {
          const auto it = owner.find(idx[i]);
          const unsigned comp = fe.system_to_component_index(i).first;
          if (it == owner.end() || comp > 2) continue;
          if (it->second >= 0)
            result.bead_force[it->second].total[comp] -= r(i);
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
        for (unsigned iq = 0; iq < fquad.size(); ++iq) {
          const Tensor<1, 3> n = ffv.normal_vector(iq); // out of the air
          const double da = ffv.JxW(iq);
          if (id == cross_flow_outlet) result.flow_rate += uq[iq] * n * da;
          if (id == cross_flow_inlet) result.inlet_area += da;
          // force of the air on the solid: ∮ sigma n_b, n_b = -n
          const Tensor<1, 3> fp = pq[iq] * n * da, fvis = -2 * s.viscosity * (eq[iq] * n) * da;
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
      result.linear_iterations +=
          assemble_and_solve(nullptr, false, std::pow(s.continuation_ratio, -double(levels - 1)));
      result.picard_iterations = 1;
      result.converged = s.stokes;
      for (unsigned lv = 0; lv < levels && !s.stokes; ++lv) {
        const double load = std::pow(s.continuation_ratio, -double(levels - 1 - lv));
        result.converged = false;
        for (unsigned it = 0; it < s.max_picard_iterations; ++it) {
          const BlockVec previous = solution;
          result.linear_iterations += assemble_and_solve(&previous, it > 0, load);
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
      if (result.converged) forces();
    } catch (const SolverControl::NoConvergence& e) {
      result.converged = false;
      result.message = "FGMRES did not converge: " + std::to_string(e.last_step) +
                       " iterations, residual " + std::to_string(e.last_residual);
    } catch (const std::exception& e) {
      result.converged = false;
      result.message = e.what();
    }
    result.n_cells = tria.n_active_cells();
    result.n_dofs = dof.n_dofs();
    result.mesh_seconds = mesh.mesh_seconds;
    result.n_bead_faces = mesh.n_bead_faces;
    result.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

} // namespace airgrain::chain
