#include "analysis/schulz_fit.h"

#include <cmath>
#include <stdexcept>

#include "analysis/special_functions.h"

namespace airgrain::analysis {

double schulz_pdf(double R, double z, double mean_size) {
  if (R <= 0) return 0;
  const double k = z + 1, theta = mean_size / k;
  return std::exp((k - 1) * std::log(R / theta) - R / theta - std::lgamma(k)) / theta;
}

SchulzFit fit_schulz(const std::vector<double>& sizes) {
  if (sizes.size() < 2) throw std::invalid_argument("fit_schulz: needs at least two sizes");
  double mean = 0, mean_log = 0;
  for (double r : sizes) {
    if (!(r > 0)) throw std::invalid_argument("fit_schulz: sizes must be positive");
    mean += r;
    mean_log += std::log(r);
  }
  const double n = double(sizes.size());
  mean /= n;
  mean_log /= n;
  const double s = std::log(mean) - mean_log; // ≥ 0 by Jensen, 0 only if all equal
  if (!(s > 1e-12)) throw std::invalid_argument("fit_schulz: all sizes are equal");
  // Newton on g(k) = ln k − ψ(k) − s (decreasing, convex), from Minka's closed-form start.
  double k = (3 - s + std::sqrt((s - 3) * (s - 3) + 24 * s)) / (12 * s);
  for (int it = 0; it < 100; ++it) {
    const double g = std::log(k) - digamma(k) - s;
    const double dg = 1 / k - trigamma(k);
    double next = k - g / dg;
    if (next <= 0) next = 0.5 * k;
    const bool done = std::abs(next - k) < 1e-12 * k;
    k = next;
    if (done) break;
  }
  SchulzFit f;
  f.n = sizes.size();
  f.z = k - 1;
  f.mean_size = mean;
  f.z_error = 1 / std::sqrt(n * (trigamma(k) - 1 / k));
  f.mean_size_error = mean / std::sqrt(n * k);
  const double theta = mean / k;
  f.log_likelihood = n * ((k - 1) * mean_log - mean / theta - std::lgamma(k) - k * std::log(theta));
  return f;
}

double schulz_moment(double D, double z, double mean_size) {
  const double k = z + 1, theta = mean_size / k;
  return std::pow(theta, D) * std::exp(std::lgamma(k + D) - std::lgamma(k));
}

double chain_mass(double R, double mean_mass, double D, double z, double mean_size) {
  return mean_mass * std::pow(R, D) / schulz_moment(D, z, mean_size);
}

} // namespace airgrain::analysis
