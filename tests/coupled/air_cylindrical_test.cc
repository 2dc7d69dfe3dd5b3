// The cylindrical (theta, r, z) air grid of the sector and the annulus (coupled/air_grid.h) against
// exact Navier-Stokes solutions and conservation laws (DESIGN.md §3.4, §6):
//  (a) axial Poiseuille flow in the annular gap between two cylinders converges at second order;
//  (b) azimuthal flow driven by a uniform azimuthal body force between two fixed cylinders (the
//      exact profile exercises the metric, -u_theta/r^2 and, through the radial pressure, the
//      centrifugal term) converges at second order;
//  (c) the Psi mapping on the cylindrical grid: solid volume exact, exchanged momentum balances to
//      round-off;
//  (d) a very large mean radius reproduces the slab (flow and air fraction).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupled/air_coupling.h"
#include "tests/measured.h"

using namespace airgrain;

namespace {

const double R0 = 1e-3, R1 = 3e-3; // strong curvature: the gap is twice the inner radius

AirGrid annulus_grid(int nr, int ntheta = 2, double dtheta = 0.05) {
  AirGrid g;
  g.coordinates = AirCoordinates::cylindrical;
  g.n = {ntheta, nr, 2};
  g.h = {dtheta, (R1 - R0) / nr, (R1 - R0) / nr};
  g.origin = {0, R0, 0};
  g.side = {{{AirBoundary::periodic, AirBoundary::periodic},
             {AirBoundary::wall, AirBoundary::wall},
             {AirBoundary::periodic, AirBoundary::periodic}}};
  return g;
}

// (a) u_z(r) with (1/r)(r u')' = -G/mu, u(R0) = u(R1) = 0
double axial_poiseuille_error(int nr) {
  const AirGrid g = annulus_grid(nr);
  AirProperties props;
  AirSolver s(g, props);
  const double G = 10.0, mu = props.viscosity;
  s.driving_gradient = {0, 0, G};
  for (int n = 0; n < 40; ++n) s.step(1.0, Vec3{}); // diffusion time (R1-R0)^2/nu = 0.26 s
  const double A = G * (R1 * R1 - R0 * R0) / (4 * mu * std::log(R1 / R0));
  auto exact = [&](double r) { return G / (4 * mu) * (R1 * R1 - r * r) + A * std::log(r / R1); };
  double err = 0, umax = 0;
  for (int j = 0; j < nr; ++j) {
    const double r = g.radius(2, j);
    umax = std::max(umax, exact(r));
    err = std::max(err, std::abs(s.u.c[2][g.face_index(2, 0, j, 0)] - exact(r)));
  }
  return err / umax;
}

// (b) u_theta(r) with d/dr((1/r) d(r u)/dr) = -f/mu: u = -f r^2/(3 mu) + a r + b/r; the radial
// pressure balances the centrifugal force, dp/dr = rho u^2 / r
struct AzimuthalResult {
  double velocity_error, pressure_error, vorticity_error;
};
AzimuthalResult azimuthal_flow_error(int nr) {
  const AirGrid g = annulus_grid(nr);
  AirProperties props;
  AirSolver s(g, props);
  const double f = 10.0, mu = props.viscosity, rho = props.density;
  s.driving_gradient = {f, 0, 0}; // a uniform azimuthal force density phi f
  for (int n = 0; n < 60; ++n) s.step(1.0, Vec3{});
  // the velocity is steady; with nu dt/h^2 >> 1 the incremental projection corrects a pressure
  // error by only 1/(1 + nu dt k^2) per step, so the pressure relaxes with short steps
  // (nu dt k^2 < 4 for every mode)
  for (int n = 0; n < 100; ++n) s.step(1e-4, Vec3{});
  const double c0 = f / (3 * mu);
  // a R + b / R = c0 R^2 at R0 and R1
  const double det = R0 / R1 - R1 / R0;
  const double a = (c0 * R0 * R0 / R1 - c0 * R1 * R1 / R0) / det;
  const double b = (R0 * c0 * R1 * R1 - R1 * c0 * R0 * R0) / det;
  auto exact = [&](double r) { return -c0 * r * r + a * r + b / r; };
  double err = 0, umax = 0;
  for (int j = 0; j < nr; ++j) {
    const double r = g.radius(0, j);
    umax = std::max(umax, exact(r));
    err = std::max(err, std::abs(s.u.c[0][g.face_index(0, 0, j, 0)] - exact(r)));
  }
  // p(last centre) - p(first centre) against the integral of rho u^2 / r (Simpson, 2000 panels)
  const double ra = g.radius(-1, 0), rb = g.radius(-1, nr - 1);
  const int m = 2000;
  double integral = 0;
  for (int q = 0; q <= m; ++q) {
    const double r = ra + (rb - ra) * q / m, w = q == 0 || q == m ? 1 : (q % 2 ? 4 : 2);
    integral += w * rho * exact(r) * exact(r) / r;
  }
  integral *= (rb - ra) / (3 * m);
  const double dp = s.p[g.cell_index(0, nr - 1, 0)] - s.p[g.cell_index(0, 0, 0)];
  // vorticity (1/r) d(r u)/dr = -3 c0 r + 2 a at the interior cell centres (the metric curl the
  // Saffman and Magnus lifts use)
  double werr = 0, wmax = 0;
  for (int j = 1; j + 1 < nr; ++j) {
    const double r = g.radius(-1, j), w = -3 * c0 * r + 2 * a;
    wmax = std::max(wmax, std::abs(w));
    werr = std::max(werr, std::abs(s.cell_vorticity(0, j, 0)[2] - w));
  }
  return {err / umax, std::abs(dp / integral - 1), werr / wmax};
}

} // namespace

TEST(AirCylindrical, AxialPoiseuilleInTheAnnulusConvergesAtSecondOrder) {
  const double e8 = axial_poiseuille_error(8), e16 = axial_poiseuille_error(16),
               e32 = axial_poiseuille_error(32);
  const double order = std::log2(e16 / e32);
  // finite volumes with the r metric and mirror ghosts at the cylinders: 2 up to higher-order terms
  EXPECT_GT(order, 1.8);
  EXPECT_GT(std::log2(e8 / e16), 1.8);
  EXPECT_LT(e32, 3e-3);
  airgrain::testing::report_measured("annular axial Poiseuille, order in h (16->32 cells)", order,
                                     2.0, 0.2, "exact annular Poiseuille profile (ln r)");
  airgrain::testing::report_measured("annular axial Poiseuille, max relative error at 32 cells",
                                     e32, 0.0, 3e-3, "exact annular Poiseuille profile");
}

TEST(AirCylindrical, AzimuthallyDrivenFlowConvergesAtSecondOrder) {
  const AzimuthalResult r8 = azimuthal_flow_error(8), r16 = azimuthal_flow_error(16),
                        r32 = azimuthal_flow_error(32);
  const double order = std::log2(r16.velocity_error / r32.velocity_error);
  // second order as for (a); the profile needs the -u_theta/r^2 term (without it the error is
  // O(1), not O(h^2))
  EXPECT_GT(order, 1.8);
  EXPECT_GT(std::log2(r8.velocity_error / r16.velocity_error), 1.8);
  EXPECT_LT(r32.velocity_error, 3e-3);
  airgrain::testing::report_measured(
      "azimuthal body-force flow in the annulus, order in h (16->32)", order, 2.0, 0.2,
      "exact profile -f r^2/(3 mu) + a r + b/r");
  airgrain::testing::report_measured("azimuthal flow, max relative error at 32 cells",
                                     r32.velocity_error, 0.0, 3e-3, "exact profile");
  // the radial pressure difference is the integral of the centrifugal force rho u^2/r; second order
  // too (the explicit, extrapolated u_theta^2 at the r faces is a four-point mean): 0.2 % at 32
  // cells (measured 0.034 %)
  const double p_order = std::log2(r16.pressure_error / r32.pressure_error);
  EXPECT_LT(r32.pressure_error, 0.002);
  EXPECT_GT(p_order, 1.5);
  airgrain::testing::report_measured("azimuthal flow, radial pressure rise / int rho u^2/r dr - 1 "
                                     "(32 cells)",
                                     r32.pressure_error, 0.0, 0.002, "centrifugal balance");
  airgrain::testing::report_measured("azimuthal flow, order of the radial pressure error (16->32)",
                                     p_order, 2.0, 0.5, "centrifugal balance");
  // the metric curl at the cell centres (central differences of cell-centred velocities plus
  // u_theta/r): converging between first and second order in this range (measured 1.53 (8->16),
  // 1.68 (16->32)); 0.5 % at 32 cells and an order above 1.4
  const double w_order = std::log2(r16.vorticity_error / r32.vorticity_error);
  EXPECT_LT(r32.vorticity_error, 5e-3);
  EXPECT_GT(w_order, 1.4);
  airgrain::testing::report_measured("azimuthal flow, vorticity (1/r) d(r u)/dr max rel. error at "
                                     "32 cells",
                                     r32.vorticity_error, 0.0, 5e-3, "exact curl of the profile");
  airgrain::testing::report_measured("azimuthal flow, vorticity order in h (16->32)", w_order, 2.0,
                                     0.6, "exact curl of the profile");
}

namespace {
const double d_grain = 330e-6, rho_p = 2500;

DemSettings free_grains() {
  DemSettings s;
  s.dt = 2e-5;
  s.gravity_on = false;
  s.grain_contacts = false;
  return s;
}

// a sector of 0.4 rad between r = 5 and 7 mm, z periodic over 2 mm, cells of ~0.5 mm
AirGrid sector_grid() {
  AirGrid g;
  g.coordinates = AirCoordinates::cylindrical;
  g.n = {5, 4, 4};
  g.h = {0.4 / 5, 0.5e-3, 0.5e-3};
  g.origin = {0, 5e-3, 0};
  g.side = {{{AirBoundary::periodic, AirBoundary::periodic},
             {AirBoundary::wall, AirBoundary::wall},
             {AirBoundary::periodic, AirBoundary::periodic}}};
  return g;
}

// sum over the nodes of component c (c = -1: cells) of (1 - phi) V
double solid_volume(const AirSolver& s, int c) {
  const AirGrid& g = s.grid();
  const auto m = c < 0 ? g.n : g.dims(c);
  double v = 0;
  for (int k = 0; k < m[2]; ++k)
    for (int j = 0; j < m[1]; ++j)
      for (int i = 0; i < m[0]; ++i) {
        const double phi =
            c < 0 ? s.phi_cell[g.cell_index(i, j, k)] : s.phi_face.c[c][g.face_index(c, i, j, k)];
        v += (1 - phi) * g.volume(c, j);
      }
  return v;
}
} // namespace

TEST(AirCylindrical, PsiOnTheSectorKeepsSolidVolumeAndExchangedMomentumExact) {
  DemSystem dem(free_grains());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1), V(-1, 1);
  double solid = 0;
  for (int i = 0; i < 30; ++i) {
    const double th = 0.05 + 0.3 * U(rng), r = 5.4e-3 + 1.2e-3 * U(rng), z = 2e-3 * U(rng);
    dem.particles.add(i, {r * std::cos(th), r * std::sin(th), z}, d_grain / 2, rho_p,
                      {0.3 * V(rng), 0.3 * V(rng), 0.3 * V(rng)},
                      {3e3 * V(rng), 3e3 * V(rng), 3e3 * V(rng)});
    solid += M_PI / 6 * std::pow(d_grain, 3);
  }
  dem.setup();
  AirCouplingSettings cs;
  cs.drag = DragModel::wen_yu;
  cs.saffman_lift = cs.magnus_lift = cs.air_torque = true;
  cs.pressure_gradient = false; // its counterpart is the -phi grad p of the air, not an exchange
  cs.interval = 5;
  AirCoupling air(sector_grid(), AirProperties{}, cs);
  air.initialize(dem);
  double err_volume = 0;
  for (int c = -1; c < 3; ++c)
    err_volume = std::max(err_volume, std::abs(solid_volume(air.air(), c) / solid - 1));
  for (int k = 0; k < 40; ++k) {
    air.step(dem, cs.interval * dem.settings.dt);
    dem.run(cs.interval);
  }
  for (int c = -1; c < 3; ++c)
    err_volume = std::max(err_volume, std::abs(solid_volume(air.air(), c) / solid - 1));
  const AirCouplingTotals& t = air.totals();
  double scale = 0, err = 0;
  for (int c = 0; c < 3; ++c) {
    scale = std::max(scale, std::abs(t.to_grains[c]));
    err = std::max(err, std::abs(t.to_air[c] + t.to_grains[c] - t.pending[c]));
  }
  ASSERT_GT(scale, 0);
  // round-off: the weights are normalized per grain and divided by each node's own r dtheta dr dz
  EXPECT_LT(err_volume, 1e-12);
  EXPECT_LT(err / scale, 1e-10);
  airgrain::testing::report_measured(
      "sector grid: solid volume from Psi / grain volume - 1 (max of "
      "cells and the three face grids)",
      err_volume, 0.0, 1e-12, "exact by normalization");
  airgrain::testing::report_measured("sector grid: exchanged momentum imbalance / grain impulse",
                                     err / scale, 0.0, 1e-10, "momentum conservation");
  // the air moved: the exchange was not trivially zero
  double umax = 0;
  for (int c = 0; c < 3; ++c)
    for (double u : air.air().u.c[c]) umax = std::max(umax, std::abs(u));
  EXPECT_GT(umax, 1e-4);
}

TEST(AirCylindrical, LargeMeanRadiusReproducesTheSlab) {
  // Poiseuille across a 2.1 mm gap driven along the circumference, and the air fraction of the
  // same grains, on the slab and on a cylindrical grid of mean radius 100 m
  const double t = 2.1e-3, Rm = 100.0;
  AirGrid slab;
  slab.n = {4, 8, 2};
  slab.h = {t / 8, t / 8, t / 8};
  slab.side = {{{AirBoundary::periodic, AirBoundary::periodic},
                {AirBoundary::wall, AirBoundary::wall},
                {AirBoundary::periodic, AirBoundary::periodic}}};
  AirGrid cyl = slab;
  cyl.coordinates = AirCoordinates::cylindrical;
  cyl.h[0] = slab.h[0] / Rm;
  cyl.origin = {0, Rm - t / 2, 0};
  AirProperties props;
  AirSolver a(slab, props), b(cyl, props);
  a.driving_gradient = b.driving_gradient = {10.0, 0, 0};
  for (int n = 0; n < 40; ++n) {
    a.step(1.0, Vec3{});
    b.step(1.0, Vec3{});
  }
  double du = 0, umax = 0;
  for (std::size_t f = 0; f < a.u.c[0].size(); ++f) {
    umax = std::max(umax, std::abs(a.u.c[0][f]));
    du = std::max(du, std::abs(a.u.c[0][f] - b.u.c[0][f]));
  }
  // grains: slab (x, y, z) -> (r, theta) = (R0 + y, x / Rm)
  DemSystem dem_a(free_grains()), dem_b(free_grains());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  for (int i = 0; i < 20; ++i) {
    const Vec3 x{slab.length(0) * U(rng), t * (0.15 + 0.7 * U(rng)), slab.length(2) * U(rng)};
    dem_a.particles.add(i, x, d_grain / 2, rho_p);
    const double r = cyl.origin[1] + x[1], th = x[0] / Rm;
    dem_b.particles.add(i, {r * std::cos(th), r * std::sin(th), x[2]}, d_grain / 2, rho_p);
  }
  dem_a.setup();
  dem_b.setup();
  AirCouplingSettings cs;
  AirCoupling ca(slab, props, cs), cb(cyl, props, cs);
  ca.initialize(dem_a);
  cb.initialize(dem_b);
  double dphi = 0, solid_max = 0;
  for (std::size_t k = 0; k < slab.n_cells(); ++k) {
    dphi = std::max(dphi, std::abs(ca.air().phi_cell[k] - cb.air().phi_cell[k]));
    solid_max = std::max(solid_max, 1 - ca.air().phi_cell[k]);
  }
  ASSERT_GT(solid_max, 0.05); // the grains do fill the cells
  // the cylindrical metric differs from the slab's by O(t / Rm) = 2e-5: 1e-4 on both
  EXPECT_LT(du / umax, 1e-4);
  EXPECT_LT(dphi, 1e-4);
  airgrain::testing::report_measured("mean radius 100 m vs slab: Poiseuille max difference / u_max",
                                     du / umax, 0.0, 1e-4, "slab limit, O(t/R) = 2e-5");
  airgrain::testing::report_measured("mean radius 100 m vs slab: max air fraction difference", dphi,
                                     0.0, 1e-4, "slab limit, O(t/R) = 2e-5");
}
