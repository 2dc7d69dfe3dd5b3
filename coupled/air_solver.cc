#include "coupled/air_solver.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace airgrain {

namespace {

// Neighbour of node q of component c across side s (0: low, 1: high) of direction d, with the
// sign of its value: periodic wrap; along c beyond an open side the last face (zero gradient);
// across a wall the mirror node with sign -1 (no slip half a cell away); across an open side the
// mirror node with sign +1 (zero gradient).
struct Neighbor {
  int q[3];
  double sign;
};

Neighbor neighbor(const AirGrid& g, int c, const int q[3], int d, int s) {
  Neighbor nb{{q[0], q[1], q[2]}, 1.0};
  int& r = nb.q[d];
  r += s == 0 ? -1 : 1;
  const int m = g.nodes(c, d);
  if (g.periodic(d)) {
    r = (r % m + m) % m;
  } else if (d == c) {
    r = std::clamp(r, 0, m - 1);
  } else if (r < 0 || r >= m) {
    r = r < 0 ? 0 : m - 1;
    if (g.side[d][s] == AirBoundary::wall) nb.sign = -1.0;
  }
  return nb;
}

// Preconditioned BiCGStab (van der Vorst 1992) with a diagonal (Jacobi) preconditioner.
int bicgstab(const std::function<void(const std::vector<double>&, std::vector<double>&)>& A,
             const std::vector<double>& inv_diag, const std::vector<double>& b,
             std::vector<double>& x, double tol, int max_it) {
  const std::size_t n = b.size();
  std::vector<double> r(n), r0(n), p(n, 0.0), v(n, 0.0), s(n), t(n), y(n), z(n);
  auto dotp = [&](const std::vector<double>& a, const std::vector<double>& c) {
    double acc = 0;
    for (std::size_t i = 0; i < n; ++i) acc += a[i] * c[i];
    return acc;
  };
  A(x, r);
  for (std::size_t i = 0; i < n; ++i) r[i] = b[i] - r[i];
  r0 = r;
  const double bnorm = std::sqrt(dotp(b, b));
  if (bnorm == 0) {
    std::fill(x.begin(), x.end(), 0.0);
    return 0;
  }
  double rho = 1, alpha = 1, omega = 1;
  for (int it = 0; it < max_it; ++it) {
    if (std::sqrt(dotp(r, r)) <= tol * bnorm) return it;
    const double rho_new = dotp(r0, r);
    if (rho_new == 0) return it;
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    for (std::size_t i = 0; i < n; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
    for (std::size_t i = 0; i < n; ++i) y[i] = inv_diag[i] * p[i];
    A(y, v);
    alpha = rho / dotp(r0, v);
    for (std::size_t i = 0; i < n; ++i) s[i] = r[i] - alpha * v[i];
    for (std::size_t i = 0; i < n; ++i) z[i] = inv_diag[i] * s[i];
    A(z, t);
    const double tt = dotp(t, t);
    omega = tt > 0 ? dotp(t, s) / tt : 0.0;
    for (std::size_t i = 0; i < n; ++i) x[i] += alpha * y[i] + omega * z[i];
    for (std::size_t i = 0; i < n; ++i) r[i] = s[i] - omega * t[i];
    if (omega == 0) return it + 1;
  }
  return max_it;
}

// Calls f(i, j, k, P) for every node of component c (c = -1: cells), P its index.
template <class F> void for_each_node(const AirGrid& g, int c, F&& f) {
  const std::array<int, 3> m = c < 0 ? g.n : g.dims(c);
  for (int k = 0; k < m[2]; ++k)
    for (int j = 0; j < m[1]; ++j)
      for (int i = 0; i < m[0]; ++i)
        f(i, j, k, c < 0 ? g.cell_index(i, j, k) : g.face_index(c, i, j, k));
}

// Index along d of a pressure-cell or face node, wrapped (periodic) or clamped into [0, m).
int wrap_or_clamp(const AirGrid& g, int d, int q, int m) {
  return g.periodic(d) ? (q % m + m) % m : std::clamp(q, 0, m - 1);
}

// Calls f(d, s, neighbour, N, kappa_f A / dist) for the six control-volume faces of node q (index
// P) of component c: the viscous link of the flux kappa_f A (u_P - u_N)/dist, kappa_f the mean of
// the two nodes' phi mu_eff, A and dist with the grid's metric.
template <class F>
void for_each_link(const AirGrid& g, const std::vector<double>& kappa, int c, const int q[3],
                   std::size_t P, F&& f) {
  const double r = g.radius(c, q[1]);
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s) {
      const Neighbor nb = neighbor(g, c, q, d, s);
      const std::size_t N = g.face_index(c, nb.q[0], nb.q[1], nb.q[2]);
      f(d, s, nb, N,
        0.5 * (kappa[P] + kappa[N]) * g.face_area(c, q[1], d, s) / g.step_length(d, r));
    }
}

} // namespace

AirSolver::AirSolver(const AirGrid& grid, const AirProperties& props)
    : grid_(grid), props_(props), poisson_(grid) {
  u.resize(grid_);
  u_old_.resize(grid_);
  ext_.resize(grid_);
  last_drag_.resize(grid_);
  phi_face.resize(grid_, 1.0);
  phi_face_now_ = phi_face_old_ = phi_face;
  beta.resize(grid_);
  beta_ug.resize(grid_);
  force.resize(grid_);
  flux_.resize(grid_);
  p.assign(grid_.n_cells(), 0.0);
  phi_cell.assign(grid_.n_cells(), 1.0);
  phi_cell_now_ = phi_cell;
  phi_cell_old_ = phi_cell;
  mu_eff_cell_.assign(grid_.n_cells(), props_.viscosity);
  for (int c = 0; c < 3; ++c) {
    diag_[c].assign(grid_.n_faces(c), 0.0);
    op_diag_[c].assign(grid_.n_faces(c), 0.0);
    visc_[c].assign(grid_.n_faces(c), 0.0);
    for (int d = 0; d < 3; ++d) adv_[c][d].assign(grid_.n_faces(c), 0.0);
    for (int e = 0; e < 6; ++e) cv_flux_[c][e].assign(grid_.n_faces(c), 0.0);
  }
}

double AirSolver::ghost_value(const FaceFields& f, int c, int i, int j, int k) const {
  const AirGrid& g = grid_;
  int q[3] = {i, j, k};
  double s = 1;
  for (int d = 0; d < 3; ++d) {
    const int m = g.nodes(c, d);
    if (g.periodic(d)) {
      q[d] = (q[d] % m + m) % m;
    } else if (d == c) {
      q[d] = std::clamp(q[d], 0, m - 1);
    } else if (q[d] < 0) {
      q[d] = 0;
      if (g.side[d][0] == AirBoundary::wall) s = -s;
    } else if (q[d] >= m) {
      q[d] = m - 1;
      if (g.side[d][1] == AirBoundary::wall) s = -s;
    }
  }
  return s * f.c[c][g.face_index(c, q[0], q[1], q[2])];
}

Vec3 AirSolver::cell_velocity(int i, int j, int k) const {
  Vec3 v;
  for (int c = 0; c < 3; ++c) {
    int b[3] = {i, j, k};
    b[c] += 1;
    v[c] = 0.5 * (ghost_value(u, c, i, j, k) + ghost_value(u, c, b[0], b[1], b[2]));
  }
  return v;
}

void AirSolver::cell_gradient(const FaceFields& vel, int i, int j, int k, double G[3][3]) const {
  const AirGrid& g = grid_;
  const double r = g.radius(-1, j);
  auto ubar = [&](int c, const int q[3]) {
    int b[3] = {q[0], q[1], q[2]};
    b[c] += 1;
    return 0.5 * (ghost_value(vel, c, q[0], q[1], q[2]) + ghost_value(vel, c, b[0], b[1], b[2]));
  };
  const int q[3] = {i, j, k};
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) {
      int a[3] = {i, j, k}, b[3] = {i, j, k};
      if (d == c) { // the two faces of the cell
        b[c] += 1;
        G[c][d] = (ghost_value(vel, c, b[0], b[1], b[2]) - ghost_value(vel, c, i, j, k)) /
                  g.step_length(d, r);
      } else { // central over the neighbouring cells
        a[d] -= 1;
        b[d] += 1;
        G[c][d] = (ubar(c, b) - ubar(c, a)) / (2 * g.step_length(d, r));
      }
    }
  if (g.cylindrical()) {
    // (grad u)_theta,theta = (1/r) du_theta/dtheta + u_r/r, (grad u)_theta,r... in the order
    // (component, direction): (r, theta) = (1/r) du_r/dtheta - u_theta/r (Bird et al. Table B.6)
    G[0][0] += ubar(1, q) / r;
    G[1][0] -= ubar(0, q) / r;
  }
}

Vec3 AirSolver::cell_vorticity(int i, int j, int k) const {
  double G[3][3];
  cell_gradient(u, i, j, k, G);
  const Vec3 w{G[2][1] - G[1][2], G[0][2] - G[2][0], G[1][0] - G[0][1]};
  // (x, y, z) is right-handed, (theta, r, z) left-handed: the curl changes sign
  return grid_.cylindrical() ? -1.0 * w : w;
}

void AirSolver::pressure_gradient(FaceFields& grad) const {
  const AirGrid& g = grid_;
  grad.resize(g);
  for (int c = 0; c < 3; ++c)
    for_each_node(g, c, [&](int i, int j, int k, std::size_t f) {
      int q[3] = {i, j, k};
      if (g.fixed_face(c, q[c])) return;
      int lo[3] = {i, j, k};
      lo[c] -= 1;
      const double dist = g.step_length(c, g.radius(c, j));
      if (g.periodic(c)) {
        lo[c] = (lo[c] + g.n[c]) % g.n[c];
        grad.c[c][f] =
            (p[g.cell_index(q[0], q[1], q[2])] - p[g.cell_index(lo[0], lo[1], lo[2])]) / dist;
      } else if (q[c] == g.n[c]) { // open high side: p = 0 on the face
        grad.c[c][f] = (0.0 - p[g.cell_index(lo[0], lo[1], lo[2])]) / (0.5 * dist);
      } else if (q[c] == 0) { // open low side
        grad.c[c][f] = (p[g.cell_index(q[0], q[1], q[2])] - 0.0) / (0.5 * dist);
      } else {
        grad.c[c][f] =
            (p[g.cell_index(q[0], q[1], q[2])] - p[g.cell_index(lo[0], lo[1], lo[2])]) / dist;
      }
    });
}

void AirSolver::compute_eddy_viscosity(const FaceFields& vel) {
  const AirGrid& g = grid_;
  if (props_.smagorinsky <= 0) {
    std::fill(mu_eff_cell_.begin(), mu_eff_cell_.end(), props_.viscosity);
    return;
  }
  for_each_node(g, -1, [&](int i, int j, int k, std::size_t P) {
    double G[3][3];
    cell_gradient(vel, i, j, k, G);
    double ss = 0;
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) {
        const double s = 0.5 * (G[c][d] + G[d][c]);
        ss += s * s;
      }
    // Smagorinsky (1963): nu_t = (C_s Delta)^2 |S|, |S| = sqrt(2 S:S), Delta^3 the cell volume
    const double cs_delta = props_.smagorinsky * std::cbrt(g.volume(-1, j));
    mu_eff_cell_[P] = props_.viscosity + props_.density * cs_delta * cs_delta * std::sqrt(2 * ss);
  });
}

void AirSolver::apply_momentum(int c, const std::vector<double>& x, std::vector<double>& y) const {
  const AirGrid& g = grid_;
  for_each_node(g, c, [&](int i, int j, int k, std::size_t P) {
    const int q[3] = {i, j, k};
    if (g.fixed_face(c, q[c])) {
      y[P] = x[P];
      return;
    }
    double acc = 0;
    for_each_link(g, visc_[c], c, q, P,
                  [&](int d, int s, const Neighbor& nb, std::size_t N, double kappa_geo) {
                    const double xn = nb.sign * x[N];
                    // div(phi mu_eff grad u): flux kappa_f A (u_P - u_N)/dist
                    acc += kappa_geo * (x[P] - xn);
                    // div(rho phi u~ u): outgoing mass flux times the mean of the two nodes
                    if (props_.convection)
                      acc += (s == 1 ? 1 : -1) * cv_flux_[c][2 * d + s][P] * 0.5 * (x[P] + xn);
                  });
    y[P] = op_diag_[c][P] * x[P] + acc / g.volume(c, j);
  });
}

void AirSolver::advecting_velocity(const FaceFields& vel) {
  const AirGrid& g = grid_;
  for (int c = 0; c < 3; ++c)
    for_each_node(g, c, [&](int i, int j, int k, std::size_t P) {
      for (int d = 0; d < 3; ++d) {
        if (d == c) {
          adv_[c][d][P] = vel.c[c][P];
          continue;
        }
        // u_d at the node of c: mean of the four u_d nodes around it
        double acc = 0;
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) {
            int r[3] = {i, j, k};
            r[c] += a - 1;
            r[d] += b;
            acc += ghost_value(vel, d, r[0], r[1], r[2]);
          }
        adv_[c][d][P] = 0.25 * acc;
      }
    });
}

void AirSolver::mass_fluxes() {
  const AirGrid& g = grid_;
  const double rho = props_.density;
  // rho phi u~ A through the pressure-cell faces (zero through walls: u~ = 0 there)
  for (int d = 0; d < 3; ++d)
    for_each_node(g, d, [&](int, int j, int, std::size_t f) {
      flux_.c[d][f] = rho * phi_face.c[d][f] * ext_.c[d][f] * g.flux_area(d, j);
    });
  // through the faces of the control volume of each node of c: the mean of the two pressure-cell
  // face fluxes it is made of (so neighbouring control volumes share one flux: they telescope)
  for (int c = 0; c < 3; ++c)
    for_each_node(g, c, [&](int i, int j, int k, std::size_t P) {
      for (int d = 0; d < 3; ++d)
        for (int s = 0; s < 2; ++s) {
          double acc = 0;
          for (int a = 0; a < 2; ++a) {
            int q[3] = {i, j, k};
            if (d == c) {
              q[c] = wrap_or_clamp(g, c, q[c] - 1 + s + a, g.nodes(c, c));
            } else {
              q[c] = wrap_or_clamp(g, c, q[c] - 1 + a, g.n[c]);
              q[d] = wrap_or_clamp(g, d, q[d] + s, g.nodes(d, d));
            }
            acc += flux_.c[d][g.face_index(d, q[0], q[1], q[2])];
          }
          cv_flux_[c][2 * d + s][P] = 0.5 * acc;
        }
    });
}

void AirSolver::curvature_terms(int c, std::vector<double>& rhs) {
  // the curvature terms of the cylindrical momentum equations (air_solver.h): implicit parts in
  // op_diag_, explicit parts with the extrapolated velocity in rhs
  const AirGrid& g = grid_;
  if (!g.cylindrical() || c == 2) return;
  const double rho = props_.density, dth = g.h[0];
  for_each_node(g, c, [&](int i, int j, int k, std::size_t P) {
    const int q[3] = {i, j, k};
    if (g.fixed_face(c, q[c])) return;
    const double r = g.radius(c, j), kappa = visc_[c][P];
    op_diag_[c][P] += kappa / (r * r); // -kappa u_c / r^2
    // d u_other / dtheta at the node: the other component averaged onto the two theta-neighbour
    // positions of the node
    const int o = 1 - c;
    auto pair_mean = [&](int di) {
      int a[3] = {i + di, j, k}, b[3] = {i + di, j, k};
      if (c == 0) { // u_r at the cell i + di - 1 + 1/2... : r faces j and j+1 of the cell
        a[0] = b[0] = i + di - 1;
        b[1] = j + 1;
      } else { // u_theta at theta faces of the cells j-1 and j
        a[1] = j - 1;
      }
      return 0.5 *
             (ghost_value(ext_, o, a[0], a[1], a[2]) + ghost_value(ext_, o, b[0], b[1], b[2]));
    };
    const double dudth = (pair_mean(1) - pair_mean(0)) / dth;
    if (c == 0) {
      if (props_.convection) op_diag_[c][P] += rho * phi_face.c[0][P] * adv_[0][1][P] / r;
      rhs[P] += kappa * 2 / (r * r) * dudth;
    } else {
      if (props_.convection) rhs[P] += rho * phi_face.c[1][P] * std::pow(adv_[1][0][P], 2) / r;
      rhs[P] -= kappa * 2 / (r * r) * dudth;
    }
  });
}

int AirSolver::solve_momentum(int c, const std::vector<double>& rhs, std::vector<double>& x) {
  const AirGrid& g = grid_;
  std::vector<double> inv_diag(g.n_faces(c), 1.0);
  for_each_node(g, c, [&](int i, int j, int k, std::size_t P) {
    const int q[3] = {i, j, k};
    if (g.fixed_face(c, q[c])) return;
    double dg = 0;
    for_each_link(g, visc_[c], c, q, P,
                  [&](int, int, const Neighbor& nb, std::size_t N, double kappa_geo) {
                    dg += kappa_geo * (1 - (N == P ? nb.sign : 0.0));
                  });
    inv_diag[P] = 1.0 / (op_diag_[c][P] + dg / g.volume(c, j));
  });
  return bicgstab(
      [&](const std::vector<double>& a, std::vector<double>& b) { apply_momentum(c, a, b); },
      inv_diag, rhs, x, 1e-12, 500);
}

Vec3 AirSolver::momentum_of(const FaceFields& vel, const FaceFields& phi) const {
  Vec3 m;
  for (int c = 0; c < 3; ++c)
    for_each_node(grid_, c, [&](int, int j, int, std::size_t f) {
      m[c] += props_.density * phi.c[c][f] * vel.c[c][f] * grid_.volume(c, j);
    });
  return m;
}

AirStepInfo AirSolver::step(double dt, const Vec3& g_eff) {
  const AirGrid& g = grid_;
  const double rho = props_.density;
  AirStepInfo info;
  const bool bdf2 = steps_ > 0 && std::abs(dt - dt_) <= 1e-12 * dt;
  dt_ = dt;
  gamma0_ = bdf2 ? 1.5 : 1.0;
  if (!ledger_started_) {
    momentum_now_ = momentum_ledger_ = momentum_of(u, phi_face_now_);
    ledger_started_ = true;
  }
  // extrapolated velocity 2u^n - u^(n-1) (BDF2) or u^n
  for (int c = 0; c < 3; ++c)
    for (std::size_t f = 0; f < u.c[c].size(); ++f)
      ext_.c[c][f] = bdf2 ? 2 * u.c[c][f] - u_old_.c[c][f] : u.c[c][f];
  compute_eddy_viscosity(ext_);
  if (props_.convection) {
    advecting_velocity(ext_);
    mass_fluxes();
  }
  FaceFields gradp;
  pressure_gradient(gradp);
  FaceFields ustar = u;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> rhs(g.n_faces(c), 0.0);
    for_each_node(g, c, [&](int i, int j, int k, std::size_t P) {
      const int q[3] = {i, j, k};
      if (g.fixed_face(c, q[c])) {
        ustar.c[c][P] = 0;
        return;
      }
      const double phi = phi_face.c[c][P];
      // mu_eff on the node: mean of the two cells along c (one at a boundary face)
      int a[3] = {i, j, k}, b[3] = {i, j, k};
      a[c] = wrap_or_clamp(g, c, a[c] - 1, g.n[c]);
      b[c] = std::clamp(b[c], 0, g.n[c] - 1);
      const double mu = 0.5 * (mu_eff_cell_[g.cell_index(a[0], a[1], a[2])] +
                               mu_eff_cell_[g.cell_index(b[0], b[1], b[2])]);
      visc_[c][P] = phi * mu;
      diag_[c][P] = gamma0_ * rho * phi / dt + beta.c[c][P];
      op_diag_[c][P] = diag_[c][P];
      // d(phi u)/dt: BDF2 (3 phi u^(n+1) - 4 phi u^n + phi u^(n-1)) / (2 dt), BDF1
      const double history = bdf2 ? (2 * phi_face_now_.c[c][P] * u.c[c][P] -
                                     0.5 * phi_face_old_.c[c][P] * u_old_.c[c][P])
                                  : phi_face_now_.c[c][P] * u.c[c][P];
      rhs[P] = rho * history / dt - phi * gradp.c[c][P] + beta_ug.c[c][P] + force.c[c][P] +
               rho * phi * g_eff[c] + phi * driving_gradient[c];
      const double cour = std::abs(u.c[c][P]) * dt / g.step_length(c, g.radius(c, j));
      info.max_courant = std::max(info.max_courant, cour);
    });
    curvature_terms(c, rhs);
    info.momentum_iterations += solve_momentum(c, rhs, ustar.c[c]);
  }
  // pressure correction with the variable air fraction
  std::vector<double> dphidt(g.n_cells());
  for (std::size_t n = 0; n < g.n_cells(); ++n)
    dphidt[n] = bdf2 ? (1.5 * phi_cell[n] - 2 * phi_cell_now_[n] + 0.5 * phi_cell_old_[n]) / dt
                     : (phi_cell[n] - phi_cell_now_[n]) / dt;
  auto divergence = [&](const FaceFields& vel, std::vector<double>& div) {
    div.assign(g.n_cells(), 0.0);
    for_each_node(g, -1, [&](int i, int j, int k, std::size_t P) {
      double acc = 0;
      for (int c = 0; c < 3; ++c) {
        int a[3] = {i, j, k}, b[3] = {i, j, k};
        b[c] += 1;
        if (g.periodic(c)) b[c] %= g.n[c];
        const std::size_t A = g.face_index(c, a[0], a[1], a[2]);
        const std::size_t B = g.face_index(c, b[0], b[1], b[2]);
        acc += phi_face.c[c][B] * vel.c[c][B] * g.flux_area(c, b[1]) -
               phi_face.c[c][A] * vel.c[c][A] * g.flux_area(c, a[1]);
      }
      div[P] = acc / g.volume(-1, j);
    });
  };
  std::vector<double> div, rhs(g.n_cells()), dp(g.n_cells(), 0.0);
  divergence(ustar, div);
  for (std::size_t n = 0; n < g.n_cells(); ++n) rhs[n] = -(div[n] + dphidt[n]);
  bool closed = true;
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s) closed = closed && g.side[d][s] != AirBoundary::open;
  if (closed) { // compatibility: the volume-weighted mean source of a closed box must vanish
    double mean = 0, vol = 0;
    for_each_node(g, -1, [&](int, int j, int, std::size_t P) {
      mean += rhs[P] * g.volume(-1, j);
      vol += g.volume(-1, j);
    });
    for (double& r : rhs) r -= mean / vol;
  }
  FaceFields coef;
  coef.resize(g);
  for (int c = 0; c < 3; ++c)
    for (std::size_t f = 0; f < coef.c[c].size(); ++f)
      coef.c[c][f] = diag_[c][f] > 0 ? phi_face.c[c][f] * phi_face.c[c][f] / diag_[c][f] : 0.0;
  info.pressure_iterations = poisson_.solve(coef, rhs, dp, 1e-10);
  // u = u* - phi/D grad dp
  std::vector<double> p_saved = p;
  p = dp;
  FaceFields graddp;
  pressure_gradient(graddp);
  for (std::size_t n = 0; n < g.n_cells(); ++n) p[n] = p_saved[n] + dp[n];
  u_old_ = u;
  for (int c = 0; c < 3; ++c)
    for (std::size_t f = 0; f < u.c[c].size(); ++f) {
      const double D = diag_[c][f];
      u.c[c][f] = D > 0 ? ustar.c[c][f] - phi_face.c[c][f] / D * graddp.c[c][f] : 0.0;
      // momentum the implicit drag gave the air this step
      last_drag_.c[c][f] = beta_ug.c[c][f] - beta.c[c][f] * u.c[c][f];
    }
  divergence(u, div);
  for (std::size_t n = 0; n < g.n_cells(); ++n)
    info.max_divergence_residual =
        std::max(info.max_divergence_residual, std::abs(div[n] + dphidt[n]));
  phi_cell_old_ = phi_cell_now_;
  phi_cell_now_ = phi_cell;
  phi_face_old_ = phi_face_now_;
  phi_face_now_ = phi_face;
  // the momentum ledger: dt times the discrete d(rho phi u)/dt of this step
  const Vec3 m_new = momentum_of(u, phi_face_now_);
  momentum_ledger_ +=
      bdf2 ? 1.5 * m_new - 2.0 * momentum_now_ + 0.5 * momentum_old_ : m_new - momentum_now_;
  momentum_old_ = momentum_now_;
  momentum_now_ = m_new;
  ++steps_;
  return info;
}

Vec3 AirSolver::momentum() const {
  return momentum_of(u, phi_face_now_);
}

AirSolverState AirSolver::state() const {
  AirSolverState s;
  s.u = u;
  s.u_old = u_old_;
  s.phi_face = phi_face;
  s.last_drag = last_drag_;
  s.p = p;
  s.phi_cell = phi_cell;
  s.phi_cell_now = phi_cell_now_;
  s.phi_cell_old = phi_cell_old_;
  s.dt = dt_;
  s.steps = steps_;
  s.phi_face_now = phi_face_now_;
  s.phi_face_old = phi_face_old_;
  s.momentum_now = momentum_now_;
  s.momentum_old = momentum_old_;
  s.momentum_ledger = momentum_ledger_;
  s.ledger_started = ledger_started_;
  return s;
}

void AirSolver::set_state(const AirSolverState& s) {
  const std::size_t nc = grid_.n_cells();
  bool ok = s.p.size() == nc && s.phi_cell.size() == nc && s.phi_cell_now.size() == nc &&
            s.phi_cell_old.size() == nc;
  for (int c = 0; c < 3; ++c)
    ok = ok && s.u.c[c].size() == grid_.n_faces(c) && s.u_old.c[c].size() == grid_.n_faces(c) &&
         s.phi_face.c[c].size() == grid_.n_faces(c) && s.last_drag.c[c].size() == grid_.n_faces(c);
  if (!ok) throw std::invalid_argument("AirSolver::set_state: state sized for another grid");
  u = s.u;
  u_old_ = s.u_old;
  phi_face = s.phi_face;
  last_drag_ = s.last_drag;
  p = s.p;
  phi_cell = s.phi_cell;
  phi_cell_now_ = s.phi_cell_now;
  phi_cell_old_ = s.phi_cell_old;
  dt_ = s.dt;
  steps_ = s.steps;
  // a state without the face history (older checkpoints): the faces' phi stands for the past
  phi_face_now_ = s.phi_face_now.c[0].size() == grid_.n_faces(0) ? s.phi_face_now : s.phi_face;
  phi_face_old_ = s.phi_face_old.c[0].size() == grid_.n_faces(0) ? s.phi_face_old : s.phi_face;
  momentum_now_ = s.momentum_now;
  momentum_old_ = s.momentum_old;
  momentum_ledger_ = s.momentum_ledger;
  ledger_started_ = s.ledger_started;
}

} // namespace airgrain
