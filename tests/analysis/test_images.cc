// The image pipeline on synthetic bed images with known void area, noise and uneven
// illumination; the tilt angle on a synthetic tilted surface; morphology, Otsu, PNG loading,
// Eq. (11); plots render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>

#include "analysis/image_analysis.h"
#include "analysis/plot.h"
#include "core/image.h"
#include "core/input_error.h"

using namespace airgrain;
using namespace airgrain::analysis;

namespace {
struct Synthetic {
  GrayImage image;
  double void_fraction = 0; // true void pixels / true bed pixels
  double slope = 0;         // (H_left − H_right) / width, in pixels per pixel
};

// A bed of bright grains (hexagonal lattice, spacing 6 px, radius 2.6 px) below a tilted free
// surface, with dark circular voids; illumination falls from 1 to 0.44 across the image and
// Gaussian noise of 6 gray levels is added.
Synthetic bed_image(bool grains_bright, unsigned seed) {
  const int w = 480, h = 360;
  const double top_left = 100, top_right = 140; // surface rows at the two edges
  struct Disc {
    double x, y, r;
  };
  const Disc voids[] = {{70, 200, 18},  {160, 280, 24}, {250, 210, 15}, {330, 300, 28},
                        {410, 230, 20}, {120, 320, 12}, {300, 190, 10}, {440, 320, 14}};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, 6);
  Synthetic s;
  s.image.width = w;
  s.image.height = h;
  s.image.v.resize(std::size_t(w) * h);
  s.slope = (top_right - top_left) / w;
  std::size_t bed = 0, hole = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double surface = top_left + (top_right - top_left) * (x + 0.5) / w;
      const bool in_bed = y + 0.5 > surface;
      bool in_void = false;
      for (const Disc& d : voids)
        if (std::hypot(x + 0.5 - d.x, y + 0.5 - d.y) < d.r) in_void = true;
      bed += in_bed;
      hole += in_bed && in_void;
      // Nearest lattice site of the hexagonal lattice (rows 6·√3/2 apart, odd rows shifted).
      const double row_h = 6 * std::sqrt(3.0) / 2;
      bool grain = false;
      for (int j = int(y / row_h) - 1; j <= int(y / row_h) + 1; ++j) {
        const double cy = j * row_h, shift = (j % 2) ? 3.0 : 0.0;
        for (int i = int((x - shift) / 6) - 1; i <= int((x - shift) / 6) + 1; ++i)
          if (std::hypot(x + 0.5 - (i * 6 + shift), y + 0.5 - cy) < 2.6) grain = true;
      }
      double level = (in_bed && !in_void && grain) ? 200 : 40;
      if (!grains_bright) level = 255 - level;
      const double light = (1.0 - 0.56 * x / w) * (0.9 + 0.1 * y / h);
      s.image.at(x, y) = float(std::clamp(level * light + noise(rng), 0.0, 255.0));
    }
  s.void_fraction = double(hole) / double(bed);
  return s;
}
} // namespace

TEST(ImageAnalysis, VoidFractionUnderNoiseAndUnevenIllumination) {
  for (bool bright : {true, false}) {
    const Synthetic s = bed_image(bright, 31);
    BedImageOptions o;
    o.grains_bright = bright;
    o.background_radius = 5; // > grain radius 2.6 px
    o.closing_radius = 2;    // > interstice half-width 0.9 px
    o.min_void_pixels = 20;  // interstices are < 3 px; the smallest void has 314 px
    const BedImageAnalysis a = analyze_bed_image(s.image, o);
    std::cout << (bright ? "bright" : "dark") << " grains: void fraction " << a.void_fraction
              << ", true " << s.void_fraction << " (" << a.void_areas.size() << " voids)\n";
    // Within 1 % of the bed area (issue 5): the void and surface edges are uncertain by about
    // one pixel along their length (≈ 900 px of 115 000).
    EXPECT_NEAR(a.void_fraction, s.void_fraction, 0.01);
    EXPECT_EQ(a.void_areas.size(), 8u);
    // S* = S/(H₀ C) with C the imaged width by default.
    EXPECT_NEAR(a.normalized_void_area, a.void_area / (o.fill_height * a.width * a.pixel_size),
                1e-12);
  }
}

TEST(ImageAnalysis, GrainClusterSizes) {
  // Three bright clusters of 100, 100 and 64 px on a dark, unevenly lit background.
  GrayImage g;
  g.width = 120;
  g.height = 80;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) g.v.push_back(float(20 + 0.3 * x));
  auto rect = [&](int x0, int y0, int w, int h) {
    for (int y = y0; y < y0 + h; ++y)
      for (int x = x0; x < x0 + w; ++x) g.at(x, y) += 150;
  };
  rect(10, 40, 10, 10);
  rect(50, 60, 20, 5);
  rect(90, 20, 8, 8);
  BedImageOptions o;
  o.background_radius = 12; // larger than the clusters, so the opening removes them
  o.pixel_size = 1e-4;
  const BedImageAnalysis a = analyze_bed_image(g, o);
  std::vector<double> areas = a.grain_cluster_areas;
  std::sort(areas.begin(), areas.end());
  ASSERT_EQ(areas.size(), 3u);
  EXPECT_NEAR(areas[0], 64e-8, 1e-15);
  EXPECT_NEAR(areas[1], 100e-8, 1e-15);
  EXPECT_NEAR(areas[2], 100e-8, 1e-15);
}

TEST(ImageAnalysis, TiltAngleOfATiltedSurface) {
  const Synthetic s = bed_image(true, 32);
  BedImageOptions o;
  o.background_radius = 5;
  o.min_void_pixels = 20;
  const BedImageAnalysis a = analyze_bed_image(s.image, o);
  // Default pixel size: the image width is 2(R₀ + t), so tan θ = ΔH_px / width_px = 40/480.
  const double expected = std::atan(40.0 / 480.0);
  std::cout << "tilt " << a.tilt_angle * 180 / M_PI << " deg, expected " << expected * 180 / M_PI
            << " deg\n";
  // The surface's top pixel is uncertain by about a grain radius at each edge, but the line is
  // fitted to 480 columns: ΔH within 2 px, i.e. tan θ within 2/480.
  EXPECT_NEAR(std::tan(a.tilt_angle), std::tan(expected), 2.0 / 480);
  EXPECT_NEAR(a.height_high - a.height_low, 40 * a.pixel_size, 2 * a.pixel_size);
  EXPECT_NEAR(tilt_angle(0.01, 0.0, 0.03, 0.0021), std::atan(0.01 / 0.0642), 1e-15);
}

TEST(ImageAnalysis, MorphologyAndOtsu) {
  GrayImage g;
  g.width = g.height = 21;
  g.v.assign(21 * 21, 0.0f);
  g.at(10, 10) = 100; // a single bright pixel
  const GrayImage d = dilate(g, 3);
  EXPECT_EQ(d.at(10, 13), 100);           // inside the disc of radius 3
  EXPECT_EQ(d.at(13, 13), 0);             // outside it (distance 4.2)
  EXPECT_EQ(opening(g, 1).at(10, 10), 0); // removed by an opening larger than itself
  BinaryImage b{21, 21, std::vector<std::uint8_t>(21 * 21, 1)};
  b.v[10 * 21 + 10] = 0; // a one-pixel hole
  EXPECT_EQ(closing(b, 1).at(10, 10), 1);
  EXPECT_EQ(erode(b, 1).at(10, 11), 0);
  // Otsu splits a bimodal image between its modes.
  GrayImage bi;
  bi.width = 100;
  bi.height = 1;
  for (int i = 0; i < 100; ++i) bi.v.push_back(i < 60 ? 20.0f + i % 5 : 200.0f + i % 7);
  const double th = otsu_threshold(bi);
  EXPECT_GT(th, 24);
  EXPECT_LT(th, 200);
  const Components c = connected_components(b, 0, false);
  ASSERT_EQ(c.area.size(), 1u);
  EXPECT_EQ(c.area[0], 1u);
}

TEST(ImageAnalysis, PngRoundTripAndUnreadableImages) {
  Image img(40, 30, Rgb{10, 10, 10});
  img.fill_rect(5, 5, 15, 15, Rgb{250, 250, 250});
  const std::string path = "analysis_test_image.png";
  img.write_png(path);
  const GrayImage g = load_gray_png(path);
  EXPECT_EQ(g.width, 40);
  EXPECT_EQ(g.height, 30);
  EXPECT_NEAR(g.at(10, 10), 250, 1);
  EXPECT_NEAR(g.at(30, 20), 10, 1);
  std::remove(path.c_str());
  EXPECT_THROW(load_gray_png("no_such_image.png"), InputError);
  {
    FILE* f = std::fopen("analysis_not_a_png.png", "w");
    std::fputs("this is text", f);
    std::fclose(f);
  }
  EXPECT_THROW(load_gray_png("analysis_not_a_png.png"), InputError);
  std::remove("analysis_not_a_png.png");
}

TEST(ImageAnalysis, Eq11AsPrinted) {
  // By hand at Γ* = 1: −526 e^{−0.04} − 500 e^{−0.02} + 18.2 − 4.03 + 1.08.
  const double by_hand = -526 * 0.9607894391523232 - 500 * 0.9801986733067553 + 18.2 - 4.03 + 1.08;
  EXPECT_NEAR(void_area_eq11(1.0), by_hand, 1e-9);
  EXPECT_LT(void_area_eq11(1.0), 0); // as printed the fit is negative (see the header)
  EXPECT_NEAR(normalized_void_area(2e-4, 0.042, 0.2), 2e-4 / (0.042 * 0.2), 1e-15);
}

TEST(Plot, RendersAxesSeriesAndLegend) {
  Plot p("P(I) VS I", "I", "P");
  std::vector<double> x, y;
  for (int i = 1; i <= 50; ++i) {
    x.push_back(i);
    y.push_back(std::pow(i, -2.2));
  }
  p.log_x().log_y().add_points(x, y, "data", 0).add_line(x, y, "fit", 1);
  const Image img = p.render(640, 480);
  int colored = 0, dark = 0;
  for (int yy = 0; yy < img.height(); ++yy)
    for (int xx = 0; xx < img.width(); ++xx) {
      const Rgb c = img.at(xx, yy);
      colored += c.r > 150 && c.g < 80 && c.b < 80; // the red fit line and its legend swatch
      dark += c.r < 40 && c.g < 40 && c.b < 40;     // axes and text
    }
  EXPECT_GT(colored, 300);
  EXPECT_GT(dark, 1000);
  // Log axes skip non-positive values instead of failing.
  Plot q("Q", "X", "Y");
  q.log_y().add_line({1, 2, 3}, {0.0, -1.0, 1.0}, "", 0);
  EXPECT_NO_THROW(q.render());
  EXPECT_EQ(format_number(0.000123456), "0.000123");
  const Image hm = heat_map({{0, 1}, {2, 3}}, 0, 1, {0.1, 1.0}, true, "W", "T", "A");
  EXPECT_EQ(hm.width(), 720);
}
