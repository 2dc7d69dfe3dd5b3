#pragma once
// An RGB raster with the few drawing primitives the rendered views and plots need, written as PNG
// through libpng.
#include <cstdint>
#include <string>
#include <vector>

namespace airgrain {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class Image {
public:
  Image(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  Rgb& at(int x, int y) { return pixels_[std::size_t(y) * width_ + x]; }
  const Rgb& at(int x, int y) const { return pixels_[std::size_t(y) * width_ + x]; }
  void set(int x, int y, Rgb c) {
    if (x >= 0 && y >= 0 && x < width_ && y < height_) at(x, y) = c;
  }
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);
  void draw_line(double x0, double y0, double x1, double y1, Rgb c);
  // A shaded disc (a sphere lit from the upper left) of radius r pixels centred at (cx, cy).
  void draw_sphere(double cx, double cy, double r, Rgb base);
  // Text in a built-in 5x7 pixel font, scaled by `scale`; unknown characters are skipped.
  void draw_text(int x, int y, const std::string& text, Rgb c, int scale = 1);
  void write_png(const std::string& path) const;

private:
  int width_, height_;
  std::vector<Rgb> pixels_;
};

// Reads an 8-bit grayscale or RGB(A) PNG into gray levels 0..255 (row-major); width/height out.
std::vector<std::uint8_t> read_png_gray(const std::string& path, int& width, int& height);

} // namespace airgrain
