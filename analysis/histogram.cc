#include "analysis/histogram.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace airgrain::analysis {

namespace {
Histogram make(const std::vector<double>& samples, std::vector<double> edges, bool geometric) {
  Histogram h;
  const std::size_t nb = edges.size() - 1;
  h.edges = std::move(edges);
  h.counts.assign(nb, 0.0);
  h.density.assign(nb, 0.0);
  h.n_samples = samples.size();
  for (std::size_t b = 0; b < nb; ++b)
    h.centres.push_back(geometric ? std::sqrt(h.edges[b] * h.edges[b + 1])
                                  : 0.5 * (h.edges[b] + h.edges[b + 1]));
  for (double v : samples) {
    if (!(v >= h.edges.front() && v <= h.edges.back())) continue;
    std::size_t b =
        std::size_t(std::upper_bound(h.edges.begin(), h.edges.end(), v) - h.edges.begin());
    b = b == 0 ? 0 : std::min(b - 1, nb - 1);
    h.counts[b] += 1;
  }
  for (std::size_t b = 0; b < nb; ++b)
    h.density[b] = h.counts[b] /
                   (double(std::max<std::size_t>(1, h.n_samples)) * (h.edges[b + 1] - h.edges[b]));
  return h;
}
} // namespace

Histogram linear_histogram(const std::vector<double>& samples, double lo, double hi, int n_bins) {
  if (n_bins < 1 || !(hi > lo)) throw std::invalid_argument("histogram: needs hi > lo, bins ≥ 1");
  std::vector<double> e(n_bins + 1);
  for (int i = 0; i <= n_bins; ++i) e[i] = lo + (hi - lo) * double(i) / n_bins;
  return make(samples, e, false);
}

Histogram linear_histogram(const std::vector<double>& samples, int n_bins) {
  if (samples.empty()) throw std::invalid_argument("histogram: no samples");
  auto [mn, mx] = std::minmax_element(samples.begin(), samples.end());
  double lo = *mn, hi = *mx;
  if (!(hi > lo)) {
    lo -= 0.5;
    hi += 0.5;
  }
  return linear_histogram(samples, lo, hi, n_bins);
}

Histogram log_histogram(const std::vector<double>& samples, double lo, double hi, int n_bins) {
  if (n_bins < 1 || !(lo > 0) || !(hi > lo))
    throw std::invalid_argument("log histogram: needs 0 < lo < hi, bins ≥ 1");
  std::vector<double> e(n_bins + 1);
  for (int i = 0; i <= n_bins; ++i) e[i] = lo * std::pow(hi / lo, double(i) / n_bins);
  return make(samples, e, true);
}

Histogram log_histogram(const std::vector<double>& samples, int n_bins) {
  double lo = 0, hi = 0;
  for (double v : samples)
    if (v > 0) {
      lo = lo == 0 ? v : std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo > 0)) throw std::invalid_argument("log histogram: no positive samples");
  if (!(hi > lo)) hi = 2 * lo;
  return log_histogram(samples, lo, hi * (1 + 1e-12), n_bins);
}

} // namespace airgrain::analysis
