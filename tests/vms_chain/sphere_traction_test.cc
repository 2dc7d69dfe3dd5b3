// The inverse-distance interpolation of a traction field sampled over a sphere
// (vms_chain/sphere_traction.h): exact for a constant field, first order in the sample spacing
// for a smooth one, symmetric about z = 0 when mirrored, and bad samples are refused.
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "tests/measured.h"
#include "vms_chain/sphere_traction.h"

namespace airgrain::chain {
namespace {

using airgrain::testing::report_measured;

// n points of a Fibonacci sphere (nearly uniform directions), scaled to radius r
std::vector<std::array<double, 3>> fibonacci(int n, double r) {
  std::vector<std::array<double, 3>> d;
  for (int i = 0; i < n; ++i) {
    const double y = 1 - 2 * (i + 0.5) / n, s = std::sqrt(1 - y * y);
    const double phi = i * M_PI * (3 - std::sqrt(5.0));
    d.push_back({r * s * std::cos(phi), r * y, r * s * std::sin(phi)});
  }
  return d;
}

// a smooth field of the unit direction n: t = (n_x n_y, 1 - (9/4) n_y^2, n_y n_z)
std::array<double, 3> smooth(const std::array<double, 3>& d) {
  const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const double x = d[0] / r, y = d[1] / r, z = d[2] / r;
  return {x * y, 1 - 2.25 * y * y, y * z};
}

TEST(SphereTraction, ConstantFieldIsExactAndSmoothFieldFirstOrder) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::vector<std::array<double, 3>> queries(500);
  for (auto& q : queries) q = {g(rng), g(rng), g(rng)};
  const auto dirs = fibonacci(2000, 165e-6);
  std::vector<std::array<double, 3>> constant(dirs.size(), {1.5, -2.0, 0.25}), field;
  for (const auto& d : dirs) field.push_back(smooth(d));
  const SphereTraction c(dirs, constant, false);
  for (const auto& q : queries) {
    const auto t = c(q);
    EXPECT_NEAR(t[0], 1.5, 1e-13);
    EXPECT_NEAR(t[1], -2.0, 1e-13);
    EXPECT_NEAR(t[2], 0.25, 1e-13);
  }
  // the largest error over the queries, at 2000 and 8000 samples (spacing h ~ sqrt(4 pi / N)):
  // inverse-distance weighting is first order, so the error halves as h does
  double err[2] = {0, 0};
  for (int level = 0; level < 2; ++level) {
    const auto d = fibonacci(level == 0 ? 2000 : 8000, 1.0);
    std::vector<std::array<double, 3>> f;
    for (const auto& x : d) f.push_back(smooth(x));
    const SphereTraction s(d, f, false);
    for (const auto& q : queries) {
      const auto t = s(q), e = smooth(q);
      for (unsigned k = 0; k < 3; ++k) err[level] = std::max(err[level], std::abs(t[k] - e[k]));
    }
  }
  const double h = std::sqrt(4 * M_PI / 2000); // 0.079
  std::printf("largest error: %.4f (2000 samples), %.4f (8000), ratio %.2f\n", err[0], err[1],
              err[0] / err[1]);
  // the field's gradient is at most ~4.5 per unit direction (d/dy of 2.25 y^2): the error stays
  // below half a spacing times that, and falls by at least 1.6 per halving of h (2: first order)
  report_measured("sphere traction: interpolation error / (h max|grad t|), 2000 samples",
                  err[0] / (h * 4.5), 0, 0.5, "first-order inverse-distance weighting");
  EXPECT_LT(err[0], 0.5 * h * 4.5);
  EXPECT_GT(err[0] / err[1], 1.6);
}

TEST(SphereTraction, MirroredSamplesGiveAFieldSymmetricAboutZ) {
  // samples on the upper half z > 0 only; mirrored, the field below is the mirror image
  std::vector<std::array<double, 3>> dirs, trac;
  for (const auto& d : fibonacci(4000, 1.0))
    if (d[2] > 0) {
      dirs.push_back(d);
      trac.push_back(smooth(d));
    }
  const SphereTraction s(dirs, trac, true);
  EXPECT_EQ(s.n_samples(), 2 * dirs.size());
  for (const auto& q : std::vector<std::array<double, 3>>{{0.3, 0.5, 0.81}, {-0.7, 0.1, 0.2}}) {
    const auto up = s(q), down = s({q[0], q[1], -q[2]});
    EXPECT_NEAR(up[0], down[0], 1e-12);
    EXPECT_NEAR(up[1], down[1], 1e-12);
    EXPECT_NEAR(up[2], -down[2], 1e-12);
  }
  // on the plane z = 0 the odd component vanishes
  EXPECT_NEAR(s({0.6, 0.8, 0})[2], 0, 1e-12);
}

TEST(SphereTraction, RefusesBadSamples) {
  using V = std::vector<std::array<double, 3>>;
  EXPECT_THROW(SphereTraction(V{}, V{}, false), std::invalid_argument);
  EXPECT_THROW(SphereTraction(V{{1, 0, 0}}, V{}, false), std::invalid_argument);
  EXPECT_THROW(SphereTraction(V{{0, 0, 0}}, V{{1, 0, 0}}, false), std::invalid_argument);
  EXPECT_THROW(SphereTraction(V{{1, 0, 0}}, V{{NAN, 0, 0}}, false), std::invalid_argument);
  EXPECT_THROW(SphereTraction(V{{1, 0, 0}}, V{{1, 0, 0}}, false, 0), std::invalid_argument);
}

} // namespace
} // namespace airgrain::chain
