#pragma once
// The Schulz distribution of chain sizes, paper Eq. (5):
//
//   f(R) = ((z + 1)/R̄)^{z+1} R^z e^{−(z+1)R/R̄} / z!,
//
// a gamma distribution of shape k = z + 1 and scale θ = R̄/(z + 1) with mean R̄. (The paper prints
// f without the factor (z + 1)/R̄ that normalizes it; with the factor ∫ f dR = 1.)
//
// Maximum likelihood (e.g. Johnson, Kotz & Balakrishnan, Continuous Univariate Distributions,
// vol. 1, §17.7): R̄ = sample mean, and k solves ln k − ψ(k) = ln R̄ − <ln R>. In the (k, R̄)
// parametrization the Fisher information is diagonal, I_kk = n (ψ'(k) − 1/k), I_R̄R̄ = n k / R̄²,
// which gives the standard errors σ_z = [n (ψ'(k) − 1/k)]^{−1/2} and σ_R̄ = R̄ / √(n k).
//
// Mass–size relation, paper Eq. (6): m(R) = m̄ R^D / ∫ f(R) R^D dR, with
// ∫ f R^D dR = θ^D Γ(k + D)/Γ(k) for the Schulz f.
#include <cstddef>
#include <vector>

namespace airgrain::analysis {

struct SchulzFit {
  double z = 0;
  double mean_size = 0; // R̄
  double z_error = 0;
  double mean_size_error = 0;
  std::size_t n = 0;
  double log_likelihood = 0;
};

double schulz_pdf(double R, double z, double mean_size);

// Samples must be positive, at least two, not all equal; throws std::invalid_argument otherwise.
SchulzFit fit_schulz(const std::vector<double>& sizes);

// ∫ f(R) R^D dR.
double schulz_moment(double D, double z, double mean_size);

// Eq. (6).
double chain_mass(double R, double mean_mass, double D, double z, double mean_size);

} // namespace airgrain::analysis
