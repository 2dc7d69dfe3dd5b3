#include "analysis/velocity_distribution.h"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace airgrain::analysis {

double gaussian_pdf(double c, const GaussianFit& f) {
  const double u = (c - f.mean) / f.std;
  return std::exp(-0.5 * u * u) / (f.std * std::sqrt(2 * M_PI));
}

namespace {
double t_log_pdf(double c, double mu, double s, double nu) {
  const double u = (c - mu) / s;
  return std::lgamma(0.5 * (nu + 1)) - std::lgamma(0.5 * nu) - 0.5 * std::log(nu * M_PI) -
         std::log(s) - 0.5 * (nu + 1) * std::log1p(u * u / nu);
}

double t_log_likelihood(const std::vector<double>& x, double mu, double s, double nu) {
  double ll = 0;
  for (double c : x) ll += t_log_pdf(c, mu, s, nu);
  return ll;
}

// EM for (μ, s) at fixed ν (Liu & Rubin 1995): weights w = (ν + 1)/(ν + u²).
void t_em(const std::vector<double>& x, double nu, double& mu, double& s) {
  for (int it = 0; it < 500; ++it) {
    double sw = 0, swx = 0;
    for (double c : x) {
      const double u = (c - mu) / s;
      const double w = (nu + 1) / (nu + u * u);
      sw += w;
      swx += w * c;
    }
    const double mu_new = swx / sw;
    double ss = 0;
    for (double c : x) {
      const double u = (c - mu_new) / s;
      const double w = (nu + 1) / (nu + u * u);
      ss += w * (c - mu_new) * (c - mu_new);
    }
    const double s_new = std::sqrt(ss / double(x.size()));
    const bool done = std::abs(mu_new - mu) < 1e-10 * s && std::abs(s_new - s) < 1e-10 * s;
    mu = mu_new;
    s = s_new;
    if (done) break;
  }
}
} // namespace

double student_t_pdf(double c, const StudentTFit& f) {
  return std::exp(t_log_pdf(c, f.location, f.scale, f.nu));
}

GaussianFit fit_gaussian(const std::vector<double>& x) {
  if (x.size() < 2) throw std::invalid_argument("fit_gaussian: needs at least two samples");
  const double n = double(x.size());
  GaussianFit f;
  for (double c : x) f.mean += c;
  f.mean /= n;
  double ss = 0;
  for (double c : x) ss += (c - f.mean) * (c - f.mean);
  f.std = std::sqrt(ss / n);
  if (!(f.std > 0)) throw std::invalid_argument("fit_gaussian: all samples equal");
  f.mean_error = f.std / std::sqrt(n);
  f.std_error = f.std / std::sqrt(2 * n);
  f.log_likelihood = -0.5 * n * (std::log(2 * M_PI * f.std * f.std) + 1);
  return f;
}

StudentTFit fit_student_t(const std::vector<double>& x) {
  if (x.size() < 10) throw std::invalid_argument("fit_student_t: needs at least ten samples");
  const GaussianFit g = fit_gaussian(x);
  // Profile likelihood in ln ν by golden-section search on [ln 0.5, ln 1000].
  auto profile = [&](double log_nu, double& mu, double& s) {
    mu = g.mean;
    s = g.std;
    t_em(x, std::exp(log_nu), mu, s);
    return t_log_likelihood(x, mu, s, std::exp(log_nu));
  };
  double a = std::log(0.5), b = std::log(1000.0);
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  double mu, s;
  double c1 = b - r * (b - a), c2 = a + r * (b - a);
  double f1 = profile(c1, mu, s), f2 = profile(c2, mu, s);
  while (b - a > 1e-6) {
    if (f1 > f2) {
      b = c2;
      c2 = c1;
      f2 = f1;
      c1 = b - r * (b - a);
      f1 = profile(c1, mu, s);
    } else {
      a = c1;
      c1 = c2;
      f1 = f2;
      c2 = a + r * (b - a);
      f2 = profile(c2, mu, s);
    }
  }
  StudentTFit f;
  f.nu = std::exp(0.5 * (a + b));
  f.log_likelihood = profile(std::log(f.nu), mu, s);
  f.location = mu;
  f.scale = s;
  // Observed information: −∂² ln L by central differences in (μ, s, ν).
  const double p0[3] = {mu, s, f.nu};
  const double h[3] = {1e-3 * s, 1e-3 * s, 1e-3 * f.nu};
  auto ll = [&](const double* p) { return t_log_likelihood(x, p[0], p[1], p[2]); };
  Eigen::Matrix3d H;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double pp[3], pm[3], mp[3], mm[3];
      for (int k = 0; k < 3; ++k) pp[k] = pm[k] = mp[k] = mm[k] = p0[k];
      pp[i] += h[i];
      pp[j] += h[j];
      pm[i] += h[i];
      pm[j] -= h[j];
      mp[i] -= h[i];
      mp[j] += h[j];
      mm[i] -= h[i];
      mm[j] -= h[j];
      H(i, j) = (ll(pp) - ll(pm) - ll(mp) + ll(mm)) / (4 * h[i] * h[j]);
    }
  const Eigen::Matrix3d cov = (-H).inverse();
  f.location_error = std::sqrt(std::max(0.0, cov(0, 0)));
  f.scale_error = std::sqrt(std::max(0.0, cov(1, 1)));
  f.nu_error = std::sqrt(std::max(0.0, cov(2, 2)));
  return f;
}

ComponentStatistics component_statistics(const std::vector<double>& x) {
  ComponentStatistics c;
  c.n = x.size();
  c.gaussian = fit_gaussian(x);
  c.mean = c.gaussian.mean;
  c.std = c.gaussian.std;
  double m3 = 0, m4 = 0;
  for (double v : x) {
    const double d = v - c.mean;
    m3 += d * d * d;
    m4 += d * d * d * d;
  }
  const double n = double(x.size()), m2 = c.std * c.std;
  c.skewness = m3 / n / std::pow(m2, 1.5);
  c.kurtosis = m4 / n / (m2 * m2);
  if (x.size() >= 10) c.student_t = fit_student_t(x);
  return c;
}

VelocityDistribution velocity_distribution(const std::vector<Vec3>& v, bool subtract_mean) {
  if (v.size() < 2) throw std::invalid_argument("velocity_distribution: needs at least two grains");
  VelocityDistribution d;
  if (subtract_mean) {
    for (const Vec3& w : v) d.mean_velocity += w;
    d.mean_velocity = d.mean_velocity / double(v.size());
  }
  for (int k = 0; k < 3; ++k) {
    d.fluctuations[k].reserve(v.size());
    for (const Vec3& w : v) d.fluctuations[k].push_back(w[k] - d.mean_velocity[k]);
    d.component[k] = component_statistics(d.fluctuations[k]);
  }
  const double sxy = std::sqrt(
      0.5 * (d.component[0].std * d.component[0].std + d.component[1].std * d.component[1].std));
  d.anisotropy = d.component[2].std / sxy;
  return d;
}

} // namespace airgrain::analysis
