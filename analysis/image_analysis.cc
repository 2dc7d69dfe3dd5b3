#include "analysis/image_analysis.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "analysis/linear_fit.h"
#include "core/image.h"
#include "core/input_error.h"

namespace airgrain::analysis {

GrayImage load_gray_png(const std::string& path) {
  {
    std::ifstream probe(path);
    if (!probe) throw InputError(path, "", "missing or unreadable", "a readable PNG image");
  }
  GrayImage g;
  try {
    const std::vector<std::uint8_t> px = read_png_gray(path, g.width, g.height);
    g.v.assign(px.begin(), px.end());
  } catch (const std::exception& e) {
    throw InputError(path, "", "not a readable PNG (" + std::string(e.what()) + ")",
                     "an 8-bit grayscale or RGB(A) PNG image");
  }
  if (g.width <= 0 || g.height <= 0)
    throw InputError(path, "", "an empty image", "a PNG with at least one pixel");
  return g;
}

namespace {

// van Herk / Gil–Werman running extreme over windows of 2 hw + 1 samples, O(n) per row; samples
// outside [0, n) take `identity` (ignored).
template <class T, class Op>
void running_extreme(const T* in, int n, int hw, Op op, T identity, std::vector<T>& g,
                     std::vector<T>& h, T* out) {
  const int k = 2 * hw + 1, m = n + 2 * hw;
  g.resize(m);
  h.resize(m);
  auto p = [&](int i) { return (i < hw || i >= hw + n) ? identity : in[i - hw]; };
  for (int i = 0; i < m; ++i) g[i] = (i % k == 0) ? p(i) : op(g[i - 1], p(i));
  for (int i = m - 1; i >= 0; --i)
    h[i] = (i == m - 1 || (i + 1) % k == 0) ? p(i) : op(h[i + 1], p(i));
  for (int x = 0; x < n; ++x) out[x] = op(h[x], g[x + 2 * hw]);
}

// Erosion (take_min) or dilation with a disc of radius r: for each row offset dy the running
// extreme over the half-width ⌊√(r² − dy²)⌋, combined over dy.
template <class T>
std::vector<T> morphology(const std::vector<T>& in, int w, int h, int r, bool take_min) {
  if (r <= 0) return in;
  const T identity = take_min ? std::numeric_limits<T>::max() : std::numeric_limits<T>::lowest();
  auto op = [take_min](T a, T b) { return take_min ? std::min(a, b) : std::max(a, b); };
  std::vector<T> out(in.size(), identity), row(std::size_t(w) * h);
  std::vector<T> g, hh;
  for (int dy = -r; dy <= r; ++dy) {
    const int hw = int(std::floor(std::sqrt(double(r * r - dy * dy))));
    for (int y = 0; y < h; ++y)
      running_extreme(&in[std::size_t(y) * w], w, hw, op, identity, g, hh,
                      &row[std::size_t(y) * w]);
    for (int y = 0; y < h; ++y) {
      const int ys = y + dy;
      if (ys < 0 || ys >= h) continue;
      T* o = &out[std::size_t(y) * w];
      const T* s = &row[std::size_t(ys) * w];
      for (int x = 0; x < w; ++x) o[x] = op(o[x], s[x]);
    }
  }
  return out;
}

GrayImage gray_morph(const GrayImage& in, int r, bool take_min) {
  GrayImage o = in;
  o.v = morphology(in.v, in.width, in.height, r, take_min);
  return o;
}
BinaryImage binary_morph(const BinaryImage& in, int r, bool take_min) {
  BinaryImage o = in;
  o.v = morphology(in.v, in.width, in.height, r, take_min);
  return o;
}

double median(std::vector<double> v) {
  const std::size_t k = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

} // namespace

GrayImage erode(const GrayImage& in, int r) {
  return gray_morph(in, r, true);
}
GrayImage dilate(const GrayImage& in, int r) {
  return gray_morph(in, r, false);
}
GrayImage opening(const GrayImage& in, int r) {
  return dilate(erode(in, r), r);
}
BinaryImage erode(const BinaryImage& in, int r) {
  return binary_morph(in, r, true);
}
BinaryImage dilate(const BinaryImage& in, int r) {
  return binary_morph(in, r, false);
}
BinaryImage closing(const BinaryImage& in, int r) {
  return erode(dilate(in, r), r);
}

double otsu_threshold(const GrayImage& in) {
  if (in.v.empty()) throw std::invalid_argument("otsu_threshold: empty image");
  const auto [mn, mx] = std::minmax_element(in.v.begin(), in.v.end());
  const double lo = *mn, hi = *mx;
  if (!(hi > lo)) return hi;
  const int nb = 256;
  std::vector<double> hist(nb, 0.0);
  for (float v : in.v) hist[std::min(nb - 1, int((v - lo) / (hi - lo) * nb))] += 1;
  const double total = double(in.v.size());
  double sum_all = 0;
  for (int b = 0; b < nb; ++b) sum_all += b * hist[b];
  double w0 = 0, sum0 = 0, best = -1;
  int best_b = 0;
  for (int b = 0; b < nb - 1; ++b) {
    w0 += hist[b];
    sum0 += b * hist[b];
    const double w1 = total - w0;
    if (w0 == 0 || w1 == 0) continue;
    const double m0 = sum0 / w0, m1 = (sum_all - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      best_b = b;
    }
  }
  return lo + (hi - lo) * double(best_b + 1) / nb; // upper edge of the last class-0 bin
}

Components connected_components(const BinaryImage& in, std::uint8_t value, bool eight) {
  const int w = in.width, h = in.height;
  Components c;
  c.label.assign(in.v.size(), -1);
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < in.v.size(); ++start) {
    if (in.v[start] != value || c.label[start] >= 0) continue;
    const int lab = int(c.area.size());
    c.area.push_back(0);
    c.touches_top.push_back(false);
    c.touches_border.push_back(false);
    stack.push_back(start);
    c.label[start] = lab;
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      ++c.area[lab];
      const int x = int(p % w), y = int(p / w);
      if (y == 0) c.touches_top[lab] = true;
      if (x == 0 || y == 0 || x == w - 1 || y == h - 1) c.touches_border[lab] = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || (!eight && dx != 0 && dy != 0)) continue;
          const int xn = x + dx, yn = y + dy;
          if (xn < 0 || yn < 0 || xn >= w || yn >= h) continue;
          const std::size_t q = std::size_t(yn) * w + xn;
          if (in.v[q] == value && c.label[q] < 0) {
            c.label[q] = lab;
            stack.push_back(q);
          }
        }
    }
  }
  return c;
}

double tilt_angle(double hh, double hl, double r0, double t) {
  return std::atan((hh - hl) / (2 * (r0 + t)));
}

double normalized_void_area(double s, double h0, double c) {
  return s / (h0 * c);
}

double void_area_eq11(double g) {
  return -5.26e2 * std::exp(-0.04 / g) - 5e2 * std::exp(-0.02 / g) + 1.82e1 * g - 4.03 * g * g * g +
         1.08 * g * g * g * g;
}

BedImageAnalysis analyze_bed_image(const GrayImage& image, const BedImageOptions& o) {
  if (image.width < 3 || image.height < 3 ||
      image.v.size() != std::size_t(image.width) * std::size_t(image.height))
    throw std::invalid_argument("analyze_bed_image: image smaller than 3 × 3 or inconsistent");
  const int w = image.width, h = image.height;
  BedImageAnalysis a;
  a.width = w;
  a.height = h;
  a.pixel_size = o.pixel_size > 0 ? o.pixel_size : 2 * (o.inner_radius + o.gap) / w;
  // 1–2: grains bright; top-hat against the opened background.
  GrayImage g = image;
  if (!o.grains_bright)
    for (float& v : g.v) v = 255.0f - v;
  const GrayImage background = opening(g, o.background_radius);
  GrayImage top_hat = g;
  for (std::size_t i = 0; i < g.v.size(); ++i) top_hat.v[i] = g.v[i] - background.v[i];
  // 3: Otsu.
  a.threshold = otsu_threshold(top_hat);
  a.grains = BinaryImage{w, h, std::vector<std::uint8_t>(g.v.size(), 0)};
  for (std::size_t i = 0; i < g.v.size(); ++i) a.grains.v[i] = top_hat.v[i] > a.threshold;
  // 4: solid bed.
  const BinaryImage closed = closing(a.grains, o.closing_radius);
  // 5: air (background touching the top edge) and voids.
  const Components bg = connected_components(closed, 0, false);
  a.bed = BinaryImage{w, h, std::vector<std::uint8_t>(g.v.size(), 1)};
  a.voids = BinaryImage{w, h, std::vector<std::uint8_t>(g.v.size(), 0)};
  std::vector<int> kind(bg.area.size(), 0); // 0 bed (too small), 1 air/outside, 2 void
  for (std::size_t l = 0; l < bg.area.size(); ++l) {
    if (bg.touches_top[l] || (bg.touches_border[l] && !o.voids_at_border))
      kind[l] = 1;
    else if (bg.area[l] >= std::max<std::size_t>(1, o.min_void_pixels))
      kind[l] = 2;
  }
  const double px_area = a.pixel_size * a.pixel_size;
  for (std::size_t l = 0; l < bg.area.size(); ++l)
    if (kind[l] == 2) a.void_areas.push_back(double(bg.area[l]) * px_area);
  for (std::size_t i = 0; i < g.v.size(); ++i) {
    const int lab = bg.label[i];
    if (lab < 0) continue;
    if (kind[lab] == 1) a.bed.v[i] = 0;
    if (kind[lab] == 2) a.voids.v[i] = 1;
  }
  for (std::size_t i = 0; i < g.v.size(); ++i) {
    a.bed_pixels += a.bed.v[i];
    a.void_pixels += a.voids.v[i];
  }
  a.void_fraction = a.bed_pixels ? double(a.void_pixels) / double(a.bed_pixels) : 0.0;
  a.void_area = double(a.void_pixels) * px_area;
  const double c = o.circumference > 0 ? o.circumference : w * a.pixel_size;
  a.normalized_void_area = normalized_void_area(a.void_area, o.fill_height, c);
  const Components clusters = connected_components(a.grains, 1, true);
  for (std::size_t area : clusters.area) a.grain_cluster_areas.push_back(double(area) * px_area);
  // Free surface: the topmost bed pixel of each column, smoothed by a running median.
  std::vector<double> raw(w, 0.0);
  for (int x = 0; x < w; ++x)
    for (int y = 0; y < h; ++y)
      if (a.bed.at(x, y)) {
        raw[x] = double(h - y) * a.pixel_size;
        break;
      }
  int win = o.surface_window > 0 ? o.surface_window : std::max(3, w / 50);
  if (win % 2 == 0) ++win;
  a.surface_height.resize(w);
  for (int x = 0; x < w; ++x) {
    const int x0 = std::max(0, x - win / 2), x1 = std::min(w - 1, x + win / 2);
    a.surface_height[x] = median(std::vector<double>(raw.begin() + x0, raw.begin() + x1 + 1));
  }
  // H_h and H_l: the least-squares line through the raw profile, read at the two image edges
  // (the two walls of the front view); a heap slope is what the tilt angle measures.
  std::vector<double> xs, hs;
  for (int x = 0; x < w; ++x)
    if (raw[x] > 0) {
      xs.push_back((x + 0.5) * a.pixel_size);
      hs.push_back(raw[x]);
    }
  if (xs.size() >= 2) {
    const LinearFit line = fit_line(xs, hs);
    const double left = line.intercept, right = line.intercept + line.slope * w * a.pixel_size;
    a.height_high = std::max(left, right);
    a.height_low = std::min(left, right);
  }
  a.tilt_angle = o.tilt_span > 0 ? std::atan((a.height_high - a.height_low) / o.tilt_span)
                                 : tilt_angle(a.height_high, a.height_low, o.inner_radius, o.gap);
  return a;
}

} // namespace airgrain::analysis
