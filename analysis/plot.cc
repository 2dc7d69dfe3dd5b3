#include "analysis/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace airgrain::analysis {

namespace {
constexpr int margin_left = 84, margin_right = 24, margin_top = 44, margin_bottom = 56;
const Rgb axis_color{0, 0, 0}, grid_color{225, 225, 225}, text_color{20, 20, 20};

struct Axis {
  bool log = false;
  double lo = 0, hi = 1; // in data units
  double tr(double v) const { return log ? std::log10(v) : v; }
  // Pixel coordinate of v between p0 (at lo) and p1 (at hi).
  double to_pixel(double v, double p0, double p1) const {
    return p0 + (tr(v) - tr(lo)) / (tr(hi) - tr(lo)) * (p1 - p0);
  }
  bool usable(double v) const { return std::isfinite(v) && (!log || v > 0); }
};

std::vector<double> ticks(const Axis& a) {
  std::vector<double> t;
  if (a.log) {
    const int k0 = int(std::floor(std::log10(a.lo))), k1 = int(std::ceil(std::log10(a.hi)));
    const bool fine = k1 - k0 <= 2;
    for (int k = k0; k <= k1; ++k)
      for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
        const double v = m * std::pow(10.0, k);
        if (v >= a.lo * (1 - 1e-9) && v <= a.hi * (1 + 1e-9)) t.push_back(v);
      }
    if (k1 - k0 > 8) { // thin to at most ~8 labels
      std::vector<double> thin;
      const int every = (k1 - k0 + 7) / 8;
      for (std::size_t i = 0; i < t.size(); ++i)
        if (int(std::lround(std::log10(t[i]))) % every == 0) thin.push_back(t[i]);
      t = thin;
    }
    return t;
  }
  const double span = a.hi - a.lo;
  const double raw = span / 6, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double v = std::ceil(a.lo / step) * step; v <= a.hi + 1e-9 * span; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

void data_range(const std::vector<PlotSeries>& series, bool use_x, const Axis& a, double& lo,
                double& hi) {
  lo = 1e300;
  hi = -1e300;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double v = use_x ? s.x[i] : s.y[i];
      const double other = use_x ? s.y[i] : s.x[i];
      if (!a.usable(v) || !std::isfinite(other)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (lo > hi) {
    lo = a.log ? 1 : 0;
    hi = a.log ? 10 : 1;
  }
  if (a.log) {
    if (hi <= lo) {
      lo /= 2;
      hi *= 2;
    }
    lo = std::pow(10.0, std::floor(std::log10(lo) * 10) / 10);
    hi = std::pow(10.0, std::ceil(std::log10(hi) * 10) / 10);
  } else {
    if (hi <= lo) {
      const double d = lo == 0 ? 1 : std::abs(lo) * 0.1;
      lo -= d;
      hi += d;
    }
    const double m = 0.05 * (hi - lo);
    lo -= m;
    hi += m;
  }
}

// Liang–Barsky clipping of a segment to the rectangle [x0, x1] × [y0, y1].
bool clip(double& ax, double& ay, double& bx, double& by, double x0, double y0, double x1,
          double y1) {
  double t0 = 0, t1 = 1;
  const double dx = bx - ax, dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy}, q[4] = {ax - x0, x1 - ax, ay - y0, y1 - ay};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0)
      t0 = std::max(t0, r);
    else
      t1 = std::min(t1, r);
    if (t0 > t1) return false;
  }
  const double nax = ax + t0 * dx, nay = ay + t0 * dy;
  bx = ax + t1 * dx;
  by = ay + t1 * dy;
  ax = nax;
  ay = nay;
  return true;
}

int text_width(const std::string& s, int scale) {
  return int(s.size()) * 6 * scale;
}

void draw_frame(Image& img, const Axis& ax, const Axis& ay, int px0, int py0, int px1, int py1,
                const std::string& title, const std::string& xl, const std::string& yl, bool grid) {
  const int w = img.width();
  for (double t : ticks(ax)) {
    const double x = ax.to_pixel(t, px0, px1);
    if (grid) img.draw_line(x, py0, x, py1, grid_color);
    img.draw_line(x, py1, x, py1 + 5, axis_color);
    const std::string s = format_number(t);
    img.draw_text(int(x) - text_width(s, 1) / 2, py1 + 9, s, text_color, 1);
  }
  for (double t : ticks(ay)) {
    const double y = ay.to_pixel(t, py1, py0);
    if (grid) img.draw_line(px0, y, px1, y, grid_color);
    img.draw_line(px0 - 5, y, px0, y, axis_color);
    const std::string s = format_number(t);
    img.draw_text(px0 - 8 - text_width(s, 1), int(y) - 3, s, text_color, 1);
  }
  img.draw_line(px0, py0, px0, py1, axis_color);
  img.draw_line(px0, py1, px1, py1, axis_color);
  img.draw_line(px1, py0, px1, py1, axis_color);
  img.draw_line(px0, py0, px1, py0, axis_color);
  img.draw_text(std::max(2, (w - text_width(title, 2)) / 2), 10, title, text_color, 2);
  img.draw_text((px0 + px1 - text_width(xl, 2)) / 2, py1 + 26, xl, text_color, 2);
  img.draw_text(4, py0 - 14, yl, text_color, 1);
}
} // namespace

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

Rgb plot_color(int i) {
  static const Rgb palette[] = {{31, 119, 180},  {214, 39, 40}, {44, 160, 44}, {255, 127, 14},
                                {148, 103, 189}, {23, 23, 23},  {140, 86, 75}, {23, 190, 207}};
  return palette[((i % 8) + 8) % 8];
}

Plot::Plot(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}
Plot& Plot::log_x(bool on) {
  log_x_ = on;
  return *this;
}
Plot& Plot::log_y(bool on) {
  log_y_ = on;
  return *this;
}
Plot& Plot::x_range(double lo, double hi) {
  fixed_x_ = true;
  x_lo_ = lo;
  x_hi_ = hi;
  return *this;
}
Plot& Plot::y_range(double lo, double hi) {
  fixed_y_ = true;
  y_lo_ = lo;
  y_hi_ = hi;
  return *this;
}
Plot& Plot::add(PlotSeries s) {
  series_.push_back(std::move(s));
  return *this;
}
Plot& Plot::add_line(std::vector<double> x, std::vector<double> y, std::string label, int c) {
  return add(PlotSeries{std::move(x), std::move(y), std::move(label), plot_color(c), true, false});
}
Plot& Plot::add_points(std::vector<double> x, std::vector<double> y, std::string label, int c) {
  return add(PlotSeries{std::move(x), std::move(y), std::move(label), plot_color(c), false, true});
}

Image Plot::render(int width, int height) const {
  if (width < 200 || height < 150) throw std::invalid_argument("Plot: image too small");
  Image img(width, height);
  Axis ax{log_x_}, ay{log_y_};
  if (fixed_x_) {
    ax.lo = x_lo_;
    ax.hi = x_hi_;
  } else {
    data_range(series_, true, ax, ax.lo, ax.hi);
  }
  if (fixed_y_) {
    ay.lo = y_lo_;
    ay.hi = y_hi_;
  } else {
    data_range(series_, false, ay, ay.lo, ay.hi);
  }
  const int px0 = margin_left, py0 = margin_top, px1 = width - margin_right,
            py1 = height - margin_bottom;
  draw_frame(img, ax, ay, px0, py0, px1, py1, title_, x_label_, y_label_, true);
  for (const auto& s : series_) {
    bool have_prev = false;
    double qx = 0, qy = 0;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!ax.usable(s.x[i]) || !ay.usable(s.y[i])) {
        have_prev = false;
        continue;
      }
      const double x = ax.to_pixel(s.x[i], px0, px1), y = ay.to_pixel(s.y[i], py1, py0);
      if (s.lines && have_prev) {
        double a = qx, b = qy, c = x, d = y;
        if (clip(a, b, c, d, px0, py0, px1, py1)) {
          img.draw_line(a, b, c, d, s.color);
          img.draw_line(a, b + 1, c, d + 1, s.color); // 2 px wide
        }
      }
      if (s.markers && x >= px0 && x <= px1 && y >= py0 && y <= py1)
        img.fill_rect(int(x) - 2, int(y) - 2, int(x) + 3, int(y) + 3, s.color);
      qx = x;
      qy = y;
      have_prev = true;
    }
  }
  // Legend, top right inside the frame.
  int ly = py0 + 8;
  std::size_t longest = 0;
  for (const auto& s : series_) longest = std::max(longest, s.label.size());
  const int lx = px1 - 30 - int(longest) * 6 - 8;
  for (const auto& s : series_) {
    if (s.label.empty()) continue;
    img.fill_rect(lx - 4, ly - 3, px1 - 4, ly + 10, Rgb{255, 255, 255});
    if (s.lines) img.fill_rect(lx, ly + 2, lx + 20, ly + 5, s.color);
    if (s.markers) img.fill_rect(lx + 8, ly + 1, lx + 13, ly + 6, s.color);
    img.draw_text(lx + 26, ly, s.label, text_color, 1);
    ly += 14;
  }
  return img;
}

void Plot::write_png(const std::string& path, int width, int height) const {
  render(width, height).write_png(path);
}

Image heat_map(const std::vector<std::vector<double>>& values, double x_lo, double x_hi,
               const std::vector<double>& y_values, bool log_y, const std::string& title,
               const std::string& x_label, const std::string& y_label, int width, int height) {
  if (values.empty() || values[0].empty() || y_values.size() != values.size())
    throw std::invalid_argument("heat_map: needs one y value per row and non-empty rows");
  Image img(width, height);
  Axis ax{false, x_lo, x_hi}, ay{log_y, y_values.front(), y_values.back()};
  if (ay.lo > ay.hi) std::swap(ay.lo, ay.hi);
  if (!(ax.hi > ax.lo) || !(ay.hi > ay.lo) || (log_y && !(ay.lo > 0)))
    throw std::invalid_argument("heat_map: empty or non-positive axis range");
  const int px0 = margin_left, py0 = margin_top, px1 = width - margin_right,
            py1 = height - margin_bottom;
  double mn = 1e300, mx = -1e300;
  for (const auto& r : values)
    for (double v : r)
      if (std::isfinite(v)) {
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
  if (!(mx > mn)) mx = mn + 1;
  const std::size_t rows = values.size(), cols = values[0].size();
  for (int py = py0; py < py1; ++py) {
    // Row whose y value is nearest (in the axis' own scale) to this pixel row.
    const double f = double(py1 - py) / double(py1 - py0);
    const double yv = ay.tr(ay.lo) + f * (ay.tr(ay.hi) - ay.tr(ay.lo));
    std::size_t r = 0;
    double best = 1e300;
    for (std::size_t k = 0; k < rows; ++k) {
      const double d = std::abs(ay.tr(y_values[k]) - yv);
      if (d < best) {
        best = d;
        r = k;
      }
    }
    for (int px = px0; px < px1; ++px) {
      const std::size_t c =
          std::min(cols - 1, std::size_t(double(px - px0) / double(px1 - px0) * double(cols)));
      const double v = values[r][c];
      const double t = std::isfinite(v) ? (v - mn) / (mx - mn) : 0;
      // dark blue → teal → yellow
      const Rgb col{std::uint8_t(30 + 225 * t * t), std::uint8_t(20 + 200 * t),
                    std::uint8_t(90 + 80 * std::sin(M_PI * t) - 60 * t)};
      img.at(px, py) = col;
    }
  }
  draw_frame(img, ax, ay, px0, py0, px1, py1, title, x_label, y_label, false);
  return img;
}

} // namespace airgrain::analysis
