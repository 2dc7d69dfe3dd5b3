#pragma once
// Single-grain velocity distributions at a sampling port (paper Sec. IV A 1, Fig. 7 d–e): the
// fluctuation C = V − u of each grain (u the mean over the port), per component its moments,
// a Gaussian fit and a Student-t fit by maximum likelihood, and the anisotropy of the spreads.
//
//   Gaussian:  p(c) = exp(−(c − μ)²/2s²)/(s√(2π)); MLE μ = mean, s² = <(c − μ)²>,
//              σ_μ = s/√n, σ_s = s/√(2n).
//   Student t: p(c) = Γ((ν+1)/2) / (Γ(ν/2) √(νπ) s) [1 + ((c − μ)/s)²/ν]^{−(ν+1)/2};
//              (μ, s) by the EM iteration of Liu & Rubin (Statistica Sinica 5, 19, 1995) at each
//              ν, ν by maximizing the profile likelihood; errors from the inverse of the observed
//              information (numerical Hessian of ln L in μ, s, ν).
//   Kurtosis:  β₂ = m₄/m₂² (3 for a Gaussian; 3 + 6/(ν − 4) for Student t with ν > 4).
//   Anisotropy: s_z / √((s_x² + s_y²)/2) (1 when isotropic), z the vibration axis.
#include <array>
#include <cstddef>
#include <vector>

#include "core/vec3.h"

namespace airgrain::analysis {

struct GaussianFit {
  double mean = 0, std = 0, mean_error = 0, std_error = 0, log_likelihood = 0;
};

struct StudentTFit {
  double location = 0, scale = 0, nu = 0;
  double location_error = 0, scale_error = 0, nu_error = 0;
  double log_likelihood = 0;
};

struct ComponentStatistics {
  std::size_t n = 0;
  double mean = 0, std = 0, skewness = 0, kurtosis = 0;
  GaussianFit gaussian;
  StudentTFit student_t;
};

double gaussian_pdf(double c, const GaussianFit& f);
double student_t_pdf(double c, const StudentTFit& f);

GaussianFit fit_gaussian(const std::vector<double>& samples);
// ν is searched in [0.5, 1000]; at least 10 samples.
StudentTFit fit_student_t(const std::vector<double>& samples);
ComponentStatistics component_statistics(const std::vector<double>& samples);

struct VelocityDistribution {
  Vec3 mean_velocity; // u, m/s
  std::array<ComponentStatistics, 3> component;
  std::array<std::vector<double>, 3> fluctuations; // C_x, C_y, C_z, m/s
  double anisotropy = 0;
};

// Velocities of the grains in the port (possibly pooled over snapshots after removing each
// snapshot's own mean: pass already-centred values with `subtract_mean` false).
VelocityDistribution velocity_distribution(const std::vector<Vec3>& velocities,
                                           bool subtract_mean = true);

} // namespace airgrain::analysis
