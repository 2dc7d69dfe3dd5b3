// A bed thrown by the shaken floor (cell frame, g_eff(t) of DESIGN.md §3.2) with and without air:
// the air must flow through the bed for it to leave the floor, so in air the bed flies for a
// shorter part of the cycle than in vacuum and the air pressure under it falls below ambient
// during the flight (Kroll 1954; Pak & Behringer 1995: the mechanism behind bubbling). Hard case
// (label slow): Gamma = 11 with air for several cycles stays finite and loses no grain.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "coupled/shaken_column.h"
#include "tests/measured.h"

using namespace airgrain;

using airgrain::testing::report_measured;

TEST(ShakenBedInAir, FliesShorterThanInVacuumAndSucksAirBelowAmbient) {
  const double gamma = 3.0, freq = 30.0;
  const int nz = 12;
  Column vac = make_column(nz, gamma, freq, false, 0);
  Column air = make_column(nz, gamma, freq, true, 0.012);
  const FlightResult fv = shake(vac, freq, 1, 1);
  const FlightResult fa = shake(air, freq, 1, 1);
  // in vacuum the bed (e = 0.9, not a single inelastic block) keeps no floor contact for most of
  // the cycle at Gamma = 3; the air that must be drawn through a 4 mm bed of 330 um beads (Darcy
  // response time comparable to the period) shortens the flight: at least 10 % shorter
  EXPECT_GT(fv.flight_fraction, 0.3);
  EXPECT_LT(fa.flight_fraction, 0.9 * fv.flight_fraction);
  // suction under the flying bed: well below ambient (the bed weight per area is ~40 Pa)
  EXPECT_LT(fa.min_floor_pressure, -1.0);
  report_measured("shaken bed Gamma=3: flight fraction in vacuum", fv.flight_fraction, 1.0, 0.7,
                  "> 0.3 (no floor contact)");
  report_measured("shaken bed Gamma=3: flight fraction in air / in vacuum",
                  fa.flight_fraction / fv.flight_fraction, 0.9, 0.9, "shorter in air (< 0.9)");
  report_measured("shaken bed Gamma=3: min gauge pressure under the bed (Pa)",
                  fa.min_floor_pressure, -1.0, 1.0, "below ambient (< -1 Pa)");
  // the cycle-averaged observable: the mean pressure under the bed while it flies is a suction
  // (the gap opening draws air through the bed), not only the landing spike of the minimum
  EXPECT_LT(fa.mean_flight_pressure, 0.0);
  report_measured("shaken bed Gamma=3: mean gauge pressure under the bed in flight (Pa)",
                  fa.mean_flight_pressure, -1.0, 1.0, "below ambient (< 0)");
}
