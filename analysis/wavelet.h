#pragma once
// Continuous wavelet transform (CWT) of a uniformly sampled time series, with the paper's
// wavelet, Daubechies' symlet 7 (Sec. IV B, Fig. 9b; Daubechies, Ten Lectures on Wavelets, 1992,
// §6.4 and §8.1), and the Morlet wavelet (Torrence & Compo, Bull. Am. Meteor. Soc. 79, 61, 1998).
//
//   W(a, b) = (1/√a) ∫ x(t) ψ*((t − b)/a) dt  ≈  (Δt/√a) Σ_n x_n ψ*((t_n − b)/a),
//
// evaluated at every sample time b = t_n, with x = 0 outside the record. The symlet, supported
// on [0, 13], is used centred, ψ(u + 6.5), so that W(a, b) describes the signal around t = b as
// the Morlet coefficients do.
//
// The symlet filter is computed here, not tabulated: the Daubechies polynomial
// P(y) = Σ_{k<N} C(N−1+k, k) y^k with y = sin²(ω/2) gives |Q(e^{iω})|², each root y_r gives a
// pair of roots z, 1/z of Q through z + 1/z = 2 − 4 y_r, and
//   H(z) = √2 ((1 + z⁻¹)/2)^N Q(z)/Q(1),   h_k = coefficients of z^{−k},
// with, of all the 2^g choices of one root from each pair (conjugates kept together), the one
// whose phase is closest to linear (least asymmetric). The wavelet follows from the two-scale
// relations φ(t) = √2 Σ h_k φ(2t − k), ψ(t) = √2 Σ g_k φ(2t − k), g_k = (−1)^k h_{L−1−k},
// evaluated on a dyadic grid by the cascade (eigenvector + refinement) algorithm.
#include <complex>
#include <string>
#include <vector>

namespace airgrain::analysis {

// Low-pass (scaling) filter of length 2N, normalized Σ h = √2, Σ h² = 1, with N vanishing
// moments. symlet: least asymmetric root choice; otherwise the extremal-phase (Daubechies dbN)
// choice of all roots inside the unit circle.
std::vector<double> daubechies_scaling_filter(int vanishing_moments, bool symlet);

// A real function sampled on a uniform grid t_0 + k dt, evaluated by linear interpolation, zero
// outside its support.
struct SampledFunction {
  double t0 = 0, dt = 1;
  std::vector<double> values;
  double support_begin() const { return t0; }
  double support_end() const { return t0 + dt * double(values.size() - 1); }
  double operator()(double t) const;
};

// φ and ψ of an orthogonal filter bank h on [0, L − 1] at spacing 2^−levels.
struct ScalingAndWavelet {
  SampledFunction phi, psi;
};
ScalingAndWavelet orthogonal_wavelet(const std::vector<double>& h, int levels);

enum class MotherWavelet { symlet7, morlet };
MotherWavelet parse_mother_wavelet(const std::string& name); // "sym7" | "morlet"; throws
std::string to_string(MotherWavelet w);

// The Morlet wavelet ψ(t) = π^{−1/4} e^{iω₀t} e^{−t²/2} with ω₀ = 6 (Torrence & Compo Eq. 1).
constexpr double morlet_omega0 = 6.0;
std::complex<double> morlet(double t);

struct Scalogram {
  MotherWavelet wavelet = MotherWavelet::symlet7;
  double dt = 1;                                               // s
  std::vector<double> scales;                                  // a, s
  std::vector<std::vector<std::complex<double>>> coefficients; // [scale][sample]
  // Equivalent Fourier period of a scale: 1.033 a for Morlet with ω₀ = 6 (T&C Table 1); for sym7
  // a / f_c with f_c the centre frequency of ψ (the peak of |ψ̂|).
  std::vector<double> fourier_periods;
};

// Scales given in seconds; each must be ≥ dt/2 (finer scales are not resolved by the samples).
Scalogram continuous_wavelet_transform(const std::vector<double>& x, double dt,
                                       const std::vector<double>& scales, MotherWavelet w);

// Geometric sequence of n scales from a_min to a_max.
std::vector<double> geometric_scales(double a_min, double a_max, int n);

// Scale-averaged wavelet power over the scales in [a_lo, a_hi] (Torrence & Compo Eq. 24 up to a
// constant): E(b) = Σ_j |W(a_j, b)|² / a_j. Used as the filtered series whose bursts are counted.
std::vector<double> scale_averaged_power(const Scalogram& s, double a_lo, double a_hi);

} // namespace airgrain::analysis
