// Maximum-likelihood fits recover known parameters from samples within their statistical errors:
// Schulz (Eq. 5), power law (waiting times), Gaussian and Student t (velocity distributions).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "analysis/power_law.h"
#include "analysis/schulz_fit.h"
#include "analysis/special_functions.h"
#include "analysis/velocity_distribution.h"

using namespace airgrain;
using namespace airgrain::analysis;

TEST(SpecialFunctions, DigammaTrigamma) {
  // ψ(1) = −γ, ψ(1/2) = −γ − 2 ln 2, ψ'(1) = π²/6, ψ'(1/2) = π²/2 (A&S 6.3.2, 6.3.3, 6.4.2, 6.4.4);
  // the asymptotic series to x ≥ 8 is accurate to ~1e-13.
  const double gamma = 0.57721566490153286;
  EXPECT_NEAR(digamma(1), -gamma, 1e-12);
  EXPECT_NEAR(digamma(0.5), -gamma - 2 * std::log(2.0), 1e-12);
  EXPECT_NEAR(trigamma(1), M_PI * M_PI / 6, 1e-12);
  EXPECT_NEAR(trigamma(0.5), M_PI * M_PI / 2, 1e-12);
  EXPECT_NEAR(digamma(20.3) - digamma(19.3), 1 / 19.3, 1e-13);
}

TEST(Schulz, PdfIsNormalizedAndEq6GivesTheMeanMass) {
  const double z = 2.5, mean = 7.0, D = 1.7, mbar = 3.0;
  double norm = 0, mass = 0;
  const double h = 1e-3;
  for (double R = 0.5 * h; R < 200; R += h) {
    norm += schulz_pdf(R, z, mean) * h;
    mass += schulz_pdf(R, z, mean) * chain_mass(R, mbar, D, z, mean) * h;
  }
  // Midpoint rule with h = 1e-3 on a smooth integrand: error ≪ 1e-6.
  EXPECT_NEAR(norm, 1.0, 1e-6);
  EXPECT_NEAR(mass, mbar, 1e-5); // m̄ = ∫ f(R) m(R) dR, the definition under Eq. (6)
}

TEST(Schulz, MaximumLikelihoodRecoversZAndMeanWithCalibratedErrors) {
  const double z = 3.0, mean = 8.0;
  std::mt19937_64 rng(2011);
  std::gamma_distribution<double> gamma(z + 1, mean / (z + 1));
  int within_one_sigma_z = 0, within_one_sigma_mean = 0;
  const int replicas = 200, n = 2000;
  SchulzFit last;
  for (int k = 0; k < replicas; ++k) {
    std::vector<double> x(n);
    for (double& v : x) v = gamma(rng);
    last = fit_schulz(x);
    within_one_sigma_z += std::abs(last.z - z) < last.z_error;
    within_one_sigma_mean += std::abs(last.mean_size - mean) < last.mean_size_error;
  }
  std::cout << "Schulz: z = " << last.z << " ± " << last.z_error << ", R = " << last.mean_size
            << " ± " << last.mean_size_error << "; 1σ coverage z " << within_one_sigma_z
            << "/200, R " << within_one_sigma_mean << "/200\n";
  // One replica within 4σ; over 200 replicas the 1σ coverage is 68.3 % ± 3.3 % (binomial), so
  // [0.58, 0.78] (3σ) checks that the quoted errors are the real scatter.
  EXPECT_NEAR(last.z, z, 4 * last.z_error);
  EXPECT_NEAR(last.mean_size, mean, 4 * last.mean_size_error);
  EXPECT_LT(last.z_error, 0.2);
  EXPECT_GT(within_one_sigma_z, 0.58 * replicas);
  EXPECT_LT(within_one_sigma_z, 0.78 * replicas);
  EXPECT_GT(within_one_sigma_mean, 0.58 * replicas);
  EXPECT_LT(within_one_sigma_mean, 0.78 * replicas);
  EXPECT_THROW(fit_schulz({2, 2, 2}), std::invalid_argument);
  EXPECT_THROW(fit_schulz({1, -1}), std::invalid_argument);
}

TEST(PowerLaw, ParetoSamplesGiveAlpha) {
  const double alpha = 2.2, x_min = 1e-3; // the paper's waiting-time exponent
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> x(5000);
  for (double& v : x) v = x_min * std::pow(1 - u(rng), -1 / (alpha - 1));
  const PowerLawFit f = fit_power_law(x, x_min);
  std::cout << "power law: alpha = " << f.alpha << " ± " << f.alpha_error << "\n";
  // 4σ with σ = (α − 1)/√n ≈ 0.017.
  EXPECT_NEAR(f.alpha, alpha, 4 * f.alpha_error);
  EXPECT_NEAR(f.alpha_error, (alpha - 1) / std::sqrt(5000.0), 0.002);
  EXPECT_LT(f.ks_distance, 0.03); // KS at 5000 samples: 1.36/√n = 0.019 at 95 %
}

TEST(PowerLaw, KolmogorovSmirnovScanFindsTheTail) {
  // Body uniform on [0.05, 1), tail Pareto (α = 2.2) above x_min = 1 holding half the samples.
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> x;
  for (int i = 0; i < 3000; ++i) x.push_back(0.05 + 0.95 * u(rng));
  for (int i = 0; i < 3000; ++i) x.push_back(std::pow(1 - u(rng), -1 / 1.2));
  const PowerLawFit f = fit_power_law_scan(x, 50);
  std::cout << "power law scan: x_min = " << f.x_min << ", alpha = " << f.alpha << " ± "
            << f.alpha_error << " (" << f.n_tail << " in tail)\n";
  // The scan may start the tail a little above 1 (fewer samples, same law): x_min in [0.9, 2],
  // α within 4σ of the tail it chose.
  EXPECT_GT(f.x_min, 0.9);
  EXPECT_LT(f.x_min, 2.0);
  EXPECT_NEAR(f.alpha, 2.2, 4 * f.alpha_error);
}

TEST(VelocityDistribution, GaussianSamples) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 0.2);
  std::vector<Vec3> v(20000);
  for (Vec3& w : v) w = Vec3(0.3 + g(rng), g(rng), 2 * g(rng)); // σ_z = 2 σ_x = 2 σ_y
  const VelocityDistribution d = velocity_distribution(v);
  const double n = double(v.size());
  std::cout << "Gaussian: kurtosis " << d.component[0].kurtosis << ", t nu "
            << d.component[0].student_t.nu << ", anisotropy " << d.anisotropy << "\n";
  EXPECT_NEAR(d.mean_velocity.x, 0.3, 4 * 0.2 / std::sqrt(n));
  // β₂ = 3 with standard error √(24/n) = 0.035.
  EXPECT_NEAR(d.component[0].kurtosis, 3.0, 4 * std::sqrt(24 / n));
  EXPECT_NEAR(d.component[0].std, 0.2, 4 * d.component[0].gaussian.std_error);
  // Anisotropy 2: σ_z/σ_xy has relative error ≈ √(1/2n + 1/4n) ≈ 0.006.
  EXPECT_NEAR(d.anisotropy, 2.0, 4 * 2 * std::sqrt(0.75 / n));
  // Gaussian data drive ν of the t fit high (ν → ∞ is the Gaussian).
  EXPECT_GT(d.component[0].student_t.nu, 30);
}

TEST(VelocityDistribution, StudentTSamples) {
  const double nu = 4.0, scale = 0.1;
  std::mt19937_64 rng(12);
  std::student_t_distribution<double> t(nu);
  std::vector<double> x(20000);
  for (double& v : x) v = 0.05 + scale * t(rng);
  const StudentTFit f = fit_student_t(x);
  std::cout << "Student t: nu = " << f.nu << " ± " << f.nu_error << ", s = " << f.scale << " ± "
            << f.scale_error << "\n";
  EXPECT_NEAR(f.nu, nu, 4 * f.nu_error);
  EXPECT_NEAR(f.scale, scale, 4 * f.scale_error);
  EXPECT_NEAR(f.location, 0.05, 4 * f.location_error);
  EXPECT_LT(f.nu_error, 0.5);
  // The t fit beats the Gaussian by far on heavy-tailed data.
  EXPECT_GT(f.log_likelihood, fit_gaussian(x).log_likelihood + 100);
}
