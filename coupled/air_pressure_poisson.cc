#include "coupled/air_pressure_poisson.h"

#include <deal.II/base/index_set.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include "core/mpi_session.h"

#include <cstdlib>
#include <stdexcept>

namespace airgrain {

namespace {

struct Stencil {
  std::size_t row;
  std::size_t nb[6];
  bool link[6];      // neighbour across an interior/periodic face
  bool dirichlet[6]; // open side: dp = 0 on the face, half a cell away
  std::size_t face[6];
  int comp[6];
  double geometry[6]; // face area / distance between the centres (m): the metric of the flux
  double volume;      // cell volume: the row is the equation times the volume (symmetric)
};
} // namespace

struct PressurePoisson::Impl {
  AirGrid grid;
  std::vector<Stencil> stencil;
  bool pinned = false;
  dealii::TrilinosWrappers::SparseMatrix matrix;
  dealii::TrilinosWrappers::PreconditionAMG amg;
  dealii::TrilinosWrappers::MPI::Vector x, b;
  int calls = 0;
};

PressurePoisson::PressurePoisson(const AirGrid& g)
    : impl_((ensure_mpi_started(), std::make_unique<Impl>())) {
  Impl& m = *impl_;
  m.grid = g;
  const std::size_t n = g.n_cells();
  bool any_open = false;
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s) any_open = any_open || g.side[d][s] == AirBoundary::open;
  m.pinned = !any_open;
  dealii::DynamicSparsityPattern dsp(n, n);
  m.stencil.resize(n);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const int q[3] = {i, j, k};
        Stencil& st = m.stencil[g.cell_index(i, j, k)];
        st.row = g.cell_index(i, j, k);
        st.volume = g.volume(-1, j);
        dsp.add(st.row, st.row);
        for (int d = 0; d < 3; ++d)
          for (int s = 0; s < 2; ++s) {
            const int e = 2 * d + s;
            int r[3] = {q[0], q[1], q[2]};
            r[d] += s == 0 ? -1 : 1;
            // the face between the cell and its neighbour, in the grid of component d
            int f[3] = {q[0], q[1], q[2]};
            f[d] = q[d] + s;
            st.comp[e] = d;
            // finite volumes: flux a (dp_nb - dp) A / dist through the face, A and dist with the
            // metric of air_grid.h (cylindrical: theta faces dr dz / (r dtheta), r faces
            // r_f dtheta dz / dr, z faces r dr dtheta / dz; cartesian: h^2 / h)
            st.geometry[e] = g.face_area(-1, j, d, s) / g.step_length(d, g.radius(-1, j));
            st.link[e] = st.dirichlet[e] = false;
            if (g.periodic(d)) {
              r[d] = (r[d] + g.n[d]) % g.n[d];
              f[d] = f[d] % g.n[d];
              st.link[e] = g.n[d] > 1;
            } else if (r[d] < 0 || r[d] >= g.n[d]) {
              st.dirichlet[e] = g.side[d][s] == AirBoundary::open;
            } else {
              st.link[e] = true;
            }
            st.face[e] = g.face_index(d, f[0], f[1], f[2]);
            st.nb[e] = st.link[e] ? g.cell_index(r[0], r[1], r[2]) : st.row;
            if (st.link[e]) dsp.add(st.row, st.nb[e]);
          }
      }
  m.matrix.reinit(dsp);
  const dealii::IndexSet all = dealii::complete_index_set(n);
  m.x.reinit(all, MPI_COMM_SELF);
  m.b.reinit(all, MPI_COMM_SELF);
}

PressurePoisson::~PressurePoisson() = default;

int PressurePoisson::solve(const FaceFields& a, const std::vector<double>& rhs,
                           std::vector<double>& dp, double tol) {
  Impl& m = *impl_;
  const std::size_t n = m.grid.n_cells();
  m.matrix = 0;
  for (const Stencil& st : m.stencil) {
    double diag = 0;
    for (int e = 0; e < 6; ++e) {
      const double c = a.c[st.comp[e]][st.face[e]] * st.geometry[e];
      if (st.link[e]) {
        diag += c;
        m.matrix.add(st.row, st.nb[e], -c);
      } else if (st.dirichlet[e]) {
        diag += 2 * c; // dp = 0 on the face, h/2 from the centre
      }
    }
    m.matrix.add(st.row, st.row, diag);
  }
  if (m.pinned) {
    // fix dp in cell 0: its row becomes the identity (the column stays; CG sees a non-symmetric
    // row only at the pin, so we also remove the column couplings by symmetric elimination)
    for (int e = 0; e < 6; ++e) {
      const Stencil& st = m.stencil[0];
      if (st.link[e]) {
        m.matrix.set(0, st.nb[e], 0.0);
        m.matrix.set(st.nb[e], 0, 0.0);
      }
    }
    m.matrix.set(0, 0, 1.0);
  }
  m.matrix.compress(dealii::VectorOperation::insert);
  for (std::size_t i = 0; i < n; ++i) m.b[i] = rhs[i] * m.stencil[i].volume;
  if (m.pinned) m.b[0] = 0;
  m.b.compress(dealii::VectorOperation::insert);
  if (dp.size() != n) dp.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) m.x[i] = dp[i];
  if (m.pinned) m.x[0] = 0;
  m.x.compress(dealii::VectorOperation::insert);
  if (m.calls++ % std::max(1, amg_rebuild_interval) == 0) {
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = true;
    data.higher_order_elements = false;
    data.smoother_sweeps = 2;
    data.aggregation_threshold = 0.02;
    m.amg.initialize(m.matrix, data);
  }
  const double bnorm = m.b.l2_norm();
  if (bnorm == 0) {
    std::fill(dp.begin(), dp.end(), 0.0);
    return 0;
  }
  dealii::SolverControl control(1000, tol * bnorm, false, false);
  dealii::SolverCG<dealii::TrilinosWrappers::MPI::Vector> cg(control);
  cg.solve(m.matrix, m.x, m.b, m.amg);
  for (std::size_t i = 0; i < n; ++i) dp[i] = m.x[i];
  return int(control.last_step());
}

} // namespace airgrain
