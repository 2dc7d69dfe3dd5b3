// Wavelets against reference data computed independently (data/make_wavelet_reference.py:
// PyWavelets' sym7 and a direct numpy sum), and bursts and waiting times on planted signals.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "analysis/bursts.h"
#include "analysis/wavelet.h"

using namespace airgrain::analysis;

namespace {
std::vector<std::vector<std::string>> read_csv(const std::string& name) {
  std::ifstream in(std::string(AIRGRAIN_ANALYSIS_TEST_DATA) + "/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}
} // namespace

TEST(Wavelet, Db2IsTheClosedForm) {
  // db2: h = (1 + √3, 3 + √3, 3 − √3, 1 − √3)/(4√2) (Daubechies 1992, §6.4).
  const std::vector<double> h = daubechies_scaling_filter(2, false);
  const double r3 = std::sqrt(3.0), c = 4 * std::sqrt(2.0);
  const double expect[4] = {(1 + r3) / c, (3 + r3) / c, (3 - r3) / c, (1 - r3) / c};
  ASSERT_EQ(h.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(h[k], expect[k], 1e-14);
}

TEST(Wavelet, Symlet7FilterIsOrthonormalWithSevenVanishingMomentsAndMatchesTheTable) {
  const std::vector<double> h = daubechies_scaling_filter(7, true);
  ASSERT_EQ(h.size(), 14u);
  double sum = 0;
  for (double v : h) sum += v;
  EXPECT_NEAR(sum, std::sqrt(2.0), 1e-13);
  for (int m = 0; m < 7; ++m) { // Σ h_k h_{k+2m} = δ_m0
    double s = 0;
    for (int k = 0; k + 2 * m < 14; ++k) s += h[k] * h[k + 2 * m];
    EXPECT_NEAR(s, m == 0 ? 1.0 : 0.0, 1e-13) << "shift " << m;
  }
  for (int p = 0; p < 7; ++p) { // Σ (−1)^k k^p h_k = 0: 7 vanishing moments of ψ
    double s = 0;
    for (int k = 0; k < 14; ++k) s += (k % 2 ? -1 : 1) * std::pow(double(k), p) * h[k];
    EXPECT_NEAR(s, 0.0, 1e-9 * std::pow(13.0, p)) << "moment " << p;
  }
  // PyWavelets' table (rec_lo), printed to 17 digits; the root finding here agrees to ~1e-12.
  const auto ref = read_csv("sym7_filter.csv");
  ASSERT_EQ(ref.size(), 14u);
  for (int k = 0; k < 14; ++k) EXPECT_NEAR(h[k], std::stod(ref[k][1]), 1e-10) << "tap " << k;
}

TEST(Wavelet, ContinuousTransformMatchesIndependentReference) {
  const double dt = 0.01;
  const int n = 256;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) {
    const double t = dt * i;
    x[i] = std::sin(2 * M_PI * 3.0 * t) + 0.5 * std::sin(2 * M_PI * 11.0 * t) +
           2.0 * std::exp(-0.5 * std::pow((t - 1.6) / 0.03, 2));
  }
  const std::vector<double> scales{0.02, 0.05, 0.1, 0.2, 0.4};
  std::map<std::string, std::vector<std::vector<std::complex<double>>>> ref;
  for (const auto& row : read_csv("cwt_reference.csv")) {
    auto& w = ref[row[0]];
    const double a = std::stod(row[1]);
    std::size_t j = 0;
    while (j < scales.size() && std::abs(scales[j] - a) > 1e-12) ++j;
    ASSERT_LT(j, scales.size());
    if (w.size() < scales.size()) w.resize(scales.size(), std::vector<std::complex<double>>(n));
    w[j][std::stoi(row[2])] = {std::stod(row[3]), std::stod(row[4])};
  }
  for (MotherWavelet mw : {MotherWavelet::symlet7, MotherWavelet::morlet}) {
    const Scalogram s = continuous_wavelet_transform(x, dt, scales, mw);
    const auto& r = ref.at(to_string(mw));
    for (std::size_t j = 0; j < scales.size(); ++j) {
      double max_ref = 0, max_diff = 0;
      for (int i = 0; i < n; ++i) {
        max_ref = std::max(max_ref, std::abs(r[j][i]));
        max_diff = std::max(max_diff, std::abs(s.coefficients[j][i] - r[j][i]));
      }
      std::cout << to_string(mw) << " a = " << scales[j]
                << ": max |dW| / max |W| = " << max_diff / max_ref << "\n";
      // Morlet: the same closed form summed two ways; here the support is cut at |t| ≤ 6a,
      // e^{−18} = 1.5e-8 of the peak, hence 1e-7. sym7: ψ here exact at 2^−10 and linearly
      // interpolated (error h²ψ''/8 ~ 1e-5 of max ψ), there extrapolated from PyWavelets'
      // cascade on 2^−13 (~4e-6); the tolerance leaves room for the sampling of ψ at
      // the finest scale (a = 2 dt): 5e-5, ten times the measured 5e-6.
      EXPECT_LT(max_diff, (mw == MotherWavelet::morlet ? 1e-7 : 5e-5) * max_ref)
          << to_string(mw) << " scale " << scales[j];
    }
  }
}

TEST(Wavelet, MorletPeakScaleOfATone) {
  // A 5 Hz tone: |W| peaks at the scale whose Fourier period 1.033 a is 0.2 s (T&C Table 1).
  const double dt = 1e-3;
  std::vector<double> x(4096);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2 * M_PI * 5.0 * dt * double(i));
  const std::vector<double> scales = geometric_scales(0.05, 0.8, 81);
  const Scalogram s = continuous_wavelet_transform(x, dt, scales, MotherWavelet::morlet);
  std::size_t best = 0;
  double best_power = 0;
  for (std::size_t j = 0; j < scales.size(); ++j) {
    const double p = std::norm(s.coefficients[j][2048]) / scales[j];
    if (p > best_power) {
      best_power = p;
      best = j;
    }
  }
  // Scale grid spacing 3.5 %: the peak period within 4 % of 0.2 s.
  EXPECT_NEAR(s.fourier_periods[best], 0.2, 0.008);
}

TEST(Bursts, PlantedBurstsAndTheirWaitingTimes) {
  const double dt = 0.01, width = 0.05, amplitude = 10;
  const int n = 10000;
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0, 0.1);
  std::uniform_real_distribution<double> gap(2.0, 6.0);
  std::vector<double> centres;
  for (double c = 1.0; c < 98.0; c += gap(rng)) centres.push_back(std::round(c / dt) * dt);
  std::vector<double> t(n), s(n);
  for (int i = 0; i < n; ++i) {
    t[i] = dt * i;
    s[i] = noise(rng);
    for (double c : centres) s[i] += amplitude * std::exp(-0.5 * std::pow((t[i] - c) / width, 2));
  }
  const BurstAnalysis b = find_bursts(t, s);
  ASSERT_EQ(b.bursts.size(), centres.size());
  // A burst is above the threshold θ while A e^{−u²/2w²} ≥ θ: a half-width w √(2 ln(A/θ)).
  const double half = width * std::sqrt(2 * std::log(amplitude / b.threshold));
  for (std::size_t k = 0; k < centres.size(); ++k) {
    EXPECT_NEAR(b.bursts[k].t_peak, centres[k], 1.01 * dt); // one sample
    EXPECT_NEAR(b.bursts[k].t_end - b.bursts[k].t_begin, 2 * half, 2.5 * dt);
  }
  ASSERT_EQ(b.waiting_times.size(), centres.size() - 1);
  for (std::size_t k = 0; k + 1 < centres.size(); ++k)
    EXPECT_NEAR(b.waiting_times[k], centres[k + 1] - centres[k] - 2 * half, 2.5 * dt);
}

TEST(Bursts, WaveletFilteringSeparatesBurstsFromNoise) {
  // Noise of σ = 1 crosses mean + 2S on its own (about 2 % of samples). A Gaussian burst of width
  // w has its spectrum below 1/(2πw), where Morlet (ω₀ = 6) responds at scales a ≳ ω₀ w = 0.6 s;
  // there the scale-averaged power of the bursts is ~30 times that of the noise.
  const double dt = 0.01;
  const int n = 8192;
  std::mt19937_64 rng(22);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> t(n), s(n);
  const std::vector<double> centres{5, 13, 22, 30, 41, 47, 58, 66, 73};
  for (int i = 0; i < n; ++i) {
    t[i] = dt * i;
    s[i] = noise(rng);
    for (double c : centres) s[i] += 4 * std::exp(-0.5 * std::pow((t[i] - c) / 0.1, 2));
  }
  const BurstAnalysis raw = find_bursts(t, s);
  EXPECT_GT(raw.bursts.size(), 3 * centres.size()); // noise spikes count as bursts
  const Scalogram w =
      continuous_wavelet_transform(s, dt, geometric_scales(0.3, 1.2, 8), MotherWavelet::morlet);
  BurstOptions o;
  o.merge_gap = 0.3; // lobes of one burst closer than 3 widths count as one
  const BurstAnalysis filtered = find_bursts(t, scale_averaged_power(w, 0.3, 1.2), o);
  ASSERT_EQ(filtered.bursts.size(), centres.size());
  for (std::size_t k = 0; k < centres.size(); ++k)
    EXPECT_NEAR(filtered.bursts[k].t_peak, centres[k], 0.1);
}

TEST(Bursts, BadInput) {
  EXPECT_THROW(find_bursts({0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(find_bursts({0.0, 0.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(continuous_wavelet_transform({}, 0.1, {1.0}, MotherWavelet::morlet),
               std::invalid_argument);
  EXPECT_THROW(parse_mother_wavelet("haar"), std::invalid_argument);
}
