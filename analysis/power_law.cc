#include "analysis/power_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace airgrain::analysis {

namespace {
// Fit on the sorted tail s[first..] (all ≥ x_min).
PowerLawFit fit_sorted_tail(const std::vector<double>& s, std::size_t first, double x_min) {
  const std::size_t n = s.size() - first;
  if (n < 2 || !(x_min > 0))
    throw std::invalid_argument("fit_power_law: needs x_min > 0 and at least two samples above it");
  double sum_log = 0;
  for (std::size_t i = first; i < s.size(); ++i) sum_log += std::log(s[i] / x_min);
  if (!(sum_log > 0)) throw std::invalid_argument("fit_power_law: all tail samples equal x_min");
  PowerLawFit f;
  f.n_tail = n;
  f.n_total = s.size();
  f.x_min = x_min;
  f.x_max = s.back();
  f.alpha = 1 + double(n) / sum_log;
  f.alpha_error = (f.alpha - 1) / std::sqrt(double(n));
  // KS: P(x) = 1 − (x/x_min)^{1−α}; the empirical CDF jumps at each sorted sample.
  double d = 0;
  for (std::size_t i = first; i < s.size(); ++i) {
    const double model = 1 - std::pow(s[i] / x_min, 1 - f.alpha);
    const double lo = double(i - first) / double(n), hi = double(i - first + 1) / double(n);
    d = std::max({d, std::abs(model - lo), std::abs(model - hi)});
  }
  f.ks_distance = d;
  return f;
}
} // namespace

PowerLawFit fit_power_law(const std::vector<double>& samples, double x_min) {
  std::vector<double> s(samples);
  std::sort(s.begin(), s.end());
  const std::size_t first = std::size_t(std::lower_bound(s.begin(), s.end(), x_min) - s.begin());
  PowerLawFit f = fit_sorted_tail(s, first, x_min);
  f.n_total = samples.size();
  return f;
}

PowerLawFit fit_power_law_scan(const std::vector<double>& samples, std::size_t min_tail) {
  std::vector<double> s;
  for (double v : samples)
    if (v > 0) s.push_back(v);
  std::sort(s.begin(), s.end());
  if (min_tail < 2) min_tail = 2;
  if (s.size() < min_tail)
    throw std::invalid_argument("fit_power_law_scan: fewer positive samples than min_tail");
  PowerLawFit best;
  bool found = false;
  for (std::size_t i = 0; i + min_tail <= s.size(); ++i) {
    if (i > 0 && s[i] == s[i - 1]) continue;
    if (s[i] == s.back()) break;
    const PowerLawFit f = fit_sorted_tail(s, i, s[i]);
    if (!found || f.ks_distance < best.ks_distance) {
      best = f;
      found = true;
    }
  }
  if (!found) throw std::invalid_argument("fit_power_law_scan: no usable tail");
  best.n_total = samples.size();
  return best;
}

} // namespace airgrain::analysis
