#pragma once
// Probability density estimates from samples: equal-width bins, or logarithmic bins for heavy
// tails (waiting times, chain sizes). p_b = n_b / (N Δ_b) at the bin centre (geometric centre
// for logarithmic bins); empty bins are kept with p = 0 (plots on log axes skip them).
#include <cstddef>
#include <vector>

namespace airgrain::analysis {

struct Histogram {
  std::vector<double> edges;   // n_bins + 1
  std::vector<double> centres; // n_bins
  std::vector<double> counts;
  std::vector<double> density;
  std::size_t n_samples = 0; // all samples, including those outside the edges
};

Histogram linear_histogram(const std::vector<double>& samples, double lo, double hi, int n_bins);
// Range from the samples' min and max.
Histogram linear_histogram(const std::vector<double>& samples, int n_bins);
// Positive samples only; bins equally spaced in ln x between lo > 0 and hi.
Histogram log_histogram(const std::vector<double>& samples, double lo, double hi, int n_bins);
Histogram log_histogram(const std::vector<double>& samples, int n_bins);

} // namespace airgrain::analysis
