#include "analysis/fft.h"

#include <cmath>
#include <stdexcept>

namespace airgrain::analysis {

std::size_t next_power_of_two(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

void fft(std::vector<std::complex<double>>& a, bool inverse) {
  const std::size_t n = a.size();
  if (n == 0 || (n & (n - 1)) != 0) throw std::invalid_argument("fft: size must be 2^k");
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  const double sign = inverse ? 1.0 : -1.0;
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = sign * 2 * M_PI / double(len);
    const std::complex<double> w_len(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1, 0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= w_len;
      }
    }
  }
  if (inverse)
    for (auto& v : a) v /= double(n);
}

std::vector<std::complex<double>> correlate(const std::vector<double>& x,
                                            const std::vector<std::complex<double>>& kernel,
                                            long j_lo) {
  const std::size_t n = x.size(), m = kernel.size();
  std::vector<std::complex<double>> out(n);
  if (n == 0 || m == 0) return out;
  // y_n = Σ_q x_{n + j_lo + q} k_q = (x ⋆ k)(n + j_lo): a convolution of x with the reversed
  // kernel r_p = k_{m−1−p}, read at index n + j_lo + m − 1.
  const std::size_t size = next_power_of_two(n + m);
  std::vector<std::complex<double>> a(size), b(size);
  for (std::size_t i = 0; i < n; ++i) a[i] = x[i];
  for (std::size_t p = 0; p < m; ++p) b[p] = kernel[m - 1 - p];
  fft(a, false);
  fft(b, false);
  for (std::size_t i = 0; i < size; ++i) a[i] *= b[i];
  fft(a, true);
  for (std::size_t i = 0; i < n; ++i) {
    const long idx = long(i) + j_lo + long(m) - 1;
    out[i] =
        (idx >= 0 && idx < long(size) && idx < long(n + m - 1)) ? a[idx] : std::complex<double>(0);
  }
  return out;
}

std::vector<double> autocorrelation(const std::vector<double>& x, std::size_t max_lag) {
  const std::size_t n = x.size();
  if (n < 2) throw std::invalid_argument("autocorrelation: needs at least two samples");
  if (max_lag >= n) max_lag = n - 1;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= double(n);
  const std::size_t size = next_power_of_two(2 * n);
  std::vector<std::complex<double>> a(size);
  for (std::size_t i = 0; i < n; ++i) a[i] = x[i] - mean;
  fft(a, false);
  for (auto& v : a) v = std::norm(v);
  fft(a, true);
  std::vector<double> c(max_lag + 1);
  for (std::size_t k = 0; k <= max_lag; ++k) c[k] = a[k].real() / double(n - k);
  return c;
}

} // namespace airgrain::analysis
