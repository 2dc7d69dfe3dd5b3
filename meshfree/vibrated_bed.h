#pragma once
// A vibrated preparation of the quasi-2D bed (assembly_bed.h): the settled bed is shaken by its
// floor for a number of cycles and the chain assembly is taken mid-cycle, as the paper's Fig. 5
// assembly "has been found in earlier computer simulations of a vertically vibrated bed" (Sec.
// III): a bed in flight or landing has many chains of every size instead of the one chain of a
// settled bed, so the start of the air run has a chain-size distribution to fit (Schulz, Eq. (5)).
//
// The floor moves as z_f(t) = z_0 + A (1 - cos omega t), A = Gamma g / omega^2 (the paper's
// Gamma = A omega^2 / g): it starts at rest at z_0 with the bed's acceleration g Gamma upward
// and never goes below z_0, so the static gauze of the air run at z_0 is below every grain.
// During the shaking the chains of the bed are counted every `scan interval` of a cycle
// (analysis/chains.h, the scene's touch tolerance) and returned as a scan the user can choose a
// phase from (vibration.csv).
#include <cstddef>
#include <vector>

#include "granular/dem_system.h"

namespace airgrain::meshfree {

struct BedVibration {
  double gamma = 0;            // Gamma = A omega^2 / g; 0: no shaking
  double frequency = 30.8;     // Hz (one of the paper's, Fig. 2)
  double cycles = 2.5;         // cycles of shaking; the fractional part is the phase of the take
  double scan_interval = 0.02; // cycles between two chain counts
  double touch_tolerance = 0;  // m, gaps below this bond two grains in a chain
};

struct VibrationScanRow {
  double time = 0;              // s since the shaking began
  double floor_height = 0;      // m above z_0
  double floor_velocity = 0;    // m/s
  double mean_velocity_z = 0;   // m/s, of the grains
  std::size_t contacts = 0;     // grain-grain contacts
  std::size_t largest = 0;      // grains of the largest chain
  std::size_t chains = 0;       // chains (single grains included)
  std::size_t small_chains = 0; // chains of 2 ... 20 grains
};

struct VibratedBed {
  double amplitude = 0; // m, A
  std::vector<VibrationScanRow> scan;
};

// Shakes `dem` (the settled bed; its wall `floor_wall` is the plane floor at z_0) as above and
// leaves the floor where the shaking ended (its offset and velocity set); the caller removes it.
// Throws std::invalid_argument on gamma < 0, frequency <= 0 or cycles <= 0.
VibratedBed vibrate_bed(DemSystem& dem, std::size_t floor_wall, const BedVibration& v,
                        double gravity);

} // namespace airgrain::meshfree
