// Image: the drawing primitives touch the pixels they should, and write_png / read_png_gray
// reproduce the picture (gray levels exactly; colours as luminance).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include "core/constants.h"
#include "core/image.h"

using namespace airgrain;
namespace fs = std::filesystem;

namespace {
class Png : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("airgrain_core_image_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

bool same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
int count(const Image& im, Rgb c) {
  int n = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) n += same(im.at(x, y), c);
  return n;
}
const Rgb white{255, 255, 255}, black{0, 0, 0};
} // namespace

TEST_F(Png, GrayPatternRoundTripsExactly) {
  const int w = 67, h = 45; // odd sizes: no row padding assumptions
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto v = std::uint8_t((3 * x + 7 * y + x * y) % 256);
      im.at(x, y) = Rgb{v, v, v};
    }
  im.write_png(file("gray.png"));
  int rw = 0, rh = 0;
  const auto g = read_png_gray(file("gray.png"), rw, rh);
  ASSERT_EQ(rw, w);
  ASSERT_EQ(rh, h);
  ASSERT_EQ(g.size(), std::size_t(w) * h);
  int wrong = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) wrong += g[std::size_t(y) * w + x] != im.at(x, y).r;
  EXPECT_EQ(wrong, 0) << "r = g = b reads back as that level";
}

TEST_F(Png, ColoursReadBackAsLuminance) {
  Image im(3, 1);
  im.at(0, 0) = Rgb{255, 0, 0};
  im.at(1, 0) = Rgb{0, 255, 0};
  im.at(2, 0) = Rgb{0, 0, 255};
  im.write_png(file("rgb.png"));
  int w = 0, h = 0;
  const auto g = read_png_gray(file("rgb.png"), w, h);
  ASSERT_EQ(g.size(), 3u);
  // Rec. 709 luminance 0.2126 R + 0.7152 G + 0.0722 B; libpng's 15-bit fixed-point weights and
  // rounding allow one gray level.
  EXPECT_NEAR(g[0], 0.2126 * 255, 1.0);
  EXPECT_NEAR(g[1], 0.7152 * 255, 1.0);
  EXPECT_NEAR(g[2], 0.0722 * 255, 1.0);
}

TEST_F(Png, ReadingSomethingElseThrows) {
  int w = 0, h = 0;
  EXPECT_THROW(read_png_gray(file("missing.png"), w, h), std::runtime_error);
  std::FILE* f = std::fopen(file("text.png").c_str(), "w");
  std::fputs("this is not a PNG file at all", f);
  std::fclose(f);
  EXPECT_THROW(read_png_gray(file("text.png"), w, h), std::runtime_error);
  EXPECT_THROW(Image(2, 2).write_png(file("no/dir.png")), std::runtime_error);
}

TEST(Image, FillRectIsHalfOpenAndClipped) {
  Image im(10, 8, white);
  EXPECT_TRUE(same(im.at(9, 7), white)) << "background";
  im.fill_rect(2, 3, 5, 4, black); // x in [2,5), y in [3,4)
  EXPECT_EQ(count(im, black), 3);
  EXPECT_TRUE(same(im.at(2, 3), black));
  EXPECT_TRUE(same(im.at(4, 3), black));
  EXPECT_TRUE(same(im.at(5, 3), white));
  im.fill_rect(-5, -5, 100, 100, black);
  EXPECT_EQ(count(im, black), 80);
  im.set(-1, 0, white); // outside: ignored
  im.set(10, 0, white);
  im.set(0, 8, white);
  EXPECT_EQ(count(im, black), 80);
}

TEST(Image, LinesReachBothEndsAndAreConnected) {
  Image im(20, 20, white);
  im.draw_line(1, 2, 17, 9, black);
  EXPECT_TRUE(same(im.at(1, 2), black));
  EXPECT_TRUE(same(im.at(17, 9), black));
  // One pixel per column along the major axis: 17 columns, none missing.
  for (int x = 1; x <= 17; ++x) {
    int n = 0;
    for (int y = 0; y < 20; ++y) n += same(im.at(x, y), black);
    EXPECT_GE(n, 1) << "column " << x;
  }
  im.draw_line(-10, -10, 30, 30, black); // clipped, no crash
  EXPECT_TRUE(same(im.at(19, 19), black));
}

TEST(Image, SphereFillsItsDiscAndIsLitFromTheUpperLeft) {
  Image im(64, 64, black);
  const double r = 20, cx = 32, cy = 32;
  im.draw_sphere(cx, cy, r, Rgb{200, 100, 50});
  const int filled = 64 * 64 - count(im, black);
  // Pixel centres inside the circle: pi r^2 up to the perimeter's pixels (2 pi r).
  EXPECT_NEAR(filled, constants::pi * r * r, 2 * constants::pi * r);
  EXPECT_TRUE(same(im.at(1, 1), black)) << "outside the disc untouched";
  const Rgb lit = im.at(int(cx - r / 2), int(cy - r / 2)), dark = im.at(int(cx + r / 2), int(cy + r / 2));
  EXPECT_GT(lit.r, dark.r);
  EXPECT_GT(lit.g, dark.g);
  Image off(8, 8, black);
  off.draw_sphere(-50, -50, 10, white); // entirely outside: nothing drawn, no crash
  EXPECT_EQ(count(off, black), 64);
}

TEST(Image, TextDrawsItsGlyphs) {
  Image im(40, 20, white);
  im.draw_text(1, 1, "A", black);
  // 'A' in the 5x7 font: rows 01110 10001 10001 11111 10001 10001 10001 = 18 pixels.
  EXPECT_EQ(count(im, black), 18);
  EXPECT_TRUE(same(im.at(1 + 1, 1), black));  // top row 01110
  EXPECT_TRUE(same(im.at(1 + 0, 1), white));
  EXPECT_TRUE(same(im.at(1 + 4, 1 + 3), black)); // crossbar 11111

  Image scaled(40, 20, white);
  scaled.draw_text(0, 0, "a", black, 2); // lower case maps to the capitals
  EXPECT_EQ(count(scaled, black), 18 * 4);

  Image skipped(40, 20, white);
  skipped.draw_text(0, 0, "~A", black); // '~' is not in the font: skipped, but its cell advances
  EXPECT_EQ(count(skipped, black), 18);
  EXPECT_TRUE(same(skipped.at(6 + 1, 0), black));
  EXPECT_TRUE(same(skipped.at(1, 0), white));

  Image clipped(8, 4, white);
  clipped.draw_text(5, 2, "T = 0.5 S", black, 3); // mostly outside: clipped, no crash
  EXPECT_GT(count(clipped, black), 0);
}
