// The three-dimensional Galerkin chain between two rigid flat walls (vms_chain/chain_3d.h,
// EndSupport3d::walls): one bead against Hertz for a sphere on a rigid plane (Johnson, Contact
// Mechanics, 1985, Sec. 4.2), the force balances of a chain under the air load, and the chain that
// slides when the load exceeds the friction of both walls (Coulomb).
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

Chain3dSettings between_walls(unsigned n_beads, double cells_per_a, double wall_mu) {
  Chain3dSettings s;
  s.n_beads = n_beads;
  s.overlap = 2e-4 * 2 * s.radius; // the paper's overlap, a/R = 0.014
  s.cells_per_contact_radius = cells_per_a;
  s.supports = EndSupport3d::walls;
  s.wall_friction = wall_mu;
  return s;
}

double relative_difference(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

// One bead between frictionless walls at delta/2 each: Hertz for a sphere on a rigid plane
// (R* = R, E* = E / (1 - nu^2)) at the computed load, at the default test resolution (h = a/6).
// The wall at delta/2 is the mirror plane of a bead pair at delta, so the force is that of the
// pair: Hertz F(delta/2) for the sphere on the plane.
TEST(Chain3dWalls, OneBeadBetweenFrictionlessWallsMatchesHertz) {
  const Chain3dSettings s = between_walls(1, 4, 0.0);
  Chain3dModel m(s);
  const Chain3dResult& r = m.solve_normal();
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(r.contacts.size(), 0u);
  ASSERT_EQ(r.wall_contacts.size(), 2u);
  EXPECT_TRUE(r.held); // nothing pushes it along y
  const Contact3dResult& left = r.wall_contacts[0];
  const Contact3dResult& right = r.wall_contacts[1];
  const HertzContactPair hz =
      HertzContactPair::sphere_on_rigid_plane(s.radius, s.youngs_modulus, s.poisson_ratio);
  const double a_err = left.contact_radius / hz.contact_radius_at_force(left.normal_force) - 1;
  const double p_err = left.peak_pressure / hz.peak_pressure_at_force(left.normal_force) - 1;
  const double f_err = left.normal_force / hz.force(0.5 * s.overlap) - 1;
  std::printf("1 bead, frictionless walls: F %.6e N (Hertz %.6e), a %+.4f p0 %+.4f F %+.4f, "
              "%u dofs, %.1f s\n",
              left.normal_force, hz.force(0.5 * s.overlap), a_err, p_err, f_err, r.n_dofs,
              r.wall_seconds);
  // The 3 % at the default resolution (two beads give +0.9 %, -0.55 %, -0.27 % here).
  report_measured("chain 3D walls: a / a_Hertz(F) - 1 (1 bead, rigid plane, Q1, h = a/6)", a_err, 0,
                  0.03, "Hertz, sphere on a rigid plane; Johnson Eq. (4.22)");
  report_measured("chain 3D walls: p0 / p0_Hertz(F) - 1 (1 bead, rigid plane, Q1, h = a/6)", p_err,
                  0, 0.03, "Hertz, sphere on a rigid plane; Johnson Eq. (4.22)");
  report_measured("chain 3D walls: F / F_Hertz(delta/2) - 1 (1 bead, rigid plane, Q1, h = a/6)",
                  f_err, 0, 0.03, "Hertz, sphere on a rigid plane; Johnson Eq. (4.23)");
  EXPECT_LT(std::abs(a_err), 0.03);
  EXPECT_LT(std::abs(p_err), 0.03);
  EXPECT_LT(std::abs(f_err), 0.03);
  // Equilibrium along x: both walls carry the same force (to the CG tolerance 1e-10).
  EXPECT_LT(relative_difference(left.normal_force, right.normal_force), 1e-6);
  // Frictionless: no tangential force, every pair in contact slips (free), none sticks.
  EXPECT_EQ(left.n_stick, 0u);
  EXPECT_LT(std::abs(left.tangential_force), 1e-9 * left.normal_force);
}

// The same bead with friction at the walls (mu_w = 0.6) during the normal loading: the wall opposes
// the radial surface displacement of the bead (Goodman's effect; Dundurs beta =
// (1 - 2 nu) / (2 (1 - nu)) = 0.36 for glass on a rigid flat): a sticking core, a slipping rim, and
// a stiffer contact. The no-slip limit stiffens any axisymmetric contact by the factor
// (1 - nu) ln(3 - 4 nu) / (1 - 2 nu) = 1.047 at nu = 0.22 (Mossakovskii 1954; Borodich & Keer,
// Proc. R. Soc. A 460 (2004) 507, shape-independent), the frictionless (Hertz) limit by 1. That
// factor is for the stiffness at a given contact radius, the force here is at a given approach
// (measured +4.55 % at h = a/3, +4.89 % at h = a/6: docs/chain.md §8).
TEST(Chain3dWalls, FrictionAtTheWallsDuringTheNormalLoad) {
  Chain3dModel free_walls(between_walls(1, 2, 0.0));
  const Contact3dResult f0 = free_walls.solve_normal().wall_contacts.at(0);
  Chain3dModel rough_walls(between_walls(1, 2, 0.6));
  const Chain3dResult& r = rough_walls.solve_normal();
  ASSERT_TRUE(r.converged);
  EXPECT_TRUE(r.held);
  const Contact3dResult& f1 = r.wall_contacts.at(0);
  const double ratio = f1.normal_force / f0.normal_force - 1;
  std::printf("mu_w 0.6 vs 0: F %+.4f, stick %u slip %u of %u, stick radius / a %.3f, "
              "|T| / F %.2e\n",
              ratio, f1.n_stick, f1.n_slip, f1.n_active, f1.stick_radius / f1.contact_radius,
              std::abs(f1.tangential_force) / f1.normal_force);
  const double nu = 0.22;
  const double no_slip = (1 - nu) * std::log(3 - 4 * nu) / (1 - 2 * nu) - 1;
  report_measured("chain 3D walls: F(mu_w = 0.6) / F(mu_w = 0) - 1 (1 bead, Q1, h = a/3)", ratio,
                  no_slip, 0.015, "between Hertz (0) and the no-slip stiffening (Mossakovskii)");
  // Friction only opposes the radial slip, so the bead is not softer; the ratio lies at the scale
  // of the no-slip factor: at most 1.5 % above it, for the force at a given approach against the
  // stiffness at a given radius and for the force error at h = a/3 (-1.8 % on two beads) not
  // cancelling between the two runs.
  EXPECT_GE(ratio, -1e-6);
  EXPECT_LT(ratio, no_slip + 0.015);
  EXPECT_GT(f1.n_stick, 0u);
  // the radial tractions sum to nothing along y
  EXPECT_LT(std::abs(f1.tangential_force), 1e-6 * f1.normal_force);
  // The isotropic friction cone lets the rim slip radially in z too (along y only, z is tied in
  // every pair in contact, a constraint the cone removes): the contact is no stiffer than with
  // friction along y, still at least Hertz, with a sticking core inside a slipping rim and
  // friction across y (measured +4.01 % against +4.55 %, stick radius 0.68 a against 1.02 a).
  Chain3dSettings sc = between_walls(1, 2, 0.6);
  sc.friction_cone = true;
  Chain3dModel cone_walls(sc);
  const Chain3dResult& rc = cone_walls.solve_normal();
  ASSERT_TRUE(rc.converged);
  const Contact3dResult& fc = rc.wall_contacts.at(0);
  const double ratio_cone = fc.normal_force / f0.normal_force - 1;
  std::printf("cone: F %+.4f, stick %u slip %u, stick radius / a %.3f, lateral friction / F %.3f\n",
              ratio_cone, fc.n_stick, fc.n_slip, fc.stick_radius / fc.contact_radius,
              fc.lateral_friction / fc.normal_force);
  report_measured("chain 3D walls, friction cone: F(mu_w = 0.6) / F(mu_w = 0) - 1", ratio_cone,
                  no_slip, 0.015, "between Hertz (0) and the no-slip stiffening (Mossakovskii)");
  EXPECT_GE(ratio_cone, -1e-6);
  EXPECT_LE(ratio_cone, ratio + 1e-6);
  EXPECT_GT(fc.n_stick, 0u);
  EXPECT_GT(fc.n_slip, 0u);
  EXPECT_LT(fc.stick_radius, fc.contact_radius);
  EXPECT_GT(fc.lateral_friction, 0.0);
}

// Three beads between rough walls under Delta p = 20 Pa on the lower half of every bead: the
// walls carry the whole air load by friction (force balance along y), symmetrically, and every
// contact carries the same normal force (balance along x). (2e4 Pa, used here before the hanging
// vertices were made consistent, rolls the beads far beyond their patches' lift-off, where the
// static small-rotation model has no solution: see ChainBeyondTheWallFrictionIsReportedNotSolved.)
TEST(Chain3dWalls, ThreeBeadsUnderAnAirLoadBalanceForces) {
  Chain3dSettings s = between_walls(3, 2, 0.6);
  s.air_pressure = 20;
  Chain3dModel m(s);
  m.solve_normal();
  const Chain3dResult& r = m.solve_shift(0.0);
  ASSERT_TRUE(r.converged);
  ASSERT_TRUE(r.held);
  const double load = 3 * s.air_pressure * M_PI * s.radius * s.radius;
  const double t_left = r.wall_contacts[0].tangential_force;
  const double t_right = r.wall_contacts[1].tangential_force;
  std::printf("3 beads, 20 Pa: air %.6e N (3 dp pi R^2 %.6e), walls %.6e %.6e N, contacts "
              "%.6e %.6e N, unbalanced %.2e\n",
              r.air_force, load, t_left, t_right, r.contacts[0].tangential_force,
              r.contacts[1].tangential_force, r.unbalanced_force);
  // the loaded half surfaces are chosen face by face: -0.8 % on the 11-bead chain
  EXPECT_LT(relative_difference(r.air_force, load), 0.015);
  // y: the walls' friction balances the load to the CG tolerance
  EXPECT_LT(std::abs(t_left + t_right + r.air_force), 1e-6 * r.air_force);
  // symmetry about the middle bead (the mesh is mirror-symmetric): the halves of the load
  EXPECT_LT(relative_difference(t_left, t_right), 1e-3);
  // x: every contact carries the same normal force
  for (const auto& c : r.contacts)
    EXPECT_LT(relative_difference(c.normal_force, r.wall_contacts[0].normal_force), 1e-6);
  EXPECT_LT(relative_difference(r.wall_contacts[0].normal_force, r.wall_contacts[1].normal_force),
            1e-6);
}

// Hard case: the load beyond what both walls' friction can carry. One bead, mu_w = 0.6: the chain
// slides (held = false), every wall pair slips at mu lambda, and the pin carries the rest:
// F_air + T_walls + unbalanced = 0 with |T_walls| = mu_w (F_left + F_right). Below the limit it is
// held by a sticking core.
TEST(Chain3dWalls, ChainSlidesWhenTheLoadExceedsTheWallFriction) {
  Chain3dSettings s = between_walls(1, 2, 0.6);
  const double f_hertz =
      HertzContactPair::sphere_on_rigid_plane(s.radius, s.youngs_modulus, s.poisson_ratio)
          .force(0.5 * s.overlap);
  // the pressure whose load on the lower half is k times both walls' friction 2 mu F
  const auto pressure = [&](double k) {
    return k * 2 * s.wall_friction * f_hertz / (M_PI * s.radius * s.radius);
  };
  for (const double k : {0.5, 1.5}) {
    s.air_pressure = pressure(k);
    Chain3dModel m(s);
    m.solve_normal();
    const Chain3dResult& r = m.solve_shift(0.0);
    ASSERT_TRUE(r.converged) << k;
    const Contact3dResult& left = r.wall_contacts[0];
    const Contact3dResult& right = r.wall_contacts[1];
    const double t_walls = left.tangential_force + right.tangential_force;
    const double capacity = s.wall_friction * (left.normal_force + right.normal_force);
    std::printf("load %.1f x 2 mu F: held %d, air %.4e, walls %.4e (capacity %.4e), pin %.4e N, "
                "stick %u + %u\n",
                k, int(r.held), r.air_force, t_walls, capacity, r.unbalanced_force, left.n_stick,
                right.n_stick);
    EXPECT_LT(std::abs(r.air_force + t_walls + r.unbalanced_force), 1e-6 * r.air_force) << k;
    if (k < 1) {
      EXPECT_TRUE(r.held);
      EXPECT_EQ(r.unbalanced_force, 0.0);
      EXPECT_GT(left.n_stick + right.n_stick, 0u);
    } else {
      EXPECT_FALSE(r.held);
      EXPECT_EQ(left.n_stick + right.n_stick, 0u);
      EXPECT_LT(relative_difference(std::abs(t_walls), capacity), 1e-6);
      EXPECT_LT(relative_difference(r.unbalanced_force, -(r.air_force - capacity)), 1e-6);
    }
  }
}

// Hard case: three beads at 1.5 x the walls' friction. The static model has no solution here:
// the beads roll far beyond their patches' lift-off (and the contact normal forces rise with the
// load as the chain arches between the rigid walls, so the sliding state's friction exceeds the
// load while in the held state the contacts slip through). The solve must say so within its
// iteration budget instead of handing a singular system to CG. (Before the hanging vertices were
// made consistent, a spurious rotational stiffness of the beads held them, and the state was
// reported as a free bead after a few iterations.)
TEST(Chain3dWalls, ChainBeyondTheWallFrictionIsReportedNotSolved) {
  Chain3dSettings s = between_walls(3, 2, 0.6);
  s.max_active_set_iterations = 15;
  const double f_hertz =
      HertzContactPair::sphere_on_rigid_plane(s.radius, s.youngs_modulus, s.poisson_ratio)
          .force(0.5 * s.overlap);
  s.air_pressure = 1.5 * 2 * s.wall_friction * f_hertz / (3 * M_PI * s.radius * s.radius);
  Chain3dModel m(s);
  m.solve_normal();
  const Chain3dResult& r = m.solve_shift(0.0);
  std::printf("3 beads at 1.5 x 2 mu F: converged %d, free bead %d, CG failed %d, %u active-set "
              "iterations, %.1f s\n",
              int(r.converged), r.free_bead, int(r.linear_solver_failed), r.active_set_iterations,
              r.wall_seconds);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.linear_solver_failed);
  EXPECT_LE(r.active_set_iterations, 15u);
}

TEST(Chain3dWalls, RefusesWhatTheWallsCannotDo) {
  Chain3dSettings s = between_walls(1, 2, 0.0);
  s.air_pressure = 20;
  EXPECT_THROW(Chain3dModel m(s), std::invalid_argument);
  Chain3dSettings rolling = between_walls(2, 2, 0.6);
  Chain3dModel m(rolling);
  m.solve_normal();
  EXPECT_THROW(m.solve_rotation(1e-3), std::invalid_argument);
  Chain3dSettings clamped_one = between_walls(1, 2, 0.6);
  clamped_one.supports = EndSupport3d::clamped;
  EXPECT_THROW(Chain3dModel c(clamped_one), std::invalid_argument);
}

} // namespace
} // namespace airgrain::chain
