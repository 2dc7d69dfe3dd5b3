#pragma once
// Radix-2 Cooley–Tukey fast Fourier transform (iterative, bit-reversed order), and the two uses
// the analyses make of it: linear (zero-padded) correlation with a short kernel, and the
// autocorrelation of a series.
#include <complex>
#include <cstddef>
#include <vector>

namespace airgrain::analysis {

// Smallest power of two ≥ n.
std::size_t next_power_of_two(std::size_t n);

// In place; size must be a power of two. Forward: X_k = Σ x_n e^{−2πi kn/N}; the inverse
// includes the 1/N factor.
void fft(std::vector<std::complex<double>>& a, bool inverse);

// y_n = Σ_j x_{n+j} k_j for j = j_lo .. j_lo + kernel.size() − 1, with x = 0 outside [0, N).
std::vector<std::complex<double>>
correlate(const std::vector<double>& x, const std::vector<std::complex<double>>& kernel, long j_lo);

// Autocorrelation of the fluctuation δx = x − <x>: C_k = Σ_{n} δx_n δx_{n+k} / (N − k),
// k = 0 .. max_lag.
std::vector<double> autocorrelation(const std::vector<double>& x, std::size_t max_lag);

} // namespace airgrain::analysis
