#include "vms_chain/axisymmetric_flow.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

namespace airgrain::chain {

using namespace dealii;

namespace {

constexpr types::boundary_id body_id = 0, axis_id = 1, wall_id = 2, inlet_id = 3, outlet_id = 4;

// Geometric ratio q >= 1 of n layers whose first layer is the fraction f of the whole:
// (q - 1) / (q^n - 1) = f (q = 1 when uniform layers are already thinner than f).
double layer_ratio(unsigned n, double f) {
  if (f * n >= 1.0) return 1.0;
  double lo = 1.0 + 1e-12, hi = 2.0;
  auto first = [n](double q) { return (q - 1) / (std::pow(q, double(n)) - 1); };
  while (first(hi) > f) hi *= 2;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (first(mid) > f ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The bead outline (inner curve, xi = 0) and the box/tube boundary it is joined to (outer curve,
// xi = 1), as matching point sequences along eta. See the header for the layout.
struct Outline {
  std::vector<Point<2>> inner, outer;
  unsigned cap_cells = 0; // cells of each end cap (they face the up/downstream blocks)
};

Outline make_outline(const AxisymmetricFlowSettings& s) {
  const auto& c = s.bead_centres;
  const double R = s.bead_radius, b = s.tube_radius, dth = M_PI / s.cells_per_half_circle;
  const std::size_t n = c.size();
  Outline o;
  o.cap_cells = s.cells_per_half_circle / 4;
  auto on_bead = [&](std::size_t i, double th) {
    return Point<2>(R * std::sin(th), c[i] - R * std::cos(th));
  };
  auto push = [&](const Point<2>& in, const Point<2>& out) {
    o.inner.push_back(in);
    o.outer.push_back(out);
  };
  // Upstream cap: the ray from the first centre meets the box bottom z = c0 - b.
  for (unsigned j = 0; j < o.cap_cells; ++j) {
    const double th = j * dth;
    push(on_bead(0, th), Point<2>(b * std::tan(th), c[0] - b));
  }
  const double th_neck = n > 1 ? std::asin(s.neck_radius / R) : 0.0;
  const double zc = R * std::cos(th_neck); // the neck meets a bead at z = centre +- zc
  for (std::size_t i = 0; i < n; ++i) {
    const double th0 = i == 0 ? M_PI / 4 : th_neck,
                 th1 = i + 1 == n ? 3 * M_PI / 4 : M_PI - th_neck;
    const double w0 = i == 0 ? c[0] - b : c[i] - zc, w1 = i + 1 == n ? c[i] + b : c[i] + zc;
    if (i > 0) { // upper half of the neck below this bead: one cell
      const double mid = 0.5 * (c[i - 1] + c[i]);
      push(Point<2>(s.neck_radius, mid), Point<2>(b, mid));
    }
    const unsigned m = std::max(2u, unsigned(std::lround((th1 - th0) / dth)));
    for (unsigned j = 0; j < m; ++j) {
      const double t = double(j) / m;
      push(on_bead(i, th0 + t * (th1 - th0)), Point<2>(b, w0 + t * (w1 - w0)));
    }
    if (i + 1 < n) push(on_bead(i, th1), Point<2>(b, c[i] + zc)); // lower half of the next neck
  }
  // Downstream cap, ending on the axis.
  for (unsigned j = 0; j <= o.cap_cells; ++j) {
    const double th = 3 * M_PI / 4 + j * dth;
    push(on_bead(n - 1, th), Point<2>(j == o.cap_cells ? 0.0 : -b * std::tan(th), c[n - 1] + b));
  }
  return o;
}

void check_settings(const AxisymmetricFlowSettings& s) {
  auto fail = [](const std::string& m) { throw std::invalid_argument("axisymmetric flow: " + m); };
  const auto& c = s.bead_centres;
  if (c.empty()) fail("no bead");
  if (s.cells_per_half_circle < 8 || s.cells_per_half_circle % 4) fail("cells per half circle");
  if (s.degree < 1 || s.degree > 3) fail("degree must be 1, 2 or 3");
  if (s.tube_radius <= 1.2 * s.bead_radius) fail("tube radius must exceed 1.2 bead radii");
  if (s.upstream_length < s.tube_radius || s.downstream_length < s.tube_radius)
    fail("up/downstream lengths must be at least the tube radius");
  for (std::size_t i = 1; i < c.size(); ++i) {
    const double half = 0.5 * (c[i] - c[i - 1]);
    if (half <= 0 || half > s.bead_radius) fail("bead centres must be ascending and touching");
    const double a_overlap = std::sqrt(s.bead_radius * s.bead_radius - half * half);
    if (s.neck_radius <= a_overlap || s.neck_radius > 0.6 * s.bead_radius)
      fail("neck radius must lie between the overlap contact radius and 0.6 R");
  }
}

// The cell [v0 v1 v2 v3] (deal.II lexicographic order) with positive orientation.
CellData<2> make_cell(unsigned v0, unsigned v1, unsigned v2, unsigned v3,
                      const std::vector<Point<2>>& x) {
  CellData<2> cell;
  const Tensor<1, 2> e1 = x[v1] - x[v0], e2 = x[v2] - x[v0];
  if (e1[0] * e2[1] - e1[1] * e2[0] < 0) std::swap(v1, v2);
  cell.vertices = {v0, v1, v2, v3};
  return cell;
}

} // namespace

double clift_grace_weber_drag_coefficient(double re) {
  const double w = std::log10(re);
  return 24.0 / re * (1 + 0.1315 * std::pow(re, 0.82 - 0.05 * w));
}
double schiller_naumann_drag_coefficient(double re) {
  return 24.0 / re * (1 + 0.15 * std::pow(re, 0.687));
}

struct AxisymmetricFlow::Impl {
  AxisymmetricFlowSettings s;
  AxisymmetricFlowResult res;
  Triangulation<2> tria;
  std::vector<std::unique_ptr<SphericalManifold<2>>> manifolds;
  FESystem<2> fe;
  MappingQ<2> mapping;
  DoFHandler<2> dof;
  AffineConstraints<double> zero_constraints;
  std::map<types::global_dof_index, double> boundary_values; // Dirichlet data at full load
  std::vector<int> bead_of_body_dof; // per dof: bead index of a body u_z dof, else -1
  TrilinosWrappers::SparseMatrix jacobian;
  Vector<double> solution, rhs;
  double load = 1.0; // continuation factor on U or p_in
  double z_in = 0, z_out = 0;

  explicit Impl(const AxisymmetricFlowSettings& st)
      : s(st), fe(FE_Q<2>(st.degree), 2, FE_Q<2>(st.degree), 1), mapping(st.degree) {
    check_settings(s);
    make_mesh();
    setup();
  }

  void make_mesh() {
    const Outline o = make_outline(s);
    const unsigned m = unsigned(o.inner.size()) - 1; // cells along eta
    const double R = s.bead_radius, b = s.tube_radius;
    // radial layers: the first one as thick as a cell along the bead surface
    const double h1 = R * M_PI / s.cells_per_half_circle, depth = b - R;
    unsigned nr = s.radial_cells;
    if (nr == 0) {
      const double q = std::exp(M_PI / s.cells_per_half_circle);
      nr = std::max(2u, unsigned(std::ceil(std::log(1 + depth * (q - 1) / h1) / std::log(q))));
    }
    const double q = layer_ratio(nr, h1 / depth);
    std::vector<double> xi(nr + 1);
    for (unsigned k = 0; k <= nr; ++k)
      xi[k] =
          q == 1.0 ? double(k) / nr : (std::pow(q, double(k)) - 1) / (std::pow(q, double(nr)) - 1);

    std::vector<Point<2>> x;
    std::vector<CellData<2>> cells;
    auto o_index = [&](unsigned k, unsigned j) { return j * (nr + 1) + k; };
    for (unsigned j = 0; j <= m; ++j)
      for (unsigned k = 0; k <= nr; ++k)
        x.push_back(o.inner[j] + xi[k] * (o.outer[j] - o.inner[j]));
    for (unsigned j = 0; j < m; ++j)
      for (unsigned k = 0; k < nr; ++k)
        cells.push_back(make_cell(o_index(k, j), o_index(k + 1, j), o_index(k, j + 1),
                                  o_index(k + 1, j + 1), x));
    // Up- and downstream blocks: the cap's outer nodes give the r spacing, uniform cells in z as
    // long as the mean cap cell.
    const double h_ext = b / o.cap_cells;
    auto add_block = [&](bool upstream) {
      const double z_box = upstream ? s.bead_centres.front() - b : s.bead_centres.back() + b;
      const double length = (upstream ? s.upstream_length : s.downstream_length) - b;
      (upstream ? z_in : z_out) = z_box + (upstream ? -length : length);
      if (length <= 1e-12 * b) return;
      const unsigned nz = std::max(1u, unsigned(std::ceil(length / h_ext)));
      std::vector<unsigned> row0(o.cap_cells + 1); // O-block outer nodes on the box side, r up
      for (unsigned j = 0; j <= o.cap_cells; ++j)
        row0[j] = upstream ? o_index(nr, j) : o_index(nr, m - j);
      std::vector<unsigned> prev = row0;
      for (unsigned l = 1; l <= nz; ++l) {
        const double z = z_box + (upstream ? -1.0 : 1.0) * length * l / nz;
        std::vector<unsigned> row(o.cap_cells + 1);
        for (unsigned j = 0; j <= o.cap_cells; ++j) {
          row[j] = unsigned(x.size());
          x.emplace_back(x[row0[j]][0], z);
        }
        for (unsigned j = 0; j < o.cap_cells; ++j)
          cells.push_back(make_cell(prev[j], prev[j + 1], row[j], row[j + 1], x));
        prev = row;
      }
    };
    add_block(true);
    add_block(false);
    SubCellData sub;
    GridTools::delete_unused_vertices(x, cells, sub);
    tria.create_triangulation(x, cells, sub);

    // Boundary ids by position; bead arcs get a SphericalManifold each.
    for (std::size_t i = 0; i < s.bead_centres.size(); ++i)
      manifolds.push_back(std::make_unique<SphericalManifold<2>>(Point<2>(0, s.bead_centres[i])));
    const double tol = 1e-9 * b;
    for (auto& cell : tria.active_cell_iterators())
      for (const unsigned f : cell->face_indices()) {
        if (!cell->face(f)->at_boundary()) continue;
        const auto face = cell->face(f);
        const Point<2> p0 = face->vertex(0), p1 = face->vertex(1), mid = face->center();
        types::boundary_id id = body_id;
        if (std::abs(mid[0]) < tol)
          id = axis_id;
        else if (std::abs(mid[0] - b) < tol)
          id = wall_id;
        else if (std::abs(mid[1] - z_in) < tol)
          id = inlet_id;
        else if (std::abs(mid[1] - z_out) < tol)
          id = outlet_id;
        face->set_boundary_id(id);
        if (id != body_id) continue;
        for (std::size_t i = 0; i < s.bead_centres.size(); ++i) {
          const Point<2> c(0, s.bead_centres[i]);
          if (std::abs(p0.distance(c) - R) < 1e-9 * R && std::abs(p1.distance(c) - R) < 1e-9 * R)
            face->set_manifold_id(types::manifold_id(10 + i));
        }
      }
    for (std::size_t i = 0; i < manifolds.size(); ++i)
      tria.set_manifold(types::manifold_id(10 + i), *manifolds[i]);
    res.n_cells = tria.n_active_cells();
  }

  void setup() {
    dof.reinit(tria);
    dof.distribute_dofs(fe);
    DoFRenumbering::Cuthill_McKee(dof);
    res.n_dofs = dof.n_dofs();
    const FEValuesExtractors::Scalar ur(0), uz(1);
    const ComponentMask both = fe.component_mask(FEValuesExtractors::Vector(0));
    const ComponentMask radial = fe.component_mask(ur);
    // Dirichlet data (full load): body no-slip, axis u_r = 0, wall and inlet per drive.
    const double U = s.drive == FlowDrive::uniform_stream ? s.stream_velocity : 0.0;
    const Functions::ConstantFunction<2> zero(0.0, 3);
    const Functions::ConstantFunction<2> stream(std::vector<double>{0.0, U, 0.0});
    boundary_values.clear();
    VectorTools::interpolate_boundary_values(mapping, dof, body_id, zero, boundary_values, both);
    VectorTools::interpolate_boundary_values(mapping, dof, axis_id, zero, boundary_values, radial);
    VectorTools::interpolate_boundary_values(mapping, dof, wall_id, stream, boundary_values, both);
    if (s.drive == FlowDrive::uniform_stream) {
      VectorTools::interpolate_boundary_values(mapping, dof, inlet_id, stream, boundary_values,
                                               both);
    } else { // parallel in- and outflow, normal traction -p n
      VectorTools::interpolate_boundary_values(mapping, dof, inlet_id, zero, boundary_values,
                                               radial);
      VectorTools::interpolate_boundary_values(mapping, dof, outlet_id, zero, boundary_values,
                                               radial);
    }
    zero_constraints.clear();
    for (const auto& [i, v] : boundary_values) {
      (void)v;
      zero_constraints.add_line(i);
    }
    zero_constraints.close();
    DynamicSparsityPattern dsp(dof.n_dofs());
    DoFTools::make_sparsity_pattern(dof, dsp, zero_constraints, false);
    jacobian.reinit(dsp);
    solution.reinit(dof.n_dofs());
    rhs.reinit(dof.n_dofs());

    // Body u_z dofs by bead (nearest centre), for the reaction forces.
    bead_of_body_dof.assign(dof.n_dofs(), -1);
    const IndexSet body = DoFTools::extract_boundary_dofs(dof, fe.component_mask(uz), {body_id});
    std::map<types::global_dof_index, Point<2>> support;
    DoFTools::map_dofs_to_support_points(mapping, dof, support);
    for (const auto i : body) {
      const double z = support.at(i)[1];
      bead_of_body_dof[i] = int(nearest_bead(z));
    }
  }

  // The bead a point of the body boundary belongs to: the nearest centre along the axis (a neck
  // is split at its mid-plane).
  std::size_t nearest_bead(double z) const {
    std::size_t best = 0;
    for (std::size_t k = 1; k < s.bead_centres.size(); ++k)
      if (std::abs(z - s.bead_centres[k]) < std::abs(z - s.bead_centres[best])) best = k;
    return best;
  }

  void apply_boundary_values(Vector<double>& u, double factor) const {
    for (const auto& [i, v] : boundary_values) u(i) = factor * v;
  }

  // Residual R(U) (rhs = -R) and, when with_matrix, the Jacobian: Newton on the Galerkin terms,
  // tau and the advection velocity frozen in the stabilization terms. When constrained is false
  // the residual is assembled without constraints (for the reaction forces).
  void assemble(bool with_matrix, bool constrained, Vector<double>& residual_out) {
    const unsigned k = s.degree;
    const QGauss<2> quad(k + 2);
    const QGauss<1> face_quad(k + 2);
    FEValues<2> fv(mapping, fe, quad,
                   update_values | update_gradients | update_hessians | update_quadrature_points |
                       update_JxW_values);
    FEFaceValues<2> ffv(mapping, fe, face_quad,
                        update_values | update_quadrature_points | update_JxW_values);
    const unsigned dpc = fe.n_dofs_per_cell(), nq = quad.size();
    FullMatrix<double> cm(dpc, dpc);
    Vector<double> cr(dpc);
    std::vector<types::global_dof_index> ids(dpc);
    std::vector<Vector<double>> val(nq, Vector<double>(3));
    std::vector<std::vector<Tensor<1, 2>>> grad(nq, std::vector<Tensor<1, 2>>(3));
    std::vector<std::vector<Tensor<2, 2>>> hess(nq, std::vector<Tensor<2, 2>>(3));
    // shape data per dof: component, value, gradient, Laplacian part
    std::vector<unsigned> comp(dpc);
    std::vector<double> phi(dpc), lap(dpc);
    std::vector<Tensor<1, 2>> dphi(dpc);
    const double rho = s.stokes ? 0.0 : s.density, mu = s.viscosity, nu = s.viscosity / s.density;
    const double p_in = s.drive == FlowDrive::pressure_drop ? load * s.inlet_pressure : 0.0;
    if (with_matrix) jacobian = 0;
    residual_out = 0;
    for (const auto& cell : dof.active_cell_iterators()) {
      fv.reinit(cell);
      cell->get_dof_indices(ids);
      fv.get_function_values(solution, val);
      fv.get_function_gradients(solution, grad);
      fv.get_function_hessians(solution, hess);
      cm = 0;
      cr = 0;
      const double h = std::sqrt(cell->measure()) / k; // element length over the degree
      for (unsigned q = 0; q < nq; ++q) {
        const double r = fv.quadrature_point(q)[0], w = fv.JxW(q) * r;
        const Tensor<1, 2> u({val[q](0), val[q](1)});
        const double ur = u[0], uz = u[1], p = val[q](2);
        const Tensor<1, 2> gr = grad[q][0], gz = grad[q][1], gp = grad[q][2];
        const double div = gr[0] + ur / r + gz[1];
        const Tensor<1, 2> conv({u * gr, u * gz});
        // Strong residual R_M = rho u.grad u + grad p - mu (Lap u_r - u_r/r^2, Lap u_z).
        const double lap_r = trace(hess[q][0]) + gr[0] / r - ur / (r * r);
        const double lap_z = trace(hess[q][1]) + gz[0] / r;
        const Tensor<1, 2> RM(
            {rho * conv[0] + gp[0] - mu * lap_r, rho * conv[1] + gp[1] - mu * lap_z});
        // Tezduyar (1991), Tezduyar & Osawa (2000), steady: tau_SUPG = tau_PSPG =
        // [(2|u|/h)^2 + (4 nu/h^2)^2]^(-1/2); LSIC nu_C = (h/2)|u| z(Re_h), z = min(Re_h/3, 1).
        const double un = s.stokes ? 0.0 : u.norm();
        const double tau = 1.0 / std::sqrt(std::pow(2 * un / h, 2) + std::pow(4 * nu / h / h, 2));
        const double re_h = un * h / (2 * nu);
        const double nu_c = 0.5 * h * un * std::min(re_h / 3.0, 1.0);
        // strain of the solution: eps_rr, eps_zz, eps_rz, eps_tt
        const double e_rr = gr[0], e_zz = gz[1], e_rz = 0.5 * (gr[1] + gz[0]), e_tt = ur / r;
        for (unsigned i = 0; i < dpc; ++i) {
          comp[i] = fe.system_to_component_index(i).first;
          phi[i] = fv.shape_value(i, q);
          dphi[i] = fv.shape_grad(i, q);
          const double lp = trace(fv.shape_hessian(i, q)) + dphi[i][0] / r;
          lap[i] = comp[i] == 0 ? lp - phi[i] / (r * r) : comp[i] == 1 ? lp : 0.0;
        }
        for (unsigned i = 0; i < dpc; ++i) {
          const unsigned ci = comp[i];
          // test function pieces
          double v_div = 0, galerkin = 0;
          Tensor<1, 2> stab; // tau (u.grad v + grad q / rho) as a vector over momentum components
          if (ci < 2) {
            v_div = dphi[i][ci] + (ci == 0 ? phi[i] / r : 0.0);
            const double ve_rr = ci == 0 ? dphi[i][0] : 0, ve_zz = ci == 1 ? dphi[i][1] : 0;
            const double ve_rz = 0.5 * dphi[i][1 - ci], ve_tt = ci == 0 ? phi[i] / r : 0;
            galerkin = rho * conv[ci] * phi[i] +
                       2 * mu * (e_rr * ve_rr + e_zz * ve_zz + 2 * e_rz * ve_rz + e_tt * ve_tt) -
                       p * v_div + rho * nu_c * div * v_div;
            stab[ci] = s.stokes ? 0.0 : tau * (u * dphi[i]); // SUPG
          } else {
            galerkin = phi[i] * div;
            stab = tau / s.density * dphi[i];
          }
          cr(i) -= (galerkin + stab * RM) * w;
          if (!with_matrix) continue;
          for (unsigned j = 0; j < dpc; ++j) {
            const unsigned cj = comp[j];
            // linearised pieces of the trial function j
            double d_div = 0;
            Tensor<1, 2> d_conv, d_RM;
            double d_p = 0;
            if (cj < 2) {
              d_div = dphi[j][cj] + (cj == 0 ? phi[j] / r : 0.0);
              d_conv = Tensor<1, 2>({phi[j] * gr[cj], phi[j] * gz[cj]}); // du . grad u
              d_conv[cj] += u * dphi[j];                                 // u . grad du
              d_RM[cj] = rho * (u * dphi[j]) - mu * lap[j];
            } else {
              d_p = phi[j];
              d_RM = dphi[j];
            }
            double g = 0;
            if (ci < 2) {
              const double ve_rr = ci == 0 ? dphi[i][0] : 0, ve_zz = ci == 1 ? dphi[i][1] : 0;
              const double ve_rz = 0.5 * dphi[i][1 - ci], ve_tt = ci == 0 ? phi[i] / r : 0;
              double de_rr = 0, de_zz = 0, de_rz = 0, de_tt = 0;
              if (cj < 2) {
                de_rr = cj == 0 ? dphi[j][0] : 0;
                de_zz = cj == 1 ? dphi[j][1] : 0;
                de_rz = 0.5 * dphi[j][1 - cj];
                de_tt = cj == 0 ? phi[j] / r : 0;
              }
              g = rho * d_conv[ci] * phi[i] +
                  2 * mu * (de_rr * ve_rr + de_zz * ve_zz + 2 * de_rz * ve_rz + de_tt * ve_tt) -
                  d_p * v_div + rho * nu_c * d_div * v_div;
            } else {
              g = phi[i] * d_div;
            }
            cm(i, j) += (g + stab * d_RM) * w;
          }
        }
      }
      // Pressure inlet: the traction -p_in n (n = -e_z) gives + p_in v_z on the right-hand side.
      if (p_in != 0.0)
        for (const unsigned f : cell->face_indices()) {
          if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != inlet_id) continue;
          ffv.reinit(cell, f);
          for (unsigned q = 0; q < face_quad.size(); ++q)
            for (unsigned i = 0; i < dpc; ++i)
              if (fe.system_to_component_index(i).first == 1)
                cr(i) += p_in * ffv.shape_value(i, q) * ffv.JxW(q) * ffv.quadrature_point(q)[0];
        }
      if (constrained) {
        if (with_matrix)
          zero_constraints.distribute_local_to_global(cm, cr, ids, jacobian, residual_out);
        else
          zero_constraints.distribute_local_to_global(cr, ids, residual_out);
      } else {
        for (unsigned i = 0; i < dpc; ++i) residual_out(ids[i]) += cr(i);
      }
    }
    if (with_matrix) jacobian.compress(VectorOperation::add);
  }

  // Solve J x = b: GMRES with ILU or AMG, the direct Amesos solve below the size threshold or
  // when GMRES does not converge.
  void linear_solve(Vector<double>& x, const Vector<double>& b) {
    x = 0;
    bool done = false;
    if (s.linear_solver != FlowLinearSolver::direct && dof.n_dofs() >= s.direct_below_dofs) {
      SolverControl control(s.max_linear_iterations, s.linear_tolerance * b.l2_norm());
      SolverGMRES<Vector<double>> gmres(control,
                                        SolverGMRES<Vector<double>>::AdditionalData(200, true));
      try {
        if (s.linear_solver == FlowLinearSolver::gmres_ilu) {
          TrilinosWrappers::PreconditionILU ilu;
          ilu.initialize(jacobian, TrilinosWrappers::PreconditionILU::AdditionalData(2, 0, 1, 0));
          gmres.solve(jacobian, x, b, ilu);
        } else {
          TrilinosWrappers::PreconditionAMG amg;
          TrilinosWrappers::PreconditionAMG::AdditionalData data;
          data.elliptic = false;
          data.higher_order_elements = s.degree > 1;
          data.smoother_sweeps = 2;
          data.aggregation_threshold = 0.02;
          amg.initialize(jacobian, data);
          gmres.solve(jacobian, x, b, amg);
        }
        done = true;
      } catch (const SolverControl::NoConvergence&) {
        x = 0;
      }
      res.linear_iterations += control.last_step();
    }
    if (!done) {
      SolverControl control(1, 0);
      TrilinosWrappers::SolverDirect direct(control);
      direct.solve(jacobian, x, b);
      ++res.direct_solves;
    }
  }

  double residual_norm() {
    assemble(false, true, rhs);
    return rhs.l2_norm();
  }

  void newton(double factor) {
    load = factor;
    apply_boundary_values(solution, factor);
    double r0 = residual_norm(), r = r0;
    if (!std::isfinite(r0)) throw std::runtime_error("non-finite residual");
    if (r0 == 0.0) return;
    Vector<double> step(dof.n_dofs()), trial(dof.n_dofs());
    for (unsigned it = 0; it < s.max_newton_iterations; ++it) {
      assemble(true, true, rhs);
      linear_solve(step, rhs);
      zero_constraints.distribute(step);
      ++res.newton_iterations;
      // Backtracking on ||R||: halve the step until the residual decreases.
      double alpha = 1.0, r_new = 0;
      for (int ls = 0; ls < 8; ++ls) {
        trial = solution;
        trial.add(alpha, step);
        std::swap(trial, solution);
        r_new = residual_norm();
        if (std::isfinite(r_new) && r_new < (1 - 1e-4 * alpha) * r) break;
        std::swap(trial, solution);
        alpha *= 0.5;
        r_new = std::numeric_limits<double>::infinity();
      }
      if (!std::isfinite(r_new)) {
        res.final_residual = r / r0;
        throw std::runtime_error("line search failed at Newton iteration " +
                                 std::to_string(it + 1) +
                                 " (||R||/||R0|| = " + std::to_string(r / r0) + ")");
      }
      r = r_new;
      res.final_residual = r / r0;
      if (r <= s.newton_tolerance * r0 || step.l2_norm() * alpha <= 1e-13 * solution.l2_norm())
        return;
    }
    throw std::runtime_error(
        "Newton did not converge in " + std::to_string(s.max_newton_iterations) +
        " iterations (||R||/||R0|| = " + std::to_string(res.final_residual) + ")");
  }

  void compute_forces() {
    const std::size_t n = s.bead_centres.size();
    res.bead_force.assign(n, BodyForce{});
    Vector<double> full(dof.n_dofs());
    assemble(false, false, full); // full = -R(U) without constraints
    // Weak residual with the test function e_z on the bead: R(w) = -F_z (see docs/chain.md).
    for (types::global_dof_index i = 0; i < dof.n_dofs(); ++i)
      if (bead_of_body_dof[i] >= 0) res.bead_force[bead_of_body_dof[i]].axial += 2 * M_PI * full(i);
    // Surface integral of the traction sigma n_b (n_b out of the bead = - fluid normal).
    const QGauss<1> fq(s.degree + 2);
    FEFaceValues<2> ffv(mapping, fe, fq,
                        update_values | update_gradients | update_normal_vectors |
                            update_quadrature_points | update_JxW_values);
    std::vector<Vector<double>> val(fq.size(), Vector<double>(3));
    std::vector<std::vector<Tensor<1, 2>>> grad(fq.size(), std::vector<Tensor<1, 2>>(3));
    double in_p = 0, in_a = 0, out_p = 0, out_a = 0;
    res.flow_rate = 0;
    res.wall_axial_force = 0;
    for (const auto& cell : dof.active_cell_iterators())
      for (const unsigned f : cell->face_indices()) {
        if (!cell->face(f)->at_boundary()) continue;
        const auto id = cell->face(f)->boundary_id();
        if (id == axis_id) continue;
        ffv.reinit(cell, f);
        ffv.get_function_values(solution, val);
        ffv.get_function_gradients(solution, grad);
        for (unsigned q = 0; q < fq.size(); ++q) {
          const double r = ffv.quadrature_point(q)[0], w = 2 * M_PI * r * ffv.JxW(q);
          if (id == inlet_id) {
            in_p += val[q](2) * w;
            in_a += w;
            continue;
          }
          if (id == outlet_id) {
            out_p += val[q](2) * w;
            out_a += w;
            res.flow_rate += val[q](1) * w;
            continue;
          }
          const Tensor<1, 2> nb = -ffv.normal_vector(q);
          if (id == wall_id) { // force of the air on the tube wall (n_b out of the wall)
            const double e_zz = grad[q][1][1], e_rz = 0.5 * (grad[q][0][1] + grad[q][1][0]);
            res.wall_axial_force +=
                (-val[q](2) * nb[1] + 2 * s.viscosity * (e_rz * nb[0] + e_zz * nb[1])) * w;
            continue;
          }
          const double z = ffv.quadrature_point(q)[1];
          const std::size_t best = nearest_bead(z);
          const double e_zz = grad[q][1][1], e_rz = 0.5 * (grad[q][0][1] + grad[q][1][0]);
          res.bead_force[best].axial_pressure += -val[q](2) * nb[1] * w;
          res.bead_force[best].axial_viscous += 2 * s.viscosity * (e_rz * nb[0] + e_zz * nb[1]) * w;
        }
      }
    res.inlet_mean_pressure = in_a > 0 ? in_p / in_a : 0;
    res.outlet_mean_pressure = out_a > 0 ? out_p / out_a : 0;
    res.max_velocity = 0;
    // max |u| over the vertices of the cells
    for (const auto& cell : dof.active_cell_iterators())
      for (const unsigned v : cell->vertex_indices()) {
        const double a = solution(cell->vertex_dof_index(v, 0)),
                     c = solution(cell->vertex_dof_index(v, 1));
        res.max_velocity = std::max(res.max_velocity, std::hypot(a, c));
      }
  }
};

AxisymmetricFlow::AxisymmetricFlow(const AxisymmetricFlowSettings& s)
    : impl_(std::make_unique<Impl>(s)) {}
AxisymmetricFlow::~AxisymmetricFlow() = default;

const AxisymmetricFlowResult& AxisymmetricFlow::solve() {
  auto& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  m.res.converged = false;
  m.res.message.clear();
  try {
    // Continuation on the load (U or p_in): equal steps; a step whose Newton iteration fails is
    // retried from the last converged state with half the increment, at most max_step_halvings
    // times in a row.
    const double step0 = 1.0 / std::max(1u, m.s.continuation_steps);
    double done = 0, step = step0;
    unsigned halvings = 0;
    Vector<double> last = m.solution;
    while (done < 1.0 - 1e-12) {
      const double target = std::min(1.0, done + step);
      try {
        m.newton(target);
        done = target;
        last = m.solution;
        halvings = 0;
        step = std::min(step0, 2 * step);
      } catch (const std::exception& e) {
        if (++halvings > m.s.max_step_halvings)
          throw std::runtime_error(std::string(e.what()) + " at load " + std::to_string(target) +
                                   " after " + std::to_string(halvings - 1) + " step halvings");
        m.solution = last;
        step *= 0.5;
      }
    }
    m.compute_forces();
    m.res.converged = true;
  } catch (const std::exception& e) {
    m.res.message = e.what();
  }
  m.res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m.res;
}

const AxisymmetricFlowResult& AxisymmetricFlow::result() const {
  return impl_->res;
}

AxisymmetricFlow::Raster AxisymmetricFlow::raster(int nr, int nz, double r_lo, double r_hi,
                                                  double z_lo, double z_hi) const {
  const auto& m = *impl_;
  Raster out;
  out.speed.assign(std::size_t(nr) * nz, std::numeric_limits<double>::quiet_NaN());
  out.pressure = out.speed;
  const double dr = (r_hi - r_lo) / nr, dz = (z_hi - z_lo) / nz;
  std::vector<types::global_dof_index> ids(m.fe.n_dofs_per_cell());
  for (const auto& cell : m.dof.active_cell_iterators()) {
    // pixel centres inside the cell's bounding box (the box of its mapped support points)
    Point<2> lo = cell->vertex(0), hi = cell->vertex(0);
    for (const unsigned v : cell->vertex_indices())
      for (unsigned d = 0; d < 2; ++d) {
        lo[d] = std::min(lo[d], cell->vertex(v)[d]);
        hi[d] = std::max(hi[d], cell->vertex(v)[d]);
      }
    const double pad = 0.25 * (hi - lo).norm(); // curved edges bulge outside the vertex box
    const int i0 = std::max(0, int(std::floor((lo[0] - pad - r_lo) / dr)));
    const int i1 = std::min(nr - 1, int(std::ceil((hi[0] + pad - r_lo) / dr)));
    const int j0 = std::max(0, int(std::floor((lo[1] - pad - z_lo) / dz)));
    const int j1 = std::min(nz - 1, int(std::ceil((hi[1] + pad - z_lo) / dz)));
    if (i0 > i1 || j0 > j1) continue;
    cell->get_dof_indices(ids);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::size_t k = std::size_t(j) * nr + i;
        if (!std::isnan(out.speed[k])) continue;
        const Point<2> x(r_lo + (i + 0.5) * dr, z_lo + (j + 0.5) * dz);
        Point<2> xi;
        try {
          xi = m.mapping.transform_real_to_unit_cell(cell, x);
        } catch (...) {
          continue;
        }
        if (!GeometryInfo<2>::is_inside_unit_cell(xi, 1e-9)) continue;
        double v[3] = {0, 0, 0};
        for (unsigned a = 0; a < ids.size(); ++a)
          v[m.fe.system_to_component_index(a).first] +=
              m.solution(ids[a]) * m.fe.shape_value(a, xi);
        out.speed[k] = std::hypot(v[0], v[1]);
        out.pressure[k] = v[2];
      }
  }
  return out;
}

void AxisymmetricFlow::write_vtu(const std::string& path) const {
  const auto& m = *impl_;
  DataOut<2> out;
  out.attach_dof_handler(m.dof);
  std::vector<std::string> names{"velocity", "velocity", "pressure"};
  std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds{
      DataComponentInterpretation::component_is_part_of_vector,
      DataComponentInterpretation::component_is_part_of_vector,
      DataComponentInterpretation::component_is_scalar};
  out.add_data_vector(m.solution, names, DataOut<2>::type_dof_data, kinds);
  out.build_patches(m.mapping, m.s.degree, DataOut<2>::curved_boundary);
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  out.write_vtu(f);
}

} // namespace airgrain::chain
