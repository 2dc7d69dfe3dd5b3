// Air-grain coupling of the coarse model (DESIGN.md §3.4) against published and analytic results:
//  - a single 330 um glass bead falling from rest in still air reaches the paper's terminal
//  velocity
//    2.277 m/s (Table I) within 2 % with the Di Felice / Dallavalle drag;
//  - air driven through a fixed packed bed follows Ergun's pressure drop within 5 % for
//    Re_p = 0.1-20 with the Ergun closure (the Wen-Yu difference is reported);
//  - a bed on a permeable floor lifts off at the minimum fluidization velocity of the Ergun-weight
//    balance within 10 %;
//  - the momentum exchanged between air and grains balances to round-off;
//  - a bed resting on the floor with air at rest stays at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupled/air_coupling.h"
#include "tests/measured.h"

using namespace airgrain;

namespace {
const double d = 330e-6, rho_p = 2500, rho_a = 1.2, mu = 1.82e-5;

AirGrid periodic_box(int n, double h) {
  AirGrid g;
  g.n = {n, n, n};
  g.h = {h, h, h};
  for (int k = 0; k < 3; ++k) g.side[k] = {AirBoundary::periodic, AirBoundary::periodic};
  return g;
}

DemSettings free_grains(bool gravity) {
  DemSettings s;
  s.dt = 2e-3;
  s.gravity_on = gravity;
  s.grain_contacts = false;
  return s;
}

double terminal_velocity(DragModel model) {
  DemSystem dem(free_grains(true));
  dem.particles.add(0, {0.5e-3, 0.5e-3, 2e-3}, d / 2, rho_p);
  dem.setup();
  AirCouplingSettings cs;
  cs.drag = model;
  cs.two_way = false; // still air far from a single bead
  cs.pressure_gradient = false;
  cs.buoyancy = true; // the periodic box carries no hydrostatic pressure: Archimedes explicitly
  AirCoupling air(periodic_box(2, 1e-3), AirProperties{}, cs);
  air.air().driving_gradient = {0, 0, rho_a * 9.81}; // holds the air column of the periodic box
  air.initialize(dem);
  for (int k = 0; k < 1000; ++k) { // 2 s, about 9 response times v_t / g
    air.step(dem, dem.settings.dt);
    dem.step();
  }
  return -dem.particles.v[0].z;
}

// 40 grains at random places of the box [0, L)^3 with random velocities (up to 1 m/s) and spins
// (up to 3e3 1/s); DEM step 2e-5 s.
void add_random_grains(DemSystem& dem, unsigned seed, double L) {
  dem.settings.dt = 2e-5;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1), V(-1, 1);
  for (int i = 0; i < 40; ++i)
    dem.particles.add(i, {L * U(rng), L * U(rng), L * U(rng)}, d / 2, rho_p,
                      {V(rng), V(rng), V(rng)}, {3e3 * V(rng), 3e3 * V(rng), 3e3 * V(rng)});
  dem.setup();
}

// Ergun's pressure gradient for superficial velocity U through a bed of air fraction phi.
double ergun_gradient(double U, double phi) {
  return 150 * mu * (1 - phi) * (1 - phi) * U / (phi * phi * phi * d * d) +
         1.75 * rho_a * (1 - phi) * U * U / (phi * phi * phi * d);
}
} // namespace

TEST(AirCoupling, SingleBeadReachesTerminalVelocityOfTableI) {
  const double v = terminal_velocity(DragModel::di_felice);
  // Table I: 2.277 m/s; 2 % as the issue asks (the drag coefficient fits carry ~ 2-5 %)
  EXPECT_NEAR(v, 2.277, 0.02 * 2.277);
  airgrain::testing::report_measured("terminal velocity of a 330 um glass bead, Di Felice (m/s)", v,
                                     2.277, 0.02 * 2.277, "paper Table I");
  const double v_wy = terminal_velocity(DragModel::wen_yu);
  // Schiller-Naumann's C_d is lower than Dallavalle's at Re ~ 50: a faster bead, 4-8 % above
  EXPECT_GT(v_wy, v);
  airgrain::testing::report_measured("terminal velocity, Wen-Yu/Schiller-Naumann (m/s)", v_wy,
                                     2.277, 0.1 * 2.277, "paper Table I (documented difference)");
}

TEST(AirCoupling, FixedBedFollowsErgun) {
  // simple cubic lattice of spacing a, solid fraction pi d^3 / (6 a^3) = 0.55, one bead per cell,
  // shifted off the nodes; grains so heavy the drag cannot move them
  const double a = d * std::cbrt(M_PI / (6 * 0.55));
  const int n = 4;
  for (double re : {0.1, 1.0, 5.0, 20.0}) {
    DemSystem dem(free_grains(false));
    dem.settings.dt = 1e-4;
    int id = 0;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          dem.particles.add(id++, {(i + 0.3) * a, (j + 0.6) * a, (k + 0.45) * a}, d / 2, 1e15);
    dem.setup();
    AirCouplingSettings cs;
    cs.drag = DragModel::ergun;
    cs.pressure_gradient = true;
    AirCoupling air(periodic_box(n, a), AirProperties{}, cs);
    const double phi = 0.45;
    const double U_target = re * mu / (rho_a * d);
    const double G = ergun_gradient(U_target, phi);
    air.air().driving_gradient = {0, 0, G};
    air.initialize(dem);
    for (int k = 0; k < 60; ++k) { // response time rho phi / beta ~ 3e-5 s: steady after 6 ms
      air.step(dem, dem.settings.dt);
      dem.step();
    }
    // superficial velocity: mean of phi w over the z faces
    const AirSolver& s = air.air();
    double U = 0, phi_mean = 0;
    for (std::size_t f = 0; f < s.u.c[2].size(); ++f) {
      U += s.phi_face.c[2][f] * s.u.c[2][f];
      phi_mean += s.phi_face.c[2][f];
    }
    U /= double(s.u.c[2].size());
    phi_mean /= double(s.u.c[2].size());
    const double G_ergun = ergun_gradient(U, phi_mean);
    const double rel = G / G_ergun - 1;
    // 5 % (issue #4): the lattice is uniform up to the Psi weighting, so the steady state should be
    // Ergun's up to the air fraction seen by the grains
    EXPECT_NEAR(rel, 0.0, 0.05) << "Re = " << re;
    airgrain::testing::report_measured("fixed bed, dp/dx vs Ergun - 1 at Re_p=" +
                                           std::to_string(re).substr(0, 4),
                                       rel, 0.0, 0.05, "Ergun (1952)");
    // Wen-Yu at the same superficial velocity: beta u / phi with the Wen-Yu beta
    const double w = U / phi_mean;
    const double k_wy = air_forces::wen_yu_k(rho_a, mu, phi_mean, w, d);
    const double beta_wy = k_wy * (1 - phi_mean) / (M_PI * d * d * d / 6);
    airgrain::testing::report_measured("fixed bed, Wen-Yu dp/dx / Ergun at Re_p=" +
                                           std::to_string(re).substr(0, 4),
                                       beta_wy * w / phi_mean / G_ergun, 1.0, 1.0,
                                       "documented closure difference (not a pass/fail)");
  }
}

TEST(AirCoupling, ExchangedMomentumBalancesToRoundOff) {
  DemSystem dem(free_grains(false));
  const double L = 2e-3;
  add_random_grains(dem, 3, L);
  const Vec3 p0 = dem.momentum();
  AirCouplingSettings cs;
  cs.drag = DragModel::wen_yu;
  cs.saffman_lift = cs.magnus_lift = cs.air_torque = true;
  cs.pressure_gradient = false; // its counterpart is the -phi grad p of the air, not an exchange
  cs.interval = 5;
  AirCoupling air(periodic_box(4, L / 4), AirProperties{}, cs);
  air.initialize(dem);
  for (int k = 0; k < 40; ++k) {
    air.step(dem, cs.interval * dem.settings.dt);
    dem.run(cs.interval);
  }
  Vec3 J_last{};
  for (const Vec3& j : dem.fluid.drag_impulse) J_last += j;
  const Vec3 dp_grains = dem.momentum() - p0;
  const AirCouplingTotals& t = air.totals();
  double scale = 0, err = 0, err_ledger = 0;
  for (int c = 0; c < 3; ++c) {
    scale = std::max(scale, std::abs(dp_grains[c]));
    // grains: what the DEM integrated equals the impulses the coupling accounted for
    err_ledger = std::max(err_ledger, std::abs(dp_grains[c] - (t.to_grains[c] + J_last[c])));
    // air + grains: the air took minus everything the grains got, up to the last interval's
    // implicit estimate that the next step balances
    err = std::max(err, std::abs(t.to_air[c] + t.to_grains[c] - t.pending[c]));
  }
  ASSERT_GT(scale, 0);
  // round-off: sums of ~1e3 terms of double precision
  EXPECT_LT(err / scale, 1e-10);
  EXPECT_LT(err_ledger / scale, 1e-10);
  airgrain::testing::report_measured(
      "air+grain exchanged momentum imbalance / grain momentum change", err / scale, 0.0, 1e-10,
      "momentum conservation");
  airgrain::testing::report_measured("grain momentum change vs coupling ledger (relative)",
                                     err_ledger / scale, 0.0, 1e-10, "momentum conservation");
}

TEST(AirCoupling, TotalMomentumOfAirAndGrainsChangesOnlyByTheExternalForce) {
  // a fully periodic box of air and 40 grains (gravity off), driven by a mean pressure gradient G
  // whose impulse V_box G t is the only external one; all forces on: drag, -V_p grad p against
  // -phi grad p, lifts, air torque. The air's discrete momentum is the BDF2 one
  // (AirSolver::bdf_momentum); the conservative form (flux-form convection and viscosity,
  // d(phi u)/dt, the pressure pair on the same Psi face weights) makes the total exact.
  DemSystem dem(free_grains(false));
  const double L = 2e-3;
  add_random_grains(dem, 5, L);
  AirCouplingSettings cs;
  cs.drag = DragModel::gidaspow;
  cs.pressure_gradient = true;
  cs.saffman_lift = cs.magnus_lift = cs.air_torque = true;
  cs.interval = 5;
  AirProperties props;
  props.smagorinsky = 0.17; // the eddy viscosity is inside the conservative viscous flux too
  AirCoupling air(periodic_box(4, L / 4), props, cs);
  const Vec3 G{300.0, -200.0, 500.0}; // Pa/m
  air.air().driving_gradient = G;
  air.initialize(dem);
  const Vec3 p0 = dem.momentum(), q0 = air.air().bdf_momentum();
  const int steps = 200;
  const double dt_air = cs.interval * dem.settings.dt;
  for (int k = 0; k < steps; ++k) {
    air.step(dem, dt_air);
    dem.run(cs.interval);
  }
  Vec3 J_last{};
  for (const Vec3& j : dem.fluid.drag_impulse) J_last += j;
  const Vec3 external = steps * dt_air * (L * L * L) * G;
  const Vec3 dP = dem.momentum() - p0, dQ = air.air().bdf_momentum() - q0;
  // the exchange not balanced yet: the air's implicit drag of the last step (pending) and the drag
  // the grains received since (J_last) cancel at the next air step
  const Vec3 open = air.totals().pending + J_last;
  double scale = 0, err = 0, err_plain = 0;
  const Vec3 dQ_plain = air.air().momentum() - q0;
  for (int c = 0; c < 3; ++c) {
    scale = std::max({scale, std::abs(external[c]), std::abs(dP[c]), std::abs(dQ[c])});
    err = std::max(err, std::abs(dP[c] + dQ[c] - external[c] - open[c]));
    err_plain = std::max(err_plain, std::abs(dP[c] + dQ_plain[c] - external[c] - open[c]));
  }
  double min_phi = 1;
  for (double f : air.air().phi_cell) min_phi = std::min(min_phi, f);
  ASSERT_GT(min_phi, props.min_air_fraction); // the floor on phi would break the pressure pair
  // round-off: sums of ~1e4 terms, momentum solves to 1e-12 of rho phi u/dt, pressure to 1e-10
  EXPECT_LT(err / scale, 1e-10);
  airgrain::testing::report_measured(
      "periodic box, |d(air + grain momentum) - external impulse| / momentum scale (200 air steps)",
      err / scale, 0.0, 1e-10, "momentum conservation (BDF2 air momentum)");
  // the plain sum of rho phi u V differs from the BDF2 momentum by 0.5 (M^n - M^(n-1)) minus the
  // start-up term: reported, not a conservation law of the scheme
  airgrain::testing::report_measured("periodic box, same with the plain air momentum sum",
                                     err_plain / scale, 0.0, 1.0,
                                     "BDF2 differs by 0.5 dM (documented)");
}

TEST(AirCoupling, BedAtRestWithAirAtRestStaysAtRest) {
  // a simple cubic column of touching soft beads on the floor of a slab (x periodic, walls across
  // y, open top), gravity on: the air fraction 0.48 in the bed, 1 above
  DemSettings s;
  s.dt = 1e-6;
  s.grain_material.youngs_modulus = 5e7;
  s.wall_material = s.grain_material;
  s.friction_model = FrictionModel::coulomb;
  DemSystem dem(s);
  const int nx = 6, ny = 6, nz = 8;
  int id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        dem.particles.add(id++, {(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d}, d / 2, rho_p);
  dem.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  dem.walls.push_back(Wall::plane("front", {0, 0, 0}, {0, 1, 0}));
  dem.walls.push_back(Wall::plane("back", {0, ny * d, 0}, {0, -1, 0}));
  dem.periodic.periodic[0] = true;
  dem.periodic.lo = {0, 0, 0};
  dem.periodic.hi = {nx * d, ny * d, 1.0};
  dem.setup();
  AirGrid g;
  g.n = {3, 3, 10};
  g.h = {2 * d, 2 * d, 2 * d};
  AirCouplingSettings cs;
  cs.interval = 10;
  AirCoupling air(g, AirProperties{}, cs);
  air.initialize(dem);
  double umax = 0, vmax = 0;
  for (int k = 0; k < 300; ++k) { // 3 ms
    air.step(dem, cs.interval * s.dt);
    dem.run(cs.interval);
  }
  for (int c = 0; c < 3; ++c)
    for (double u : air.air().u.c[c]) umax = std::max(umax, std::abs(u));
  for (std::size_t i = 0; i < dem.particles.n_local(); ++i)
    vmax = std::max(vmax, norm(dem.particles.v[i]));
  // the Hertz contacts compress by the static overlap (~0.3 um under 8 layers) within the first
  // ms; what remains is elastic ringing (0.82 mm/s for the same column without air): < 1 mm/s for
  // the grains and the air they displace. (Without the air-fraction history at start-up the first
  // step saw d(phi)/dt = 5e4 1/s and blew the bed apart at 200 m/s.)
  EXPECT_LT(vmax, 1e-3);
  EXPECT_LT(umax, 1e-3);
  airgrain::testing::report_measured("bed at rest: max air speed after 3 ms (m/s)", umax, 0.0, 1e-3,
                                     "rest state");
  airgrain::testing::report_measured("bed at rest: max grain speed after 3 ms (m/s)", vmax, 0.0,
                                     1e-3, "rest state");
}

TEST(AirCoupling, BedFluidizesAtErgunMinimumFluidizationVelocity) {
  // a simple cubic column of touching beads (phi_a = 1 - pi/6) on a floor the air passes through
  // (air periodic in z, DEM floor plane), the driving gradient ramped slowly through the bed weight
  DemSettings s;
  s.dt = 1e-6;
  s.grain_material.youngs_modulus = 5e7;
  s.wall_material = s.grain_material;
  s.friction_model = FrictionModel::coulomb;
  DemSystem dem(s);
  const int nx = 4, nz = 12;
  int id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i)
        dem.particles.add(id++, {(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d + 4 * d}, d / 2,
                          rho_p);
  dem.walls.push_back(Wall::plane("floor", {0, 0, 4 * d}, {0, 0, 1}));
  dem.periodic.periodic[0] = dem.periodic.periodic[1] = true;
  dem.periodic.lo = {0, 0, 0};
  dem.periodic.hi = {nx * d, nx * d, 1.0};
  dem.setup();
  AirGrid g = periodic_box(2, 2 * d);
  g.n[2] = 16;
  AirCouplingSettings cs;
  cs.drag = DragModel::ergun;
  cs.interval = 10;
  AirCoupling air(g, AirProperties{}, cs);
  air.initialize(dem);
  const double phi = 1 - M_PI / 6;
  const double G_mf = (1 - phi) * (rho_p - rho_a) * 9.81; // Ergun-weight balance, Pa/m
  double weight = 0;
  for (std::size_t i = 0; i < dem.particles.n_local(); ++i) weight += dem.particles.mass[i] * 9.81;
  // U_mf from Ergun: 150 mu (1-phi)^2 U/(phi^3 d^2) + 1.75 rho (1-phi) U^2/(phi^3 d) = G_mf
  const double A = 1.75 * rho_a * (1 - phi) / (phi * phi * phi * d);
  const double B = 150 * mu * (1 - phi) * (1 - phi) / (phi * phi * phi * d * d);
  const double U_mf = (-B + std::sqrt(B * B + 4 * A * G_mf)) / (2 * A);
  double U_lift = -1, load_sum = 0, U_sum = 0;
  const int n_air = 3000; // 30 ms ramp from 0.7 to 1.3 G_mf
  for (int k = 0; k < n_air && U_lift < 0; ++k) {
    // the periodic box imposes the mean gradient over its whole height Lz; the bed (L_bed) carries
    // all of that pressure drop: the bed's own gradient is G Lz / L_bed
    const double G = G_mf * (0.7 + 0.6 * k / double(n_air)) * (nz * d) / g.length(2);
    air.air().driving_gradient = {0, 0, G + rho_a * 9.81}; // plus the air column's own weight
    air.step(dem, cs.interval * s.dt);
    dem.run(cs.interval);
    // onset: the floor's contact load averaged over 1 ms (100 air steps, longer than the Hertz
    // ringing of the column) falls below half the bed weight
    load_sum += -dem.wall_forces()[0].z;
    const AirSolver& a = air.air();
    double U = 0;
    for (std::size_t f = 0; f < a.u.c[2].size(); ++f) U += a.phi_face.c[2][f] * a.u.c[2][f];
    U_sum += U / double(a.u.c[2].size());
    if ((k + 1) % 100 == 0) {
      if (k > 100 && load_sum / 100 < 0.5 * weight) U_lift = U_sum / 100;
      load_sum = U_sum = 0;
    }
  }
  ASSERT_GT(U_lift, 0) << "the bed never lifted off";
  // 10 % (issue #4): the smoothing of phi over the bed's ends (a cell of 2 d out of 12 d) lowers
  // the bed's resistance below Ergun's and the ramp adds a little
  EXPECT_NEAR(U_lift / U_mf, 1.0, 0.10);
  airgrain::testing::report_measured("minimum fluidization: U at lift-off / Ergun U_mf",
                                     U_lift / U_mf, 1.0, 0.10, "Ergun-weight balance");
}
