#pragma once
// Filling a region with grains to a target solid fraction without overlaps, and settling the fill.
// Grains sit on a face-centred-cubic lattice whose spacing s gives the target fraction
// (phi = sqrt(2) <v> / s^3), jittered randomly inside the free space s - d_max so that no two
// overlap; where s would be below the largest diameter the lattice is made at s = d_max (1 + gap)
// and the column made taller, so the target number of grains still goes in and settles down.
#include <cstdint>
#include <string>

#include "granular/dem_system.h"

namespace airgrain {

enum class SizeDistribution { monodisperse, uniform, gaussian };

struct GrainSizes {
  SizeDistribution kind = SizeDistribution::monodisperse;
  double diameter = 330e-6; // mean, m
  double spread = 55e-6;    // uniform: half-width; gaussian: standard deviation (truncated at 2)
  double max_diameter() const;
  double mean_volume() const; // <pi d^3 / 6>
};

struct FillRegion {
  enum class Shape { box, annulus, sector } shape = Shape::box;
  Vec3 lo{}, hi{};                 // box (z range used by all shapes)
  double r_inner = 0, r_outer = 0; // annulus / sector about the z axis
  double sector_angle = 2 * M_PI;  // sector: polar angle in [0, angle)
  double wall_gap = 0.02;          // clearance from region boundaries, in grain diameters
  bool contains(const Vec3& x, double r) const;
  double volume() const;
};

struct FillResult {
  std::size_t n_grains = 0;
  double lattice_spacing = 0;
  double fill_height = 0;    // top of the filled column (m), may exceed region hi.z
  double solid_fraction = 0; // of the grains inserted in the region volume up to fill_height
};

// Adds grains (ids from first_id) to `sys`. `target_count` > 0 fixes the number instead of the
// fraction. Throws InputError-like std::invalid_argument when the target is impossible
// (fraction >= 0.74 or region too small).
FillResult fill_region(DemSystem& sys, const FillRegion& region, const GrainSizes& sizes,
                       double target_fraction, std::uint64_t seed, std::int64_t first_id = 0,
                       std::size_t target_count = 0);

// Runs `sys` until the mean kinetic energy per grain falls below `energy_per_grain` (J) or
// `max_time` (s) has passed; returns the simulated time used.
double settle(DemSystem& sys, double max_time, double energy_per_grain);

} // namespace airgrain
