// The vibrated preparation of the mesh-free chain scene (meshfree/vibrated_bed.h; issue #7,
// item 5): a grain on the shaken floor takes off where the floor's downward acceleration first
// exceeds g and then flies on the free parabola until it meets the floor again (the bouncing
// ball: Luck & Mehta 1993; here checked against the same equations solved in the test), the floor
// follows z_0 + A (1 - cos omega t) and never goes below z_0, and the scene's vibrated take has
// chains of 2 ... 20 grains to fit where the settled bed is a single chain.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/tool_run.h"

#include "granular/dem_system.h"
#include "granular/fill.h"
#include "granular/material.h"
#include "granular/time_step.h"
#include "meshfree/vibrated_bed.h"

namespace fs = std::filesystem;
using namespace airgrain;
using namespace airgrain::meshfree;

namespace {

constexpr double g = 9.81, r = 165e-6, rho = 2500;

// One grain resting on a plane floor at z = 0 (soft grains as in the scene: E = 5e7 Pa).
DemSystem one_grain_on_the_floor() {
  DemSettings ds;
  ds.grain_material.youngs_modulus = 5e7;
  ds.grain_material.density = rho;
  ds.wall_material = ds.grain_material;
  const double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  ds.dt =
      hertz_contact_time(m, r, effective_youngs_modulus(ds.grain_material, ds.wall_material), 0.5) /
      30;
  DemSystem dem(ds);
  dem.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  dem.particles.add(0, {0, 0, r}, r, rho);
  dem.setup();
  settle(dem, 0.05, 0.5 * m * 1e-10); // at rest: below 1e-5 m/s
  return dem;
}

} // namespace

TEST(VibratedBed, AGrainTakesOffWhereTheFloorDeceleratesFasterThanGravityAndFliesFreely) {
  for (double gamma : {2.0, 3.0}) {
    DemSystem dem = one_grain_on_the_floor();
    BedVibration v;
    v.gamma = gamma;
    v.frequency = 30.8;
    v.cycles = 1.0;
    v.scan_interval = 0.002;
    const VibratedBed out = vibrate_bed(dem, 0, v, g);
    const double omega = 2 * M_PI * v.frequency, A = out.amplitude;
    EXPECT_NEAR(A * omega * omega / g, gamma, 1e-12);
    // the floor: z_0 + A (1 - cos omega t) at every scan row (so never below z_0)
    for (const VibrationScanRow& row : out.scan) {
      EXPECT_NEAR(row.floor_height, A * (1 - std::cos(omega * row.time)), 1e-12 * A);
      EXPECT_NEAR(row.floor_velocity, A * omega * std::sin(omega * row.time), 1e-9);
    }
    // take-off: the floor's acceleration A omega^2 cos(omega t) reaches -g at
    // cos(omega t0) = -1 / Gamma; the grain then has the floor's velocity v0 = A omega sin(omega
    // t0)
    const double t0 = std::acos(-1 / gamma) / omega, v0 = A * omega * std::sin(omega * t0);
    // Detected when the grain is 1e-3 m/s faster than the floor: its excess speed grows as
    // (1/2) A omega^3 sin(omega t0) (t - t0)^2, which gives the expected detection lag. (A lower
    // threshold sees the contact's own oscillation, ~1e-4 m/s, excited when the shaking starts.)
    const double threshold = 1e-3;
    const double lag = std::sqrt(2 * threshold / (A * std::pow(omega, 3) * std::sin(omega * t0)));
    double measured_t0 = -1;
    for (const VibrationScanRow& row : out.scan)
      if (row.mean_velocity_z - row.floor_velocity > threshold) {
        measured_t0 = row.time;
        break;
      }
    // 0.006 cycles: the scan interval (0.002) plus the soft contact's relaxation and oscillation
    // (period ~1e-3 cycles), plus the higher Taylor terms of the excess speed
    const double miss_cycles = (measured_t0 - t0 - lag) * v.frequency;
    std::printf("[figure] Gamma %.0f: take-off detected at %.4f cycles, expected %.4f "
                "(arccos(-1/Gamma)/2pi = %.4f plus the detection lag %.4f)\n",
                gamma, measured_t0 * v.frequency, (t0 + lag) * v.frequency, t0 * v.frequency,
                lag * v.frequency);
    ASSERT_GT(measured_t0, 0) << "the grain never left the floor";
    EXPECT_LT(std::abs(miss_cycles), 0.006);
    // free flight: v = v0 - g (t - t0) until the floor catches up with the parabola
    double t_land = t0 + 1e-6;
    const double z0 = A * (1 - std::cos(omega * t0));
    auto gap = [&](double t) {
      return z0 + v0 * (t - t0) - 0.5 * g * (t - t0) * (t - t0) - A * (1 - std::cos(omega * t));
    };
    while (gap(t_land) > 0 && t_land < 2 / v.frequency) t_land += 1e-6;
    int checked = 0;
    for (const VibrationScanRow& row : out.scan)
      if (row.time > t0 + 0.02 / v.frequency && row.time < t_land - 0.02 / v.frequency) {
        // velocity Verlet is exact for constant g; 0.2 % of v0 allows for the soft contact's
        // release, which lets the grain go slightly after the rigid take-off time
        EXPECT_NEAR(row.mean_velocity_z, v0 - g * (row.time - t0), 2e-3 * v0) << row.time;
        ++checked;
      }
    std::printf("[figure] Gamma %.0f: flight of %.4f cycles, %d scan rows on the parabola\n", gamma,
                (t_land - t0) * v.frequency, checked);
    EXPECT_GT(checked, 20);
  }
}

TEST(VibratedBed, RejectsNonsense) {
  DemSystem dem = one_grain_on_the_floor();
  BedVibration v;
  v.gamma = -1;
  EXPECT_THROW(vibrate_bed(dem, 0, v, g), std::invalid_argument);
  v.gamma = 2;
  v.cycles = 0;
  EXPECT_THROW(vibrate_bed(dem, 0, v, g), std::invalid_argument);
  v.cycles = 1;
  EXPECT_THROW(vibrate_bed(dem, 3, v, g), std::invalid_argument);
}

namespace {

using airgrain::testing::read_text;
int run(const std::string& a) {
  return airgrain::testing::run_quietly(AIRGRAIN_MESHFREE_EXE, a);
}
std::string read(const fs::path& p) {
  return read_text(p);
}

double json_number(const std::string& json, const std::string& object, const std::string& key) {
  const std::size_t o = json.find("\"" + object + "\"");
  if (o == std::string::npos) return NAN;
  const std::size_t k = json.find("\"" + key + "\"", o);
  if (k == std::string::npos) return NAN;
  return std::stod(json.substr(json.find(':', k) + 1));
}

} // namespace

TEST(VibratedBed, TheSceneTakesAVibratedBedWithChainsOfEverySize) {
  const std::string small_case =
      std::string(AIRGRAIN_SOURCE_DIR) + "/cases/meshfree_chain_scene_small.prm";
  const fs::path dir = fs::temp_directory_path() / ("airgrain_vib_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // 480 grains, 12 rows (the depth of the paper-size scene), taken as the bed lands in its third
  // cycle; no air step (end time 0): only the preparation and the chains at t = 0.
  const std::string common = " --set Assembly/grains=480 --set 'Assembly/grains per row=40'"
                             " --set 'Run/end time=0' --output " +
                             dir.string();
  ASSERT_EQ(run(small_case + common + " --set 'Assembly/vibration Gamma=2'" +
                " --set 'Assembly/vibration cycles=3.1'"),
            0);
  const std::string json = read(dir / "run.json");
  ASSERT_TRUE(fs::exists(dir / "vibration.csv"));
  EXPECT_TRUE(fs::exists(dir / "vibration.png"));
  EXPECT_NEAR(json_number(json, "vibration", "Gamma"), 2, 1e-12);
  const double largest = json_number(json, "chains_start", "largest_chain");
  const double fitted = json_number(json, "chains_start", "schulz_chains_fitted");
  std::printf("[figure] vibrated take of 480 grains: largest chain %.0f, %.0f chains of 2..20 "
              "fitted, Schulz z = %.3g\n",
              largest, fitted, json_number(json, "chains_start", "schulz_z"));
  // A landing bed: most grains in one chain, and small chains to fit (a settled bed has none)
  EXPECT_GT(largest, 0.5 * 480);
  EXPECT_GE(fitted, 5);
  // bad input: exit 2, the run directory is kept
  EXPECT_EQ(run(small_case + common + " --overwrite --set 'Assembly/vibration Gamma=-1'"), 2);
  EXPECT_TRUE(fs::exists(dir / "run.json"));
  fs::remove_all(dir);
}
