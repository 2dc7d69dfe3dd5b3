// Added mass (coupled/added_mass.h) against the analytic start of a sphere released from rest in
// still air: with buoyancy (from the pressure gradient) and added mass, Newton's law
//   m dv/dt = -(m - rho_a V) g - C_m rho_a V dv/dt
// gives dv/dt = -g (rho_p - rho_a) / (rho_p + C_m rho_a) while the drag is still negligible. A
// grain only 4 times denser than the air makes the added mass an 11 % effect (C_m = 1/2 at
// phi -> 1); the explicit per-air-step treatment converges to it geometrically, by the factor
// C_m rho_a / rho_p = 0.13 per air step.
#include <gtest/gtest.h>

#include <cmath>

#include "coupled/added_mass.h"
#include "coupled/air_coupling.h"
#include "tests/measured.h"

using namespace airgrain;

namespace {

const double rho_a = 1.2, g = 9.81;

struct Release {
  double acceleration; // mean dv/dt from 0.5 to 1 ms, m/s^2 (downwards positive)
  double phi;          // air fraction at the grain
};

// A 5 mm sphere of density rho_p in a periodic box of still air (2^3 cells of 1 cm), one-way
// coupled: the mean gradient rho_a g holds the air column and is the buoyancy on the grain.
Release release(double rho_p, bool added_mass, double dt_air) {
  DemSettings s;
  s.dt = dt_air;
  s.gravity_on = true;
  s.grain_contacts = false;
  DemSystem dem(s);
  dem.particles.add(0, {0.01, 0.01, 0.01}, 2.5e-3, rho_p);
  dem.setup();
  AirGrid grid;
  grid.n = {2, 2, 2};
  grid.h = {0.01, 0.01, 0.01};
  for (int k = 0; k < 3; ++k) grid.side[k] = {AirBoundary::periodic, AirBoundary::periodic};
  AirCouplingSettings cs;
  cs.drag = DragModel::wen_yu;
  cs.two_way = false;
  cs.pressure_gradient = true;
  cs.added_mass = added_mass;
  AirCoupling air(grid, AirProperties{}, cs);
  air.air().driving_gradient = {0, 0, rho_a * g};
  air.initialize(dem);
  double v_half = 0;
  const int n = int(std::lround(1e-3 / dt_air));
  for (int k = 0; k < n; ++k) {
    air.step(dem, dt_air);
    dem.step();
    if (k + 1 == n / 2) v_half = dem.particles.v[0].z;
  }
  return {-(dem.particles.v[0].z - v_half) / (0.5e-3), air.air_fraction_at(0)};
}

} // namespace

TEST(AirAddedMass, SphereReleasedFromRestAcceleratesAsTheAnalyticMass) {
  const double rho_p = 4 * rho_a;
  for (double dt : {2e-5, 1e-5}) {
    const Release with = release(rho_p, true, dt);
    const Release without = release(rho_p, false, dt);
    const double cm = air_forces::added_mass_coefficient(with.phi);
    const double exact = g * (rho_p - rho_a) / (rho_p + cm * rho_a);
    const double buoyant = g * (rho_p - rho_a) / rho_p;
    // Drag at 0.5-1 ms: |v| <= 7 mm/s, k v / (m a) <= 1 % (Wen-Yu at Re ~ 2, tau ~ 0.2 s): 1.5 %.
    airgrain::testing::report_measured(
        "released sphere dv/dt with added mass / analytic, dt_air = " + std::to_string(dt),
        with.acceleration / exact, 1.0, 0.015,
        "m dv/dt = -(m - rho V) g - C_m rho V dv/dt (Zuber C_m)");
    EXPECT_NEAR(with.acceleration / exact, 1.0, 0.015);
    // without it: buoyancy only, 11 % faster — the test tells the two apart
    EXPECT_NEAR(without.acceleration / buoyant, 1.0, 0.015);
    EXPECT_GT(without.acceleration / with.acceleration, 1.08);
  }
}

TEST(AirAddedMass, GrainsLighterThanTheirAddedMassAreRefused) {
  // rho_p / rho_a below C_m at the air-fraction floor: the explicit scheme would diverge
  EXPECT_THROW(release(1.0, true, 1e-5), std::invalid_argument);
}

TEST(AirAddedMass, ZubersCoefficient) {
  EXPECT_DOUBLE_EQ(air_forces::added_mass_coefficient(1.0), 0.5); // isolated sphere
  // Zuber (1964) at eps_s = 0.5: 0.5 (1 + 1) / 0.5 = 2
  EXPECT_DOUBLE_EQ(air_forces::added_mass_coefficient(0.5), 2.0);
}
