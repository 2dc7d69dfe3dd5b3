#pragma once
// Box-counting (Kolmogorov) fractal dimension (paper Sec. III, Figs. 5d and 10e): N(R), the number
// of boxes of side R that hold part of the set, scales as N ∝ R^{−D} over the scaling range
// [R_min, R_max]; D is the slope of ln N against ln(1/R) by least squares there, its uncertainty
// the slope's standard error. Box sides form the geometric sequence R_min · ratio^k.
//
// Sets: a binary image (2D, sides in pixels), points in the plane (a projection of a chain,
// sides in m) or points in space (3D, a grain set by its centres, sides in m). The paper's lower
// bound for chains is 0.88 σ.
//
// Default range (a bound ≤ 0): images from 1 pixel to min(width, height)/8; points from extent/8
// down to the side where the count reaches a tenth of the points. Sides above 1/8 of the extent
// are left out because there the count is dominated by how the set's ends fall on the grid
// (for a small point set with a given R_min the top is raised to R_min ratio², at most half the
// extent, so that three sides remain).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analysis/linear_fit.h"
#include "core/vec3.h"

namespace airgrain::analysis {

struct BoxCountOptions {
  double min_size = 0; // R_min; ≤ 0: 1 pixel (images), or see below (points)
  double max_size = 0; // R_max; ≤ 0: extent/8 (8 boxes across the set)
  double ratio = 2;    // successive sides differ by this factor, > 1
  // Points only, when min_size ≤ 0: the smallest side of the sequence is the largest one at which
  // N(R) ≥ n_points/10: at least ~10 points per filled box, so that random sampling of the set
  // leaves no box empty (e^{−10}); below it the count saturates at the number of points.
  // Grid shifts per axis (k/grid_offsets of a side, k < grid_offsets): N(R) is the smallest count
  // over the grid_offsets^d shifted grids, the closest of them to a minimal cover (the definition
  // of the box-counting dimension), which removes most of the dependence on where the grid falls.
  int grid_offsets = 1;
  bool has_origin = false; // grid anchored at `origin` instead of the set's lower corner
  Vec3 origin{};
};

struct BoxCount {
  std::vector<double> sizes;       // R, all evaluated sides (ascending)
  std::vector<double> counts;      // N(R)
  double fit_min = 0, fit_max = 0; // scaling range used for the fit
  std::size_t n_fit = 0;
  LinearFit fit; // ln N = intercept + D ln(1/R)
  double dimension = 0, dimension_error = 0;
};

// mask: row-major, nonzero = in the set.
BoxCount box_count_image(const std::vector<std::uint8_t>& mask, int width, int height,
                         const BoxCountOptions& options = {});
// dimension 2 uses x and y of each point (project first with project_points), 3 uses x, y, z.
BoxCount box_count_points(const std::vector<Vec3>& points, int dimension,
                          const BoxCountOptions& options = {});

// Projection onto a coordinate plane: "xy", "xz" or "yz" (first letter → x, second → y).
std::vector<Vec3> project_points(const std::vector<Vec3>& points, const char* plane);

} // namespace airgrain::analysis
