// airgrain-air-study OUTDIR [CYCLES]: what accuracy costs in time (issue #4 item 6). Runs the
// shaken column of coupled/shaken_column.h (12 layers of 330 um beads, Gamma = 3, 30 Hz, CYCLES
// measured cycles, default 1, after one cycle of start-up) at several fidelities (coupling
// interval K, air cells per bead diameter, stiffness reduction, dt) and writes
// OUTDIR/air_study.csv and OUTDIR/air_study.png (flight fraction, the cycle-averaged suction under
// the flying bed and the minimum gap pressure against wall time).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/plot.h"
#include "coupled/shaken_column.h"

using namespace airgrain;

int main(int argc, char** argv) {
  const int cycles = argc == 3 ? std::atoi(argv[2]) : 1;
  if (argc < 2 || argc > 3 || cycles < 1) {
    std::fprintf(stderr, "usage: airgrain-air-study OUTDIR [CYCLES >= 1]\n");
    return 2;
  }
  const std::string out = argv[1];
  std::filesystem::create_directories(out);
  struct Case {
    std::string name;
    ColumnSettings s;
  };
  std::vector<Case> cases;
  const double d = 330e-6;
  auto add = [&](std::string n, double dt, double E, double h, int K) {
    ColumnSettings s;
    s.dt = dt;
    s.youngs_modulus = E;
    s.cell_size = h;
    s.interval = K;
    cases.push_back({n, s});
  };
  add("reference K=1 h=1d dt=1e-6 E=5e7", 1e-6, 5e7, d, 1);
  for (int K : {2, 5, 10, 20, 50}) add("K=" + std::to_string(K), 1e-6, 5e7, d, K);
  add("h=2d K=10", 1e-6, 5e7, 2 * d, 10);
  add("h=3d K=10", 1e-6, 5e7, 3 * d, 10);
  add("dt=2e-6 h=2d K=10", 2e-6, 5e7, 2 * d, 10);
  add("E=1e7 dt=2e-6 h=2d K=10", 2e-6, 1e7, 2 * d, 10);
  FILE* csv = std::fopen((out + "/air_study.csv").c_str(), "w");
  std::fprintf(csv, "case,dt,youngs_modulus,cell_size,interval,flight_fraction,"
                    "mean_flight_gap_pressure,min_gap_pressure,wall_seconds\n");
  std::vector<double> wall, flight, pmin, pmean;
  for (const Case& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    Column col = make_column(12, 3.0, 30.0, true, 0.012, c.s);
    const FlightResult r = shake(col, 30.0, 1, cycles);
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(csv, "\"%s\",%g,%g,%g,%d,%.6g,%.6g,%.6g,%.4g\n", c.name.c_str(), c.s.dt,
                 c.s.youngs_modulus, c.s.cell_size, c.s.interval, r.flight_fraction,
                 r.mean_flight_pressure, r.min_floor_pressure, w);
    std::fflush(csv);
    std::printf("%-32s flight %.4f  mean p in flight %8.3f Pa  min p %8.2f Pa  wall %.2f s\n",
                c.name.c_str(), r.flight_fraction, r.mean_flight_pressure, r.min_floor_pressure, w);
    wall.push_back(w);
    flight.push_back(r.flight_fraction);
    pmin.push_back(-r.min_floor_pressure / 100.0);
    pmean.push_back(-r.mean_flight_pressure / 10.0);
  }
  std::fclose(csv);
  analysis::Plot plot("shaken column in air: observables against cost", "wall time [s]",
                      "flight fraction, -mean / 10 Pa, -min gap pressure / 100 Pa");
  plot.add_points(wall, flight, "flight fraction", 0);
  plot.add_points(wall, pmin, "-min gap pressure / 100 Pa", 1);
  plot.add_points(wall, pmean, "-mean gap pressure in flight / 10 Pa", 2);
  plot.write_png(out + "/air_study.png");
  return 0;
}
