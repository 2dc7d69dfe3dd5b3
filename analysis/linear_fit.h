#pragma once
// Ordinary least squares y = a + b x with the standard errors of a and b from the residual
// variance s² = Σ r² / (n − 2) (e.g. Press et al., Numerical Recipes §15.2).
#include <cstddef>
#include <vector>

namespace airgrain::analysis {

struct LinearFit {
  double intercept = 0;
  double slope = 0;
  double intercept_error = 0;
  double slope_error = 0;
  double r_squared = 0;
  std::size_t n = 0;
};

// Needs at least two points with distinct x; throws std::invalid_argument otherwise.
LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

} // namespace airgrain::analysis
