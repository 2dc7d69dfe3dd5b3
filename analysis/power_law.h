#pragma once
// Continuous power law p(τ) = (α − 1)/τ_min (τ/τ_min)^{−α}, τ ≥ τ_min, fitted by maximum likelihood
// (Clauset, Shalizi & Newman, SIAM Review 51, 661, 2009, Eqs. 3.1 and 3.2):
//
//   α = 1 + n [Σ_i ln(τ_i/τ_min)]^{−1},   σ_α = (α − 1)/√n,
//
// over the n samples τ_i ≥ τ_min. The fit range lower bound τ_min is either given or chosen as the
// sample value that minimizes the Kolmogorov–Smirnov distance between the tail's empirical and
// fitted distributions (their §3.3). Paper: waiting times between bursts, α = 2.2 (Fig. 9c).
#include <cstddef>
#include <vector>

namespace airgrain::analysis {

struct PowerLawFit {
  double alpha = 0;
  double alpha_error = 0;
  double x_min = 0; // fit range: [x_min, largest sample]
  double x_max = 0;
  double ks_distance = 0; // sup |S(x) − P(x)| over the tail
  std::size_t n_tail = 0;
  std::size_t n_total = 0;
};

// Throws std::invalid_argument when fewer than two samples lie at or above x_min > 0.
PowerLawFit fit_power_law(const std::vector<double>& samples, double x_min);

// τ_min by the KS criterion, among the sample values that leave at least `min_tail` samples.
PowerLawFit fit_power_law_scan(const std::vector<double>& samples, std::size_t min_tail = 20);

} // namespace airgrain::analysis
