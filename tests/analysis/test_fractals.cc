// Box-counting dimension on exact fractals and on Euclidean sets (issue 5, item 3).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "analysis/box_counting.h"

using namespace airgrain;
using namespace airgrain::analysis;

namespace {
// Level-n Sierpinski carpet on a 3^n × 3^n pixel grid: a pixel is removed when, at some base-3
// digit position, both coordinates have digit 1.
std::vector<std::uint8_t> sierpinski_carpet(int level, int& side) {
  side = 1;
  for (int i = 0; i < level; ++i) side *= 3;
  std::vector<std::uint8_t> m(std::size_t(side) * side, 1);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      for (int a = x, b = y; a > 0 || b > 0; a /= 3, b /= 3)
        if (a % 3 == 1 && b % 3 == 1) {
          m[std::size_t(y) * side + x] = 0;
          break;
        }
  return m;
}

void koch(double ax, double ay, double bx, double by, int level, std::vector<double>& xs,
          std::vector<double>& ys) {
  if (level == 0) {
    xs.push_back(bx);
    ys.push_back(by);
    return;
  }
  const double dx = (bx - ax) / 3, dy = (by - ay) / 3;
  const double px = ax + dx, py = ay + dy, qx = ax + 2 * dx, qy = ay + 2 * dy;
  // Apex: the middle third rotated by +60°.
  const double c = 0.5, s = std::sqrt(3.0) / 2;
  const double tx = px + c * dx - s * dy, ty = py + s * dx + c * dy;
  koch(ax, ay, px, py, level - 1, xs, ys);
  koch(px, py, tx, ty, level - 1, xs, ys);
  koch(tx, ty, qx, qy, level - 1, xs, ys);
  koch(qx, qy, bx, by, level - 1, xs, ys);
}

// The points of a level-n Menger sponge: centres of the 20^n surviving sub-cubes of [0,1]³.
std::vector<Vec3> menger_sponge(int level) {
  int side = 1;
  for (int i = 0; i < level; ++i) side *= 3;
  std::vector<Vec3> p;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        bool keep = true;
        for (int a = x, b = y, c = z; keep && (a || b || c); a /= 3, b /= 3, c /= 3)
          if ((a % 3 == 1) + (b % 3 == 1) + (c % 3 == 1) >= 2) keep = false;
        if (keep) p.emplace_back((x + 0.5) / side, (y + 0.5) / side, (z + 0.5) / side);
      }
  return p;
}
} // namespace

TEST(BoxCounting, SierpinskiCarpet) {
  int side;
  const auto m = sierpinski_carpet(5, side);
  BoxCountOptions o;
  o.ratio = 3; // boxes of 1, 3, 9, 27, 81 px follow the construction
  o.max_size = 81;
  const BoxCount b = box_count_image(m, side, side, o);
  std::cout << "carpet D = " << b.dimension << " ± " << b.dimension_error << " over [" << b.fit_min
            << ", " << b.fit_max << "] px\n";
  ASSERT_EQ(b.n_fit, 5u);
  // Exact target log 8 / log 3; tolerance 0.03 (issue 5). With aligned boxes the counts are
  // exactly 8^(5−k), so anything beyond round-off is a defect.
  EXPECT_NEAR(b.dimension, std::log(8.0) / std::log(3.0), 0.03);
  EXPECT_NEAR(b.dimension, std::log(8.0) / std::log(3.0), 1e-9);
}

TEST(BoxCounting, KochCurveImage) {
  // Level 7 on a base of 3^8 px: segments of 3 px, rasterized at 0.25 px steps.
  const int level = 7, w = 6561, h = 1900;
  std::vector<double> xs{0.0}, ys{10.0};
  koch(0, 10, w - 1e-6, 10, level, xs, ys);
  std::vector<std::uint8_t> m(std::size_t(w) * h, 0);
  for (std::size_t i = 1; i < xs.size(); ++i) {
    const double len = std::hypot(xs[i] - xs[i - 1], ys[i] - ys[i - 1]);
    const int steps = int(std::ceil(len / 0.25));
    for (int k = 0; k <= steps; ++k) {
      const double f = double(k) / steps;
      const int x = int(xs[i - 1] + f * (xs[i] - xs[i - 1]));
      const int y = int(ys[i - 1] + f * (ys[i] - ys[i - 1]));
      if (x >= 0 && y >= 0 && x < w && y < h) m[std::size_t(y) * w + x] = 1;
    }
  }
  // Scaling range 9..81 px: above the 3 px segments (below them the curve is a polyline) and at
  // least 81 boxes across the base (with fewer, N(R)/4^k has not converged: measured slopes of
  // 1.30 over 9..729 px); the count is the minimum over 4 × 4 shifted grids.
  BoxCountOptions o;
  o.ratio = 2;
  o.min_size = 9;
  o.max_size = 81;
  o.grid_offsets = 4;
  const BoxCount b = box_count_image(m, w, h, o);
  std::cout << "Koch D = " << b.dimension << " ± " << b.dimension_error << " over [" << b.fit_min
            << ", " << b.fit_max << "] px\n";
  // log 4 / log 3 within 0.03 (issue 5): box grids cannot align with the pieces rotated by 60°,
  // so counts carry a few per cent of grid noise.
  EXPECT_NEAR(b.dimension, std::log(4.0) / std::log(3.0), 0.03);
}

TEST(BoxCounting, LineAndFilledSquare) {
  const int w = 1024, h = 1024;
  std::vector<std::uint8_t> line(std::size_t(w) * h, 0), square(std::size_t(w) * h, 1);
  for (int x = 0; x < w; ++x) line[std::size_t(int(0.37 * x + 100)) * w + x] = 1;
  // The slanted raster line has exactly one pixel per column, |cos θ| L pixels, while boxes of a
  // few pixels and more see the line itself, (|cos θ| + |sin θ|) L / R of them: the scaling range
  // starts at 4 px, above the raster.
  BoxCountOptions o;
  o.min_size = 4;
  const BoxCount bl = box_count_image(line, w, h, o);
  const BoxCount bs = box_count_image(square, w, h);
  std::cout << "line D = " << bl.dimension << ", square D = " << bs.dimension << "\n";
  // 1 and 2 within 0.03 (issue 5): a rasterized line crosses an extra box per box row now and
  // then; the filled square's counts (1024/s)² are exact.
  EXPECT_NEAR(bl.dimension, 1.0, 0.03);
  EXPECT_NEAR(bs.dimension, 2.0, 0.03);
  EXPECT_NEAR(bs.dimension, 2.0, 1e-9);
}

TEST(BoxCounting, ProjectedPointSetsWithAutomaticRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> line, plane;
  for (int i = 0; i < 20000; ++i) {
    const double s = u(rng);
    line.emplace_back(0.3 * s, 0.1, 0.8 * s); // a line in space, projected onto xz
    plane.emplace_back(u(rng), 0.5, u(rng));
  }
  const BoxCount bl = box_count_points(project_points(line, "xz"), 2);
  const BoxCount bp = box_count_points(project_points(plane, "xz"), 2);
  std::cout << "points: line D = " << bl.dimension << " over [" << bl.fit_min << ", " << bl.fit_max
            << "], plane D = " << bp.dimension << " over [" << bp.fit_min << ", " << bp.fit_max
            << "]\n";
  // The automatic range stops where the count reaches n/10, ≥ 10 random points per filled box,
  // so Poisson holes (e^{−10}) do not bias the count: 1 and 2 within 0.03 (issue 5).
  EXPECT_NEAR(bl.dimension, 1.0, 0.03);
  EXPECT_NEAR(bp.dimension, 2.0, 0.03);
  EXPECT_GE(bl.n_fit, 4u);
}

TEST(BoxCounting, MengerSponge3D) {
  const std::vector<Vec3> p = menger_sponge(4); // 160000 points
  ASSERT_EQ(p.size(), 160000u);
  BoxCountOptions o;
  o.ratio = 3;
  o.min_size = 1.0 / 81;
  o.max_size = 1.0 / 3;
  o.has_origin = true; // the sponge's own grid, from the corner of [0,1]³
  const BoxCount b = box_count_points(p, 3, o);
  std::cout << "Menger D = " << b.dimension << " ± " << b.dimension_error << "\n";
  // log 20 / log 3 within 0.05 (issue 5); aligned boxes count 20^k exactly.
  EXPECT_NEAR(b.dimension, std::log(20.0) / std::log(3.0), 0.05);
  EXPECT_NEAR(b.dimension, std::log(20.0) / std::log(3.0), 1e-9);
}

TEST(BoxCounting, BadInput) {
  std::vector<std::uint8_t> empty(16, 0);
  EXPECT_THROW(box_count_image(empty, 4, 4), std::invalid_argument);
  EXPECT_THROW(box_count_image(empty, 4, 5), std::invalid_argument);
  BoxCountOptions o;
  o.ratio = 1;
  std::vector<std::uint8_t> full(16, 1);
  EXPECT_THROW(box_count_image(full, 4, 4, o), std::invalid_argument);
  EXPECT_THROW(project_points({}, "xx"), std::invalid_argument);
}
