#include "analysis/box_counting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace airgrain::analysis {

namespace {
void finish(BoxCount& b) {
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < b.sizes.size(); ++i) {
    lx.push_back(std::log(1 / b.sizes[i]));
    ly.push_back(std::log(b.counts[i]));
  }
  if (lx.size() < 2)
    throw std::invalid_argument("box counting: the scaling range holds fewer than two sides");
  b.fit = fit_line(lx, ly);
  b.dimension = b.fit.slope;
  b.dimension_error = b.fit.slope_error;
  b.fit_min = b.sizes.front();
  b.fit_max = b.sizes.back();
  b.n_fit = b.sizes.size();
}

void check_ratio(double ratio) {
  if (!(ratio > 1)) throw std::invalid_argument("box counting: ratio must be > 1");
}
} // namespace

BoxCount box_count_image(const std::vector<std::uint8_t>& mask, int w, int h,
                         const BoxCountOptions& opt) {
  check_ratio(opt.ratio);
  if (w <= 0 || h <= 0 || mask.size() != std::size_t(w) * std::size_t(h))
    throw std::invalid_argument("box counting: mask size does not match width × height");
  std::vector<std::pair<int, int>> on;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (mask[std::size_t(y) * w + x]) on.emplace_back(x, y);
  if (on.empty()) throw std::invalid_argument("box counting: the image holds no set pixel");
  const double r_min = opt.min_size > 0 ? opt.min_size : 1.0;
  const double r_max = opt.max_size > 0 ? opt.max_size : double(std::min(w, h)) / 8;
  BoxCount b;
  int previous = 0;
  for (int k = 0; k < 64; ++k) {
    const double r = r_min * std::pow(opt.ratio, k);
    if (r > r_max * (1 + 1e-9)) break;
    const int s = int(std::lround(r));
    if (s < 1 || s == previous) continue;
    previous = s;
    const int nx = (w + s - 1) / s + 1, ny = (h + s - 1) / s + 1;
    std::vector<std::uint8_t> box(std::size_t(nx) * ny);
    std::size_t best = on.size() + 1;
    const int n_off = std::max(1, std::min(opt.grid_offsets, s));
    for (int ox = 0; ox < n_off; ++ox)
      for (int oy = 0; oy < n_off; ++oy) {
        const int sx = ox * s / n_off, sy = oy * s / n_off;
        std::fill(box.begin(), box.end(), 0);
        std::size_t count = 0;
        for (const auto& [x, y] : on) {
          std::uint8_t& m = box[std::size_t((y + sy) / s) * nx + (x + sx) / s];
          if (!m) {
            m = 1;
            ++count;
          }
        }
        best = std::min(best, count);
      }
    b.sizes.push_back(s);
    b.counts.push_back(double(best));
  }
  finish(b);
  return b;
}

BoxCount box_count_points(const std::vector<Vec3>& points, int dimension,
                          const BoxCountOptions& opt) {
  check_ratio(opt.ratio);
  if (dimension != 2 && dimension != 3)
    throw std::invalid_argument("box counting: dimension must be 2 or 3");
  if (points.size() < 2) throw std::invalid_argument("box counting: needs at least two points");
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  double extent = 0;
  for (int d = 0; d < dimension; ++d) extent = std::max(extent, hi[d] - lo[d]);
  if (!(extent > 0)) throw std::invalid_argument("box counting: all points coincide");
  const Vec3 origin = opt.has_origin ? opt.origin : lo;
  const int n_off = std::max(1, opt.grid_offsets);
  auto count_at = [&](double r) {
    std::unordered_set<std::uint64_t> boxes;
    boxes.reserve(points.size());
    std::size_t best = points.size() + 1;
    const int n_shifts = dimension == 2 ? n_off * n_off : n_off * n_off * n_off;
    for (int shift = 0; shift < n_shifts; ++shift) {
      const int o[3] = {shift % n_off, (shift / n_off) % n_off, shift / (n_off * n_off)};
      boxes.clear();
      for (const Vec3& p : points) {
        std::uint64_t key = 0;
        for (int d = 0; d < dimension; ++d) {
          const double x = (p[d] - origin[d]) / r + double(o[d]) / n_off;
          const long long i = (long long)std::floor(x);
          key = key * 2097152u + std::uint64_t(i + 1048576) % 2097152u; // 21 bits per axis
        }
        boxes.insert(key);
      }
      best = std::min(best, boxes.size());
    }
    return double(best);
  };
  // Default top: extent/8, or for small sets with a given bottom at least three sides below half
  // the extent.
  const double r_max =
      opt.max_size > 0
          ? opt.max_size
          : std::max(extent / 8, opt.min_size > 0 ? std::min(extent / 2, opt.min_size * opt.ratio *
                                                                             opt.ratio * 1.0001)
                                                  : 0.0);
  BoxCount b;
  if (opt.min_size > 0) {
    for (int k = 0; k < 64; ++k) {
      const double r = opt.min_size * std::pow(opt.ratio, k);
      if (r > r_max * (1 + 1e-9)) break;
      b.sizes.push_back(r);
      b.counts.push_back(count_at(r));
    }
  } else {
    const double saturated = 0.1 * double(points.size());
    for (int k = 0; k < 40; ++k) {
      const double r = r_max / std::pow(opt.ratio, k);
      const double n = count_at(r);
      b.sizes.insert(b.sizes.begin(), r);
      b.counts.insert(b.counts.begin(), n);
      if (n >= saturated) break;
    }
  }
  finish(b);
  return b;
}

std::vector<Vec3> project_points(const std::vector<Vec3>& points, const char* plane) {
  const std::string p(plane ? plane : "");
  if (p.size() != 2 || p.find_first_not_of("xyz") != std::string::npos || p[0] == p[1])
    throw std::invalid_argument("project_points: plane must be xy, xz or yz");
  const int a = p[0] - 'x', c = p[1] - 'x';
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (const Vec3& q : points) out.emplace_back(q[a], q[c], 0.0);
  return out;
}

} // namespace airgrain::analysis
