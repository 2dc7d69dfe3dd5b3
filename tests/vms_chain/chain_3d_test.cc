// The three-dimensional Galerkin chain with frictional contact (vms_chain/chain_3d.h) against
// Hertz (normal contact), Mindlin (tangential stiffness at full stick) and Cattaneo-Mindlin
// (partial slip), Johnson, Contact Mechanics (1985), Secs. 4.2 and 7.2.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "vms_chain/chain_3d.h"
#include "vms_chain/hertz.h"

namespace airgrain::chain {
namespace {

using airgrain::testing::report_measured;

Chain3dSettings two_beads(double overlap_over_sigma, double cells_per_a, unsigned degree = 1,
                          double mu = 0.6) {
  Chain3dSettings s;
  s.n_beads = 2;
  s.overlap = overlap_over_sigma * 2 * s.radius;
  s.cells_per_contact_radius = cells_per_a;
  s.degree = degree;
  s.friction = mu;
  return s;
}

HertzContactPair pair_of(const Chain3dSettings& s) {
  return HertzContactPair::equal_spheres(s.radius, s.youngs_modulus, s.poisson_ratio);
}

struct HertzError {
  double a, p0, h_over_a, seconds;
};
HertzError hertz_error(const Chain3dSettings& s) {
  Chain3dModel m(s);
  const Chain3dResult& r = m.solve_normal();
  EXPECT_TRUE(r.converged);
  const Contact3dResult& c = r.contacts.at(0);
  const HertzContactPair hz = pair_of(s);
  return {c.contact_radius / hz.contact_radius_at_force(c.normal_force) - 1,
          c.peak_pressure / hz.peak_pressure_at_force(c.normal_force) - 1,
          r.contact_cell_size / c.contact_radius, r.wall_seconds};
}

// Two beads at the paper's overlap 2e-4 sigma (a/R = 0.014), the default 3D resolution (Q1, cells
// of a_Hertz / 4 at the contact; the power-of-two refinement gives h = a / 5.9), against Hertz at
// the computed load; and the coarser mesh (h = a / 3) to show the convergence.
TEST(Chain3d, TwoBeadsMatchHertzAndConverge) {
  const HertzError coarse = hertz_error(two_beads(2e-4, 2));
  const HertzError fine = hertz_error(two_beads(2e-4, 4));
  std::printf("h/a %.3f: a %+.4f p0 %+.4f (%.1f s); h/a %.3f: a %+.4f p0 %+.4f (%.1f s)\n",
              coarse.h_over_a, coarse.a, coarse.p0, coarse.seconds, fine.h_over_a, fine.a, fine.p0,
              fine.seconds);
  // The tolerance, 3 %, at the default resolution.
  report_measured("chain 3D: contact radius a / a_Hertz(F) - 1 (2 beads, Q1, h = a/6)", fine.a, 0,
                  0.03, "Hertz; Johnson Eq. (4.22)");
  report_measured("chain 3D: peak pressure p0 / p0_Hertz(F) - 1 (2 beads, Q1, h = a/6)", fine.p0, 0,
                  0.03, "Hertz; Johnson Eq. (4.22)");
  EXPECT_LT(std::abs(fine.a), 0.03);
  EXPECT_LT(std::abs(fine.p0), 0.03);
  // Convergence: halving h reduces both errors (measured 2.2 % -> 0.9 % and 1.6 % -> 0.55 %).
  report_measured("chain 3D: |a error| ratio fine / coarse (h = a/6 vs a/3)",
                  std::abs(fine.a) / std::abs(coarse.a), 0.5, 0.5, "convergence under refinement");
  EXPECT_LT(std::abs(fine.a), std::abs(coarse.a));
  EXPECT_LT(std::abs(fine.p0), std::abs(coarse.p0));
}

// Tangential loading after the normal prestress: the support of bead 1 shifted along y.
struct Shifted {
  double force, tangential, delta_t, stick_radius, contact_radius;
};
Shifted shifted(Chain3dModel& m, double shift) {
  const Chain3dResult& r = m.solve_shift(shift);
  EXPECT_TRUE(r.converged);
  const Contact3dResult& c = r.contacts.at(0);
  return {c.normal_force, std::abs(c.tangential_force),
          r.centre_displacement[1][1] - r.centre_displacement[0][1], c.stick_radius,
          c.contact_radius};
}

// Full stick (mu = 1e3): the tangential stiffness T / delta_t, delta_t the relative displacement
// of the bead centres (the 'distant points'), against Mindlin (1949) k_t = 8 G* a,
// 1/G* = 2 (2 - nu) / G, with the FE contact radius.
TEST(Chain3d, FullStickTangentialStiffnessMatchesMindlin) {
  Chain3dSettings s = two_beads(2e-4, 3, 1, 1e3);
  Chain3dModel m(s);
  m.solve_normal();
  const Shifted t = shifted(m, 1e-5 * s.radius);
  const double kt = t.tangential / t.delta_t;
  const double km =
      mindlin_tangential_stiffness(t.contact_radius, s.youngs_modulus, s.poisson_ratio);
  // 10 %: the FE contact is softer than Mindlin's half spaces, by 2.3 % (Q1, h = a/3), 5.5 %
  // (Q1, h = a/6) and 7.6 % (Q2, h = a/3) at a/R = 0.014 and 3.7 % at a/R = 0.0014 (Q1, h = a/6):
  // the clamped finite beads shear and bend between contact and centre (about 2.5 a/R from two
  // overlaps at the same h/a) and the full-stick traction is singular at r = a (about 2 % at
  // h = a/6); docs/chain.md §8. A wrong modulus (G for G*) is off by a factor 3.6.
  report_measured("chain 3D: full-stick k_t / (8 G* a) - 1 (2 beads, Q1, h = a/6)", kt / km - 1, 0,
                  0.10, "Mindlin 1949; Johnson Eq. (7.41)");
  EXPECT_LT(std::abs(kt / km - 1), 0.10);
}

// Coulomb friction mu = 0.6: partial slip (Cattaneo 1938, Mindlin 1949; Johnson Eqs. (7.48)-(7.50))
//   T / (mu F) = 1 - (1 - delta_t / delta*)^(3/2),  delta* = 3 mu F / (2 k_t),
//   stick radius c / a = (1 - T / (mu F))^(1/3),
// gross slip T = mu F beyond delta*, and with mu = 0 no tangential load at all.
TEST(Chain3d, PartialSlipFollowsCattaneoMindlinAndGrossSlipAtMuF) {
  Chain3dSettings s = two_beads(2e-4, 3, 1, 0.6);
  Chain3dModel m(s);
  const Chain3dResult& r0 = m.solve_normal();
  const double f = r0.contacts[0].normal_force, a = r0.contacts[0].contact_radius;
  const double km = mindlin_tangential_stiffness(a, s.youngs_modulus, s.poisson_ratio);
  const double delta_star = 3 * s.friction * f / (2 * km);
  double worst_t = 0, worst_c = 0;
  for (const double frac : {0.3, 0.7}) {
    const Shifted t = shifted(m, frac * delta_star);
    const double x = std::min(1.0, t.delta_t / delta_star);
    const double t_cm = 1 - std::pow(1 - x, 1.5);
    const double t_fe = t.tangential / (s.friction * t.force);
    const double c_cm = std::cbrt(1 - t_fe);
    std::printf("delta_t/delta* %.3f: T/(mu F) FE %.4f CM %.4f; c/a FE %.3f CM %.3f\n", x, t_fe,
                t_cm, t.stick_radius / a, c_cm);
    worst_t = std::max(worst_t, std::abs(t_fe - t_cm));
    worst_c = std::max(worst_c, std::abs(t.stick_radius / a - c_cm));
  }
  // 0.06 mu F: the FE full-stick stiffness is 5 % below Mindlin's (test above), which shifts the
  // curve by at most that much of mu F.
  report_measured("chain 3D: partial slip |T/(mu F) - Cattaneo-Mindlin| max (0.3, 0.7 delta*)",
                  worst_t, 0, 0.06, "Cattaneo 1938; Mindlin 1949; Johnson Eq. (7.50)");
  EXPECT_LT(worst_t, 0.06);
  // The stick radius is the outermost sticking node: within one and a half cells (h = a / 6).
  report_measured("chain 3D: stick radius |c/a - (1 - T/(mu F))^(1/3)| max", worst_c, 0, 0.25,
                  "Johnson Eq. (7.49)");
  EXPECT_LT(worst_c, 0.25);
  // Gross slip: every contact pair slips, T = mu F to the active-set tolerance.
  const Shifted g = shifted(m, 1.5 * delta_star);
  report_measured("chain 3D: gross slip T / (mu F) - 1 (delta_t = 1.5 delta*)",
                  g.tangential / (s.friction * g.force) - 1, 0, 1e-4, "Coulomb");
  EXPECT_NEAR(g.tangential / (s.friction * g.force), 1.0, 1e-4);
  // Friction removed: the contact carries no tangential load.
  Chain3dSettings s0 = s;
  s0.friction = 0;
  Chain3dModel m0(s0);
  const Chain3dResult& n0 = m0.solve_normal();
  const double f0 = n0.contacts[0].normal_force;
  const Shifted t0 = shifted(m0, 0.7 * delta_star);
  report_measured("chain 3D: frictionless T / F at 0.7 delta*", t0.tangential / f0, 0, 1e-9,
                  "no friction, no tangential load");
  EXPECT_LT(t0.tangential / f0, 1e-9);
}

// The isotropic friction cone (friction_cone) against Mindlin's unidirectional approximation
// (friction along y, pairs tied along z) on the Cattaneo-Mindlin problem: at 0.7 delta* both
// follow Cattaneo-Mindlin, the cone's slipping pairs carry friction across the load too, and at
// gross slip both carry T = mu F.
TEST(Chain3d, FrictionConeAgreesWithTheUnidirectionalModel) {
  double t_fe[2] = {0, 0}, lateral[2] = {0, 0}, gross[2] = {0, 0};
  unsigned iterations[2] = {0, 0};
  for (const bool cone : {false, true}) {
    Chain3dSettings s = two_beads(2e-4, 2, 1, 0.6); // h = a/3
    s.friction_cone = cone;
    Chain3dModel m(s);
    const Chain3dResult& r0 = m.solve_normal();
    const double f = r0.contacts[0].normal_force, a = r0.contacts[0].contact_radius;
    const double km = mindlin_tangential_stiffness(a, s.youngs_modulus, s.poisson_ratio);
    const double delta_star = 3 * s.friction * f / (2 * km);
    const Shifted t = shifted(m, 0.7 * delta_star);
    t_fe[cone] = t.tangential / (s.friction * t.force);
    lateral[cone] = m.result().contacts[0].lateral_friction / (s.friction * t.force);
    iterations[cone] = m.result().active_set_iterations;
    const Shifted g = shifted(m, 1.5 * delta_star);
    gross[cone] = g.tangential / (s.friction * g.force);
  }
  std::printf("0.7 delta*: T/(mu F) along y %.4f, cone %.4f (lateral sum |tau_z| %.4f mu F, %u and "
              "%u active-set iterations); gross slip %.5f, %.5f\n",
              t_fe[0], t_fe[1], lateral[1], iterations[0], iterations[1], gross[0], gross[1]);
  // the two friction models differ only in the slipping annulus, whose slip is nearly along the
  // load: they must agree better with each other than either does with the half-space theory
  // (0.06 mu F above); 0.02 mu F
  report_measured("chain 3D: friction cone against along-y, |T_cone - T_y| / (mu F) at 0.7 delta*",
                  std::abs(t_fe[1] - t_fe[0]), 0, 0.02, "Mindlin's approximation (Johnson §7.2)");
  EXPECT_NEAR(t_fe[1], t_fe[0], 0.02);
  EXPECT_EQ(lateral[0], 0.0);
  EXPECT_GT(lateral[1], 0.0); // the cone's slipping pairs carry friction along z
  // gross slip: every pair slips along the load, T = mu F
  EXPECT_NEAR(gross[1], 1.0, 1e-3);
  EXPECT_NEAR(gross[0], 1.0, 1e-4);
}

// Hard cases: a tiny overlap (2e-6 sigma, a/R = 1.4e-3: three more refinement levels) still meets
// Hertz; three beads carry the same force at both contacts (the middle bead's force balance).
TEST(Chain3d, TinyOverlapAndThreeBeadForceBalance) {
  const HertzError tiny = hertz_error(two_beads(2e-6, 3));
  std::printf("tiny overlap: a %+.4f p0 %+.4f h/a %.3f (%.1f s)\n", tiny.a, tiny.p0, tiny.h_over_a,
              tiny.seconds);
  // 3 %, the tolerance (the power-of-two refinement gives h = a/4 or so here).
  report_measured("chain 3D: tiny overlap a / a_Hertz(F) - 1 (2e-6 sigma, Q1)", tiny.a, 0, 0.03,
                  "Hertz; Johnson Eq. (4.22)");
  report_measured("chain 3D: tiny overlap p0 / p0_Hertz(F) - 1 (2e-6 sigma, Q1)", tiny.p0, 0, 0.03,
                  "Hertz; Johnson Eq. (4.22)");
  EXPECT_LT(std::abs(tiny.a), 0.03);
  EXPECT_LT(std::abs(tiny.p0), 0.03);

  Chain3dSettings s = two_beads(2e-4, 2);
  s.n_beads = 3;
  Chain3dModel m(s);
  const Chain3dResult& r = m.solve_normal();
  ASSERT_TRUE(r.converged);
  const double f0 = r.contacts[0].normal_force, f1 = r.contacts[1].normal_force;
  // The middle bead is free: its two contact forces balance to the solver tolerance (1e-10).
  report_measured("chain 3D: 3 beads, F_1 / F_0 - 1", f1 / f0 - 1, 0, 1e-6, "force balance");
  EXPECT_NEAR(f1 / f0, 1.0, 1e-6);
}

// The flow's traction load (Chain3dSettings::bead_air_traction) against the uniform pressure of
// bead_air_force: samples of the traction -dp n on the lower half of each bead and 0 on the upper
// half, on a Fibonacci sphere of 4000 directions, must load the chain as the pressure Delta p on
// the lower half does; the net force is the given one exactly.
TEST(Chain3d, FlowTractionLoadsTheChainAsThePressureItSamples) {
  const double dp = 20;
  Chain3dSettings s = two_beads(2e-4, 1);
  s.n_beads = 3;
  s.air_pressure = dp;
  const double f_bead = dp * M_PI * s.radius * s.radius;
  Chain3dSettings uniform = s, traction = s;
  uniform.bead_air_force.assign(3, f_bead);
  Chain3dSettings::BeadAirTraction b;
  const int n_samples = 4000;
  for (int i = 0; i < n_samples; ++i) {
    // Fibonacci sphere: uniform directions
    const double y = 1 - 2 * (i + 0.5) / n_samples, r = std::sqrt(1 - y * y);
    const double phi = i * M_PI * (3 - std::sqrt(5.0));
    const std::array<double, 3> n{r * std::cos(phi), y, r * std::sin(phi)};
    b.direction.push_back({n[0] * s.radius, n[1] * s.radius, n[2] * s.radius});
    b.traction.push_back(y < 0 ? std::array<double, 3>{-dp * n[0], -dp * n[1], -dp * n[2]}
                               : std::array<double, 3>{0, 0, 0});
  }
  b.force = {0, f_bead};
  traction.bead_air_traction.assign(3, b);
  Chain3dModel m_uniform(uniform), m_traction(traction);
  m_uniform.solve_normal();
  m_traction.solve_normal();
  const Chain3dResult ru = m_uniform.solve_shift(0), rt = m_traction.solve_shift(0);
  ASSERT_TRUE(ru.converged);
  ASSERT_TRUE(rt.converged);
  // the net force is the given one: the uniform correction is set on the discrete surface
  EXPECT_NEAR(rt.air_force / (3 * f_bead), 1.0, 1e-9);
  ASSERT_EQ(rt.air_traction_correction.size(), 3u);
  for (unsigned k = 0; k < 3; ++k) {
    // the sampled traction integrated over the model's discrete surface: its Q1 faces lie inside
    // the sphere, short of its area by up to 7 % at the coarse end beads of this mesh (Q2
    // mapping: within 2 %, measured); the uniform correction gives that part back. The
    // interpolation itself is tested in sphere_traction_test.
    report_measured("chain 3D: half-pressure traction on the Q1 surface, F_y / (dp pi R^2) - 1",
                    rt.air_traction_integral[k][1] / f_bead - 1, 0, 0.08,
                    "exact surface integral; Q1 surface area");
    EXPECT_NEAR(rt.air_traction_integral[k][1] / f_bead, 1.0, 0.08);
    EXPECT_LT(rt.air_traction_correction[k], 0.08);
  }
  // the contacts: the same tangential forces to 1 % (the uniform correction spreads a few per cent
  // of the load over the upper half; the contacts carry the net force on each bead)
  for (unsigned k = 0; k < 2; ++k)
    EXPECT_NEAR(rt.contacts[k].tangential_force / ru.contacts[k].tangential_force, 1.0, 0.01);
  EXPECT_TRUE(ru.air_traction_correction.empty());
  // both loads at once, or a bead without samples, are refused
  Chain3dSettings both = traction;
  both.bead_air_force.assign(3, f_bead);
  EXPECT_THROW(Chain3dModel m(both), std::invalid_argument);
  Chain3dSettings missing = traction;
  missing.bead_air_traction.pop_back();
  EXPECT_THROW(Chain3dModel m(missing), std::invalid_argument);
}

TEST(Chain3d, RefusesSettingsOutsideTheModel) {
  Chain3dSettings s;
  s.friction = 0; // 11 frictionless beads: the inner beads are a mechanism
  EXPECT_THROW(Chain3dModel m(s), std::invalid_argument);
  s = Chain3dSettings{};
  s.degree = 3;
  EXPECT_THROW(Chain3dModel m(s), std::invalid_argument);
  s = Chain3dSettings{};
  s.overlap = 0;
  EXPECT_THROW(Chain3dModel m(s), std::invalid_argument);
}

} // namespace
} // namespace airgrain::chain
