// The air-grain coupling on the DEM's threads (coupled/air_coupling.h: gathers per grain block,
// spreading through per-block copies added in block order) gives the one-thread result up to the
// order of the sums (round-off), and the exchanged momentum still balances to round-off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "coupled/air_coupling.h"
#include "granular/threading.h"
#include "tests/measured.h"

using namespace airgrain;

namespace {

struct Outcome {
  std::vector<double> u, p; // air velocity on the faces, gauge pressure
  std::vector<Vec3> v;      // grain velocities by id
  double imbalance = 0;     // |to_air + to_grains - pending| / |to_grains|
};

// 16^3 = 4096 grains (above the 2048 the threaded loops need) on a jittered lattice in a periodic
// box of 8^3 cells, air driven upwards through them, gravity on: 20 coupled steps.
Outcome run(int threads) {
  const double d = 330e-6, a = 1.3 * d;
  const int n = 16;
  DemSettings s;
  s.dt = 2e-6;
  s.gravity_on = true;
  s.grain_contacts = false;
  s.threads = threads;
  DemSystem dem(s);
  int id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double jitter = 0.1 * a * std::sin(1.7 * id);
        dem.particles.add(id++, {(i + 0.5) * a + jitter, (j + 0.5) * a - jitter, (k + 0.5) * a},
                          d / 2, 2500);
      }
  for (int c = 0; c < 3; ++c) dem.periodic.periodic[c] = true;
  dem.periodic.lo = {0, 0, 0};
  dem.periodic.hi = {n * a, n * a, n * a};
  dem.setup();
  AirGrid g;
  g.n = {8, 8, 8};
  g.h = {n * a / 8, n * a / 8, n * a / 8};
  for (int c = 0; c < 3; ++c) g.side[c] = {AirBoundary::periodic, AirBoundary::periodic};
  AirCouplingSettings cs;
  cs.drag = DragModel::gidaspow;
  cs.pressure_gradient = false; // not an exchange: keeps the momentum ledger a pure balance
  cs.saffman_lift = true;
  cs.magnus_lift = true;
  AirCoupling air(g, AirProperties{}, cs);
  air.air().driving_gradient = {0, 0, 30.0};
  air.initialize(dem);
  for (int k = 0; k < 20; ++k) {
    air.step(dem, s.dt);
    dem.step();
  }
  Outcome o;
  for (int c = 0; c < 3; ++c)
    o.u.insert(o.u.end(), air.air().u.c[c].begin(), air.air().u.c[c].end());
  o.p = air.air().p;
  o.v.resize(dem.particles.n_local());
  for (std::size_t i = 0; i < dem.particles.n_local(); ++i)
    o.v[std::size_t(dem.particles.id[i])] = dem.particles.v[i];
  const AirCouplingTotals& t = air.totals();
  o.imbalance = norm(t.to_air + t.to_grains - t.pending) / std::max(1e-300, norm(t.to_grains));
  return o;
}

} // namespace

TEST(AirCouplingThreads, TwoThreadsGiveTheOneThreadResult) {
  if (available_threads() < 2) GTEST_SKIP() << "one thread available";
  const Outcome one = run(1), two = run(2);
  auto max_rel_difference = [](const std::vector<double>& a, const std::vector<double>& b) {
    double scale = 0, diff = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      scale = std::max(scale, std::abs(a[k]));
      diff = std::max(diff, std::abs(a[k] - b[k]));
    }
    return diff / scale;
  };
  ASSERT_EQ(one.u.size(), two.u.size());
  const double du = max_rel_difference(one.u, two.u);
  // the pressure against the pressure difference the imposed gradient drives across the box
  double dp = 0;
  for (std::size_t k = 0; k < one.p.size(); ++k) dp = std::max(dp, std::abs(one.p[k] - two.p[k]));
  dp /= 30.0 * 16 * 1.3 * 330e-6;
  double vscale = 0, vdiff = 0;
  for (std::size_t i = 0; i < one.v.size(); ++i) {
    vscale = std::max(vscale, norm(one.v[i]));
    vdiff = std::max(vdiff, norm(one.v[i] - two.v[i]));
  }
  // Only the order of the sums differs (round-off, 1e-16). The pressure is solved by AMG-CG to
  // a relative residual of 1e-10, and a round-off change of its right-hand side moves the
  // iterate within that tolerance (times the condition number): compared with the pressure drop
  // G L across the box it must stay below 1e-8; the velocities it corrects below 1e-9.
  airgrain::testing::report_measured("air velocity, 2 threads vs 1, max rel. difference", du, 0,
                                     1e-9, "order of sums only");
  airgrain::testing::report_measured("air pressure, 2 threads vs 1, max difference / (G L)", dp, 0,
                                     1e-8, "AMG-CG tolerance 1e-10");
  airgrain::testing::report_measured("grain velocities, 2 threads vs 1, max rel. difference",
                                     vdiff / vscale, 0, 1e-9, "order of sums only");
  EXPECT_LT(du, 1e-9);
  EXPECT_LT(dp, 1e-8);
  EXPECT_LT(vdiff, 1e-9 * vscale);
  EXPECT_GT(du + dp + vdiff, 0.0) << "the threaded path did not run (identical to the last bit)";
  EXPECT_LT(two.imbalance, 1e-12);
  EXPECT_LT(one.imbalance, 1e-12);
}
