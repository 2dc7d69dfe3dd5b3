#include "analysis/wavelet.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/fft.h"

namespace airgrain::analysis {

namespace {

using cd = std::complex<double>;

// Coefficients (in powers of z^{-1}) of Π_r (1 − z_r z^{-1}).
std::vector<cd> polynomial_from_roots(const std::vector<cd>& roots) {
  std::vector<cd> p{1.0};
  for (const cd& r : roots) {
    std::vector<cd> q(p.size() + 1, 0.0);
    for (std::size_t k = 0; k < p.size(); ++k) {
      q[k] += p[k];
      q[k + 1] -= r * p[k];
    }
    p = q;
  }
  return p;
}

double binomial(int n, int k) {
  double c = 1;
  for (int i = 1; i <= k; ++i) c = c * double(n - k + i) / double(i);
  return c;
}

// Root of the pair z, 1/z with |z| ≤ 1, from z + 1/z = 2 − 4y.
cd inner_root(cd y) {
  const cd c = 1.0 - 2.0 * y;
  const cd s = std::sqrt(c * c - 1.0);
  const cd z1 = c + s, z2 = c - s;
  return std::abs(z1) <= std::abs(z2) ? z1 : z2;
}

// Filter h of the choice of roots, normalized Σ h = √2.
std::vector<double> filter_from_roots(int n_moments, const std::vector<cd>& q_roots) {
  std::vector<cd> roots(q_roots);
  for (int k = 0; k < n_moments; ++k) roots.push_back(-1.0); // (1 + z^{-1})^N
  const std::vector<cd> p = polynomial_from_roots(roots);
  std::vector<double> h(p.size());
  double sum = 0;
  for (std::size_t k = 0; k < p.size(); ++k) sum += (h[k] = p[k].real());
  for (double& v : h) v *= std::sqrt(2.0) / sum;
  return h;
}

// Least asymmetry measure: Σ (φ(ω) − b ω)² over ω in (0, π], with φ the unwrapped phase of
// Q(e^{iω}) = Π_r (1 − z_r e^{−iω}) and b ω the best straight line through the origin. The phase
// of H differs from it by the exact linear term −Nω/2 of ((1 + e^{−iω})/2)^N, and Q, unlike H, has
// no zero at ω = π, so this is the well-conditioned form of "phase closest to linear". With this
// measure the choice reproduces the tabulated symlets sym4..sym9.
double phase_nonlinearity(const std::vector<cd>& q_roots) {
  const std::vector<cd> q = polynomial_from_roots(q_roots);
  const int m = 512;
  double previous = 0, offset = 0, sww = 0, swp = 0;
  std::vector<double> w(m), phase(m);
  for (int i = 0; i < m; ++i) {
    w[i] = M_PI * double(i + 1) / m;
    cd Q = 0;
    for (std::size_t k = 0; k < q.size(); ++k) Q += q[k] * std::exp(cd(0, -double(k) * w[i]));
    const double p = std::arg(Q);
    if (i > 0) {
      while (p + offset - previous > M_PI) offset -= 2 * M_PI;
      while (p + offset - previous < -M_PI) offset += 2 * M_PI;
    }
    phase[i] = previous = p + offset;
    sww += w[i] * w[i];
    swp += w[i] * phase[i];
  }
  const double b = swp / sww;
  double r2 = 0;
  for (int i = 0; i < m; ++i) r2 += (phase[i] - b * w[i]) * (phase[i] - b * w[i]);
  return r2;
}

} // namespace

std::vector<double> daubechies_scaling_filter(int n, bool symlet) {
  if (n < 1 || n > 20) throw std::invalid_argument("daubechies_scaling_filter: N in 1..20");
  if (n == 1) return {1 / std::sqrt(2.0), 1 / std::sqrt(2.0)};
  // Roots of P(y) = Σ_{k<N} C(N−1+k, k) y^k from its companion matrix.
  const int deg = n - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(deg, deg);
  const double lead = binomial(2 * n - 2, n - 1);
  for (int i = 0; i < deg; ++i)
    companion(0, i) = -binomial(n - 1 + deg - 1 - i, deg - 1 - i) / lead;
  for (int i = 1; i < deg; ++i) companion(i, i - 1) = 1;
  const Eigen::VectorXcd y = Eigen::EigenSolver<Eigen::MatrixXd>(companion).eigenvalues();
  // Groups: a real root, or a conjugate pair (the member with positive imaginary part).
  std::vector<cd> groups;
  std::vector<bool> is_pair;
  for (int i = 0; i < deg; ++i) {
    if (std::abs(y[i].imag()) < 1e-10 * std::max(1.0, std::abs(y[i]))) {
      groups.push_back(cd(y[i].real(), 0));
      is_pair.push_back(false);
    } else if (y[i].imag() > 0) {
      groups.push_back(y[i]);
      is_pair.push_back(true);
    }
  }
  auto roots_of_choice = [&](unsigned mask) {
    std::vector<cd> r;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      cd z = inner_root(groups[g]);
      if (mask & (1u << g)) z = 1.0 / z;
      r.push_back(z);
      if (is_pair[g]) r.push_back(std::conj(z));
    }
    return r;
  };
  if (!symlet) return filter_from_roots(n, roots_of_choice(0));
  std::vector<double> best;
  double best_score = 1e300;
  // The mirror image of every choice (all roots inverted) is the time-reversed filter with the
  // same asymmetry; the highest group is held inside, which picks one member of each mirror pair.
  const unsigned n_choices = 1u << (groups.size() - 1);
  for (unsigned mask = 0; mask < n_choices; ++mask) {
    const std::vector<cd> roots = roots_of_choice(mask);
    const double score = phase_nonlinearity(roots);
    std::vector<double> h = filter_from_roots(n, roots);
    if (score < best_score - 1e-12) {
      best_score = score;
      best = h;
    }
  }
  // Of the mirror pair, the orientation whose energy centroid Σ k h_k² lies before the midpoint
  // (L−1)/2; for sym7 this is the usual table orientation (the reconstruction filter).
  double centroid = 0;
  for (std::size_t k = 0; k < best.size(); ++k) centroid += double(k) * best[k] * best[k];
  if (centroid > 0.5 * double(best.size() - 1)) std::reverse(best.begin(), best.end());
  return best;
}

double SampledFunction::operator()(double t) const {
  const double s = (t - t0) / dt;
  if (s < 0 || s > double(values.size() - 1)) return 0;
  const std::size_t i = std::min(std::size_t(s), values.size() - 2);
  const double f = s - double(i);
  return values[i] * (1 - f) + values[i + 1] * f;
}

ScalingAndWavelet orthogonal_wavelet(const std::vector<double>& h, int levels) {
  const int L = int(h.size());
  if (L < 2 || levels < 1 || levels > 16)
    throw std::invalid_argument("orthogonal_wavelet: needs ≥ 2 taps and 1..16 levels");
  // φ at the integers: φ(k) = √2 Σ_m h_m φ(2k − m), normalized Σ_k φ(k) = 1.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(L + 1, L);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(L + 1);
  for (int k = 0; k < L; ++k) {
    for (int j = 0; j < L; ++j) {
      const int m = 2 * k - j;
      if (m >= 0 && m < L) A(k, j) = std::sqrt(2.0) * h[m];
    }
    A(k, k) -= 1;
  }
  A.row(L).setOnes();
  rhs[L] = 1;
  const Eigen::VectorXd phi0 = A.colPivHouseholderQr().solve(rhs);
  std::vector<double> phi(phi0.data(), phi0.data() + L);
  // Refinement: level l has the points i / 2^l, i = 0 .. (L−1) 2^l.
  for (int l = 0; l < levels; ++l) {
    const long step = 1L << l; // points per unit at level l
    const long n_new = long(L - 1) * 2 * step + 1;
    std::vector<double> next(n_new, 0.0);
    for (long i = 0; i < n_new; ++i) {
      if (i % 2 == 0) {
        next[i] = phi[i / 2];
        continue;
      }
      double v = 0;
      for (int m = 0; m < L; ++m) {
        const long idx = i - long(m) * step; // 2t − m on the level-l grid
        if (idx >= 0 && idx < long(phi.size())) v += h[m] * phi[idx];
      }
      next[i] = std::sqrt(2.0) * v;
    }
    phi.swap(next);
  }
  const long per_unit = 1L << levels;
  std::vector<double> psi(phi.size(), 0.0);
  for (long i = 0; i < long(psi.size()); ++i) {
    double v = 0;
    for (int k = 0; k < L; ++k) {
      const long idx = 2 * i - long(k) * per_unit;
      if (idx >= 0 && idx < long(phi.size()))
        v += double((k % 2) ? -1 : 1) * h[L - 1 - k] * phi[idx];
    }
    psi[i] = std::sqrt(2.0) * v;
  }
  ScalingAndWavelet out;
  out.phi = SampledFunction{0.0, 1.0 / double(per_unit), phi};
  out.psi = SampledFunction{0.0, 1.0 / double(per_unit), psi};
  return out;
}

MotherWavelet parse_mother_wavelet(const std::string& name) {
  if (name == "sym7" || name == "symlet7") return MotherWavelet::symlet7;
  if (name == "morlet") return MotherWavelet::morlet;
  throw std::invalid_argument("unknown wavelet '" + name + "' (allowed: sym7, morlet)");
}

std::string to_string(MotherWavelet w) {
  return w == MotherWavelet::symlet7 ? "sym7" : "morlet";
}

std::complex<double> morlet(double t) {
  return std::pow(M_PI, -0.25) * std::exp(cd(0, morlet_omega0 * t)) * std::exp(-0.5 * t * t);
}

std::vector<double> geometric_scales(double a_min, double a_max, int n) {
  if (!(a_min > 0) || !(a_max >= a_min) || n < 1)
    throw std::invalid_argument("geometric_scales: needs 0 < a_min <= a_max and n >= 1");
  std::vector<double> s(n);
  for (int i = 0; i < n; ++i)
    s[i] = n == 1 ? a_min : a_min * std::pow(a_max / a_min, double(i) / double(n - 1));
  return s;
}

namespace {
// Centre frequency (cycles per unit t) of a real sampled wavelet: the peak of |ψ̂(f)|.
double centre_frequency(const SampledFunction& psi) {
  double best_f = 0, best = -1;
  for (int i = 1; i <= 2000; ++i) {
    const double f = 0.001 * i;
    cd s = 0;
    for (std::size_t k = 0; k < psi.values.size(); ++k)
      s += psi.values[k] * std::exp(cd(0, -2 * M_PI * f * (psi.t0 + double(k) * psi.dt)));
    if (std::abs(s) > best) {
      best = std::abs(s);
      best_f = f;
    }
  }
  return best_f;
}
} // namespace

Scalogram continuous_wavelet_transform(const std::vector<double>& x, double dt,
                                       const std::vector<double>& scales, MotherWavelet w) {
  if (x.empty()) throw std::invalid_argument("continuous_wavelet_transform: empty series");
  if (!(dt > 0)) throw std::invalid_argument("continuous_wavelet_transform: dt must be > 0");
  Scalogram out;
  out.wavelet = w;
  out.dt = dt;
  out.scales = scales;
  SampledFunction psi;
  double fc = 0;
  if (w == MotherWavelet::symlet7) {
    psi = orthogonal_wavelet(daubechies_scaling_filter(7, true), 10).psi;
    fc = centre_frequency(psi);
  }
  for (double a : scales) {
    if (!(a >= 0.5 * dt))
      throw std::invalid_argument("continuous_wavelet_transform: scale below dt/2");
    std::vector<cd> kernel;
    long j_lo;
    if (w == MotherWavelet::symlet7) {
      // ψ centred on b: its support [0, 13] shifted by its midpoint 6.5.
      const double c = 0.5 * (psi.support_begin() + psi.support_end());
      j_lo = long(std::ceil((psi.support_begin() - c) * a / dt));
      const long j_hi = long(std::floor((psi.support_end() - c) * a / dt));
      for (long j = j_lo; j <= j_hi; ++j) kernel.push_back(psi(double(j) * dt / a + c));
      out.fourier_periods.push_back(a / fc);
    } else {
      const long half = long(std::ceil(6.0 * a / dt));
      j_lo = -half;
      for (long j = -half; j <= half; ++j) kernel.push_back(std::conj(morlet(double(j) * dt / a)));
      out.fourier_periods.push_back(4 * M_PI * a /
                                    (morlet_omega0 + std::sqrt(2 + morlet_omega0 * morlet_omega0)));
    }
    std::vector<cd> c = correlate(x, kernel, j_lo);
    const double norm = dt / std::sqrt(a);
    for (cd& v : c) v *= norm;
    out.coefficients.push_back(std::move(c));
  }
  return out;
}

std::vector<double> scale_averaged_power(const Scalogram& s, double a_lo, double a_hi) {
  if (s.coefficients.empty()) return {};
  std::vector<double> e(s.coefficients[0].size(), 0.0);
  bool any = false;
  for (std::size_t j = 0; j < s.scales.size(); ++j) {
    if (s.scales[j] < a_lo || s.scales[j] > a_hi) continue;
    any = true;
    for (std::size_t n = 0; n < e.size(); ++n)
      e[n] += std::norm(s.coefficients[j][n]) / s.scales[j];
  }
  if (!any) throw std::invalid_argument("scale_averaged_power: no scale in the band");
  return e;
}

} // namespace airgrain::analysis
