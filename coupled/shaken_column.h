#pragma once
// A shaken column of soft beads in a slab, with or without the coarse air: the small scene of the
// shaken-bed tests and of the accuracy-vs-cost study (airgrain-air-study).
#include <cmath>
#include <memory>

#include "coupled/air_coupling.h"
#include "coupled/air_output.h"

namespace airgrain {

struct ColumnSettings {
  double dt = 2e-6;            // contact time of the soft beads ~ 2e-5 s: 10 steps per contact
  double youngs_modulus = 5e7; // Pa, soft beads
  double cell_size = 2 * 330e-6;
  int interval = 10; // K
};
inline constexpr double d = 330e-6;
inline constexpr int nx = 6, ny = 6;

struct Column {
  std::unique_ptr<DemSystem> dem;
  std::unique_ptr<AirCoupling> air;
  double H = 0;
};

// nz layers of touching soft beads (simple cubic) in a slab: x periodic, walls across the gap y,
// floor at z = 0; air on a grid of 2 d cells up to `top` (open), optional.
inline Column make_column(int nz, double gamma, double freq, bool with_air, double top,
                          const ColumnSettings& cs_in = {}) {
  DemSettings s;
  s.dt = cs_in.dt;
  s.grain_material.youngs_modulus = cs_in.youngs_modulus;
  s.wall_material = s.grain_material;
  s.friction_model = FrictionModel::coulomb;
  const double w = 2 * M_PI * freq;
  s.frame_motion = TimeFunction::sinusoidal(gamma * 9.81 / (w * w), w);
  Column col;
  col.dem = std::make_unique<DemSystem>(s);
  DemSystem& dem = *col.dem;
  int id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        dem.particles.add(id++, {(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d}, d / 2, 2500);
  dem.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  dem.walls.push_back(Wall::plane("front", {0, 0, 0}, {0, 1, 0}));
  dem.walls.push_back(Wall::plane("back", {0, ny * d, 0}, {0, -1, 0}));
  dem.periodic.periodic[0] = true;
  dem.periodic.lo = {0, 0, 0};
  dem.periodic.hi = {nx * d, ny * d, 1.0};
  dem.setup();
  col.H = nz * d;
  if (with_air) {
    AirGrid g;
    // cells as close to cell_size as the column's 6 d x 6 d cross-section allows
    const int nc = std::max(1, int(std::lround(6 * d / cs_in.cell_size)));
    const double h = 6 * d / nc;
    g.n = {nc, nc, int(std::ceil(top / h))};
    g.h = {h, h, h};
    AirCouplingSettings cs;
    cs.interval = cs_in.interval;
    col.air = std::make_unique<AirCoupling>(g, AirProperties{}, cs);
    col.air->initialize(dem);
  }
  return col;
}

struct FlightResult {
  double flight_fraction = 0;    // part of the measured cycles without floor contact
  double min_floor_pressure = 0; // Pa, gauge, in the bottom cell layer (a landing spike)
  // Pa, gauge: the mean pressure of the bottom cell layer over the air steps in flight, averaged
  // over all measured cycles (the cycle-averaged suction under the flying bed)
  double mean_flight_pressure = 0;
  bool finite = true;
  std::size_t lost = 0;
};

inline FlightResult shake(Column& col, double freq, int skip_cycles, int cycles) {
  DemSystem& dem = *col.dem;
  const int K = col.air ? col.air->settings().interval : 10;
  const double T = 1 / freq;
  long in_flight = 0, total = 0;
  double flight_pressure_sum = 0;
  FlightResult r;
  while (dem.time < (skip_cycles + cycles) * T) {
    if (col.air) col.air->step(dem, K * dem.settings.dt);
    dem.run(K);
    if (dem.time < skip_cycles * T) continue;
    ++total;
    const bool flying = dem.wall_forces()[0].z == 0 && dem.diagnostics.n_wall_contacts == 0;
    if (flying) ++in_flight;
    if (col.air && flying) flight_pressure_sum += floor_layer_pressure(col.air->air());
    if (col.air) {
      const AirSolver& a = col.air->air();
      for (int j = 0; j < a.grid().n[1]; ++j)
        for (int i = 0; i < a.grid().n[0]; ++i)
          r.min_floor_pressure = std::min(r.min_floor_pressure, a.p[a.grid().cell_index(i, j, 0)]);
    }
  }
  r.flight_fraction = double(in_flight) / double(std::max<long>(total, 1));
  r.mean_flight_pressure = flight_pressure_sum / double(std::max<long>(in_flight, 1));
  for (std::size_t i = 0; i < dem.particles.n_local(); ++i) {
    const Vec3& x = dem.particles.x[i];
    if (!isfinite(x) || !isfinite(dem.particles.v[i])) r.finite = false;
    if (x.y < 0 || x.y > ny * d || x.z < 0) ++r.lost;
  }
  return r;
}
} // namespace airgrain
