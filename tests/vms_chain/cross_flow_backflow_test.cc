// Hard case of the time-dependent cross flow (vms_chain/cross_flow.h): the wakes of the beads
// reach the traction-free outlet and air re-enters through it. Figures and commands: docs/chain.md
// §7c. Label `slow` (two marches of about 250 steps at 2.4e4 dofs; 10-20 min on 2 cores).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/measured.h"
#include "vms_chain/cross_flow.h"

using namespace airgrain::chain;

namespace {

// 3 beads of the paper's chain (sigma = 330 um) across a channel whose outlet is one diameter
// behind the chain axis, slip side walls at z = +-sigma, Delta p = 20 Pa switched on with the air
// at rest, SUPG, dt = 4 us: the jets between the beads and their wakes cross the outlet.
CrossFlowSettings near_outlet_channel(double beta) {
  const double sigma = 330e-6, r = 0.5 * sigma, spacing = sigma - 6.6e-8;
  CrossFlowSettings s;
  CrossFlowGeometry& g = s.geometry;
  for (int i = 0; i < 3; ++i) g.centres.push_back({(i - 1) * spacing, 0, 0});
  g.bead_radius = r, g.neck_radius = 0.3 * r;
  g.x_lo = g.centres.front()[0] - r - 0.5 * sigma, g.x_hi = g.centres.back()[0] + r + 0.5 * sigma;
  g.y_lo = -2 * sigma, g.y_hi = sigma, g.z_lo = -sigma, g.z_hi = sigma;
  g.bead_size = 0.5 * r, g.far_size = 1.5 * r, g.growth = 0.4;
  s.stokes = false;
  s.inlet_pressure = 20;
  s.time_scheme = CrossFlowTimeScheme::bdf2;
  s.time_step = 4e-6, s.end_time = 1.05e-3, s.average_from = 0.8;
  s.backflow_stabilization = beta;
  return s;
}

double largest_speed(const CrossFlowResult& r) {
  double m = 0;
  for (const CrossFlowSample& h : r.history) m = std::max(m, h.max_velocity);
  return m;
}

} // namespace

// Without the stabilization the march blows up once the wake reaches the outlet (measured: at
// 0.956 ms, max |u| 145 m/s; the blow-up guard stops it at 20 Bernoulli speeds); with beta = 1
// (the energy-stable value) the same case runs to 1.05 ms with the speeds bounded.
TEST(CrossFlowBackflow, OutletBackflowStabilizationKeepsTheWakeBounded) {
  const double bernoulli = std::sqrt(2 * 20 / 1.2); // 5.77 m/s
  CrossFlow plain(near_outlet_channel(0));
  const CrossFlowResult& r0 = plain.solve();
  std::printf("beta 0: %s (%s), %u steps, %.1f s, largest max |u| %.2f m/s\n",
              r0.converged ? "reached the end" : "stopped", r0.message.c_str(), r0.time_steps,
              r0.wall_seconds, largest_speed(r0));
  // the case is hard: unstabilized, it does not reach the end time
  EXPECT_FALSE(r0.converged);
  EXPECT_NE(r0.message.find("went unstable"), std::string::npos) << r0.message;

  CrossFlow stab(near_outlet_channel(1));
  const CrossFlowResult& r1 = stab.solve();
  ASSERT_TRUE(r1.converged) << r1.message;
  const double umax = largest_speed(r1);
  const CrossFlowSample& last = r1.history.back();
  const double dpa = 20 * r1.inlet_area;
  const double balance = (last.bead_force_y + last.wall_force_y + last.inertia_y +
                          last.convective_flux + last.outlet_backflow_y) /
                         dpa;
  std::printf("beta 1: %u steps, %.1f s, largest max |u| %.2f m/s (%.2f Bernoulli speeds), "
              "beads %.4e N, backflow term %.3e N (%.2e of dp A), balance %.8f\n",
              r1.time_steps, r1.wall_seconds, umax, umax / bernoulli, last.bead_force_y,
              last.outlet_backflow_y, last.outlet_backflow_y / dpa, balance);
  // Bounded: the steady speeds a pressure difference drives are of the Bernoulli speed; the
  // stabilized run stays below 2x it (measured 1.7x, the jets between the beads), the unstabilized
  // one passed 4x (22.7 m/s) 6 steps before it blew up.
  airgrain::testing::report_measured("cross_flow_backflow_max_speed_over_bernoulli",
                                     umax / bernoulli, 1.7, 0.3, "bounded: below 2");
  EXPECT_LT(umax, 2 * bernoulli);
  EXPECT_NEAR(balance, 1.0, 2e-5); // momentum balance with the term (FGMRES tolerance)
}
