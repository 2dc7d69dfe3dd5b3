#include "analysis/green_kubo.h"

#include <cmath>
#include <stdexcept>

#include "analysis/fft.h"

namespace airgrain::analysis {

namespace {
double trapezoid(const std::vector<double>& c, std::size_t n_lag, double dt) {
  double s = 0.5 * c[0];
  for (std::size_t k = 1; k < n_lag; ++k) s += c[k];
  s += 0.5 * c[n_lag];
  return s * dt;
}
} // namespace

GreenKubo green_kubo(const std::vector<double>& stress, double dt, double cutoff_time,
                     double volume, double temperature, int n_blocks) {
  if (!(dt > 0)) throw std::invalid_argument("green_kubo: dt must be > 0");
  if (stress.size() < 16) throw std::invalid_argument("green_kubo: series too short");
  if (n_blocks < 2) n_blocks = 2;
  GreenKubo g;
  g.dt = dt;
  std::vector<double> c = autocorrelation(stress, stress.size() / 2);
  std::size_t n_lag;
  if (cutoff_time > 0) {
    n_lag = std::size_t(std::llround(cutoff_time / dt));
  } else {
    n_lag = 1;
    while (n_lag + 1 < c.size() && c[n_lag] > 0) ++n_lag;
  }
  if (n_lag < 1 || n_lag + 1 > c.size() || 4 * n_blocks * n_lag > stress.size())
    throw std::invalid_argument("green_kubo: cutoff too long for the series (needs ≥ " +
                                std::to_string(4 * n_blocks) + " cutoff lengths)");
  g.cutoff_time = double(n_lag) * dt;
  c.resize(n_lag + 1);
  g.autocorrelation = c;
  g.integral = trapezoid(c, n_lag, dt);
  const std::size_t block = stress.size() / std::size_t(n_blocks);
  double sum = 0, sum2 = 0;
  for (int b = 0; b < n_blocks; ++b) {
    const std::vector<double> part(stress.begin() + long(b * block),
                                   stress.begin() + long((b + 1) * block));
    const double v = trapezoid(autocorrelation(part, n_lag), n_lag, dt);
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n_blocks;
  const double var = std::max(0.0, (sum2 / n_blocks - mean * mean) * n_blocks / (n_blocks - 1));
  g.integral_error = std::sqrt(var / n_blocks);
  if (volume > 0 && temperature > 0) {
    g.viscosity = volume / temperature * g.integral;
    g.viscosity_error = volume / temperature * g.integral_error;
  }
  return g;
}

} // namespace airgrain::analysis
