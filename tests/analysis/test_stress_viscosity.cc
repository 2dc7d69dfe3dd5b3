// Eq. (2) on a static packing under gravity against the hydrostatic load; the kinetic part on an
// ideal granular gas; Green–Kubo (Eq. 3) on an Ornstein–Uhlenbeck stress series.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "analysis/green_kubo.h"
#include "analysis/stress_tensor.h"

using namespace airgrain;
using namespace airgrain::analysis;

namespace {
constexpr double g = 9.81, d = 330e-6, rho = 2500;

// A simple-cubic column nx × ny × nz of grains of diameter d resting on the floor z = 0, each with
// its own mass (±20 %), in exact static equilibrium: the contact below grain (x, y, k) carries
// the weight of the grains above it and of itself.
Snapshot static_column(int nx, int ny, int nz, std::mt19937_64& rng, bool list_twice,
                       double& mean_mass, double& mass_std) {
  std::uniform_real_distribution<double> u(0.8, 1.2);
  const double m0 = rho * M_PI * d * d * d / 6;
  Snapshot s;
  s.time = 1.0;
  std::vector<double> load(std::size_t(nx) * ny, 0.0);
  auto id = [&](int x, int y, int k) { return std::int64_t((k * ny + y) * nx + x); };
  for (int k = 0; k < nz; ++k)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        s.id.push_back(id(x, y, k));
        s.position.emplace_back((x + 0.5) * d, (y + 0.5) * d, (k + 0.5) * d);
        s.radius.push_back(0.5 * d);
        s.velocity.emplace_back();
        s.mass.push_back(m0 * u(rng));
      }
  double sum = 0, sum2 = 0;
  for (double m : s.mass) {
    sum += m;
    sum2 += m * m;
  }
  mean_mass = sum / double(s.mass.size());
  mass_std = std::sqrt(sum2 / double(s.mass.size()) - mean_mass * mean_mass);
  s.index_ids();
  s.has_contacts = true;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      double above = 0; // weight carried by the contact below layer k
      for (int k = nz - 1; k >= 0; --k) {
        above += g * s.mass[std::size_t(id(x, y, k))];
        Contact c;
        c.id_i = id(x, y, k);
        c.id_j = k == 0 ? -1 : id(x, y, k - 1); // the floor is wall 0
        c.normal = {0, 0, 1};                   // from j (below) to i
        c.branch = k == 0 ? Vec3(0, 0, 0.5 * d) : Vec3(0, 0, d);
        c.fn = above;
        s.contacts.contacts.push_back(c);
        if (list_twice && k > 0) { // the same pair seen from j
          std::swap(c.id_i, c.id_j);
          c.normal = -c.normal;
          c.branch = -c.branch;
          s.contacts.contacts.push_back(c);
        }
      }
    }
  return s;
}
} // namespace

TEST(StressTensor, SegmentFractionInsideBox) {
  SamplingVolume v{{0, 0, 0}, {1, 1, 1}};
  EXPECT_DOUBLE_EQ(v.fraction_inside({0.2, 0.5, 0.5}, {0.8, 0.5, 0.5}), 1.0);
  EXPECT_DOUBLE_EQ(v.fraction_inside({0.5, 0.5, -1}, {0.5, 0.5, 1}), 0.5);
  EXPECT_DOUBLE_EQ(v.fraction_inside({2, 2, 2}, {3, 3, 3}), 0.0);
  EXPECT_NEAR(v.fraction_inside({-1, 0.5, 0.5}, {2, 0.5, 0.5}), 1.0 / 3, 1e-15);
}

TEST(StressTensor, StaticColumnCarriesTheHydrostaticLoad) {
  const int nx = 6, ny = 6, nz = 40;
  std::mt19937_64 rng(3);
  double m_mean, m_std;
  const Snapshot s = static_column(nx, ny, nz, rng, false, m_mean, m_std);
  // A slab cut through the column at heights that are not layer boundaries.
  const double z0 = 7.3 * d, z1 = 29.8 * d, L = z1 - z0, H = nz * d;
  const SamplingVolume v{{0, 0, z0}, {nx * d, ny * d, z1}};
  const StressTensor t = stress_tensor(s, v, rho);
  // Hydrostatic: σ_zz(z) = −ρ_b g (H − z) with the bulk density ρ_b = m̄/d³, averaged over the slab.
  const double rho_b = m_mean / (d * d * d);
  const double expected = -rho_b * g * (H - 0.5 * (z0 + z1));
  // Tolerance: (i) the contact forces are constant along each branch while the load grows
  // linearly, a sawtooth of amplitude ρ_b g d/2 whose slab average is bounded by ρ_b g d²/(4L);
  // (ii) statistics: each column's load at depth h deviates from ρ_b g h by the sum of ≈ h/d
  // mass deviations, std m_std √(nz) g/d² for one column, /√(nx ny) over the columns (4σ).
  const double tol = rho_b * g * d * d / (4 * L) +
                     4 * m_std * std::sqrt(double(nz)) * g / (d * d * std::sqrt(double(nx * ny)));
  std::cout << "hydrostatic: sigma_zz = " << t.total[2][2] << " Pa, expected " << expected
            << " Pa, tolerance " << tol << " Pa (" << 100 * tol / std::abs(expected) << " %)\n";
  EXPECT_NEAR(t.total[2][2], expected, tol);
  EXPECT_LT(tol, 0.05 * std::abs(expected)); // the test can tell a 5 % error
  // Vertical contacts only: no lateral or shear stress; grains at rest: no kinetic stress.
  EXPECT_DOUBLE_EQ(t.total[0][0], 0.0);
  EXPECT_DOUBLE_EQ(t.total[0][2], 0.0);
  EXPECT_DOUBLE_EQ(t.kinetic[2][2], 0.0);
  EXPECT_NEAR(t.pressure(), -expected / 3, tol);
  // A slab that holds the floor contacts: the bottom layer's load is the whole column weight.
  const SamplingVolume floor{{0, 0, 0}, {nx * d, ny * d, 0.5 * d}};
  double total_weight = 0;
  for (double m : s.mass) total_weight += g * m;
  EXPECT_NEAR(-stress_tensor(s, floor, rho).total[2][2], total_weight / (nx * ny * d * d),
              1e-9 * total_weight / (nx * ny * d * d));
}

TEST(StressTensor, EachContactCountsOnceWhenListedFromBothSides) {
  std::mt19937_64 rng_a(4), rng_b(4);
  double m, sd;
  const Snapshot once = static_column(3, 3, 10, rng_a, false, m, sd);
  const Snapshot twice = static_column(3, 3, 10, rng_b, true, m, sd);
  ASSERT_GT(twice.contacts.contacts.size(), once.contacts.contacts.size());
  const SamplingVolume v{{0, 0, 2 * d}, {3 * d, 3 * d, 8 * d}};
  EXPECT_DOUBLE_EQ(stress_tensor(once, v, rho).total[2][2],
                   stress_tensor(twice, v, rho).total[2][2]);
}

TEST(StressTensor, KineticPartOfAGranularGas) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1e-2);
  std::normal_distribution<double> n(0, 0.1);
  Snapshot s;
  const int N = 20000;
  for (int i = 0; i < N; ++i) {
    s.id.push_back(i);
    s.position.emplace_back(u(rng), u(rng), u(rng));
    s.radius.push_back(0.5 * d);
    s.velocity.emplace_back(0.5 + n(rng), n(rng), 3 * n(rng));
  }
  s.index_ids();
  const SamplingVolume v{{0, 0, 0}, {1e-2, 1e-2, 1e-2}};
  const StressTensor t = stress_tensor(s, v, rho);
  const double m = rho * M_PI * d * d * d / 6;
  // σ_xx = −n m <C_x²>: relative error √(2/N) = 1 % (4σ); the mean flow 0.5 m/s is removed.
  const double sxx = -N * m * 0.01 / v.volume();
  EXPECT_NEAR(t.kinetic[0][0], sxx, 4 * std::sqrt(2.0 / N) * std::abs(sxx));
  EXPECT_NEAR(t.kinetic[2][2], 9 * sxx, 4 * std::sqrt(2.0 / N) * 9 * std::abs(sxx));
  EXPECT_NEAR(t.kinetic[0][1], 0.0, 4 * std::abs(sxx) / std::sqrt(double(N)));
  // T = m <|C|²>/3 = m (1 + 1 + 9) 0.01 / 3.
  EXPECT_NEAR(t.granular_temperature, m * 11 * 0.01 / 3, 4 * std::sqrt(2.0 / N) * m * 0.11 / 3 * 3);
  EXPECT_EQ(t.n_grains, std::size_t(N));
}

TEST(GreenKubo, OrnsteinUhlenbeckStressRecoversTheIntegral) {
  // Exact OU discretization: x_{n+1} = x_n e^{−Δ/τ} + s √(1 − e^{−2Δ/τ}) ξ, so that
  // <x(t)x(0)> = s² e^{−t/τ} exactly at the sample times.
  const double tau = 0.02, dt = 1e-3, s = 50.0, mean = -300.0;
  const std::size_t n = 200000;
  std::mt19937_64 rng(6);
  std::normal_distribution<double> xi(0, 1);
  std::vector<double> x(n);
  const double a = std::exp(-dt / tau), b = s * std::sqrt(1 - a * a);
  double v = s * xi(rng);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = mean + v;
    v = a * v + b * xi(rng);
  }
  const double cutoff = 10 * tau;
  const double volume = 1e-6, temperature = 1e-9;
  const GreenKubo gk = green_kubo(x, dt, cutoff, volume, temperature);
  // The trapezoidal rule on the exact autocorrelation up to the cutoff (→ s² τ as Δ → 0).
  double exact = 0.5 * s * s;
  const std::size_t lags = std::size_t(std::llround(cutoff / dt));
  for (std::size_t k = 1; k < lags; ++k) exact += s * s * std::exp(-double(k) * dt / tau);
  exact += 0.5 * s * s * std::exp(-cutoff / tau);
  exact *= dt;
  std::cout << "Green-Kubo: integral " << gk.integral << " ± " << gk.integral_error << ", exact "
            << exact << " (s^2 tau = " << s * s * tau << ")\n";
  EXPECT_NEAR(gk.integral, exact, 4 * gk.integral_error);
  EXPECT_LT(gk.integral_error, 0.1 * exact); // resolves a 10 % error
  EXPECT_NEAR(gk.viscosity, volume / temperature * gk.integral, 1e-9 * gk.viscosity);
  // Automatic cutoff at the first zero crossing: the tail beyond it is lost, ≤ a few %.
  const GreenKubo automatic = green_kubo(x, dt, 0.0);
  EXPECT_NEAR(automatic.integral, exact, 4 * automatic.integral_error + 0.05 * exact);
  EXPECT_THROW(green_kubo(std::vector<double>(100, 1.0), dt, 1.0), std::invalid_argument);
}
