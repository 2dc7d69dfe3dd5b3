#include "coupled/front_view.h"

#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace airgrain {

Image render_front_view(const CellScene& sc, const CellParameters& p, double time,
                        const FrontViewOptions& opt, FrontViewFrame* frame) {
  const DemSystem& sys = *sc.system;
  const Particles& g = sys.particles;
  const std::size_t n = g.n_local();
  const double R0 = p.inner_radius, R1 = p.inner_radius + p.gap;
  // Horizontal coordinate u, depth (larger = nearer the viewer), for each grain.
  std::vector<double> u(n), z(n), depth(n);
  std::vector<char> visible(n, 1);
  double u0, u1;
  switch (p.geometry) {
  case CellGeometry::annulus:
    u0 = -R1;
    u1 = R1;
    for (std::size_t i = 0; i < n; ++i) {
      u[i] = g.x[i].x;
      depth[i] = -g.x[i].y;
      visible[i] = g.x[i].y < 0;
    }
    break;
  case CellGeometry::sector: {
    const double rm = 0.5 * (R0 + R1);
    u0 = 0;
    u1 = rm * p.sector_angle_deg * M_PI / 180.0;
    for (std::size_t i = 0; i < n; ++i) {
      u[i] = rm * std::atan2(g.x[i].y, g.x[i].x);
      depth[i] = std::hypot(g.x[i].x, g.x[i].y);
    }
    break;
  }
  default:
    u0 = 0;
    u1 = p.slab_length;
    for (std::size_t i = 0; i < n; ++i) {
      u[i] = g.x[i].x;
      depth[i] = g.x[i].y;
    }
  }
  for (std::size_t i = 0; i < n; ++i) z[i] = cell_frame_z(sc, g.x[i].z, time);
  // up to the highest grain (thrown grains stay in the picture), at least twice the fill height
  double zmax = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (visible[i] && std::isfinite(z[i])) zmax = std::max(zmax, z[i] + 3 * g.radius[i]);
  const double ztop =
      opt.z_top > 0 ? opt.z_top : std::min(p.inner_height, std::max(2.0 * p.fill_height, zmax));
  const double zbot = -0.04 * ztop;
  const int W = opt.width;
  const double scale = W / (u1 - u0);
  const int H = std::max(32, int(std::ceil((ztop - zbot) * scale)));
  if (frame) *frame = FrontViewFrame{1.0 / scale, u1 - u0, ztop - H / scale};
  Image img(W, H, Rgb{18, 18, 24});
  auto px = [&](double uu) { return (uu - u0) * scale; };
  auto py = [&](double zz) { return (ztop - zz) * scale; };
  // floor and the top of the outer cylinder
  if (opt.decorations) img.fill_rect(0, int(py(0)), W, H, Rgb{70, 70, 80});
  if (opt.decorations && p.outer_height < ztop) {
    const int y = int(py(p.outer_height));
    img.fill_rect(0, y, W, y + 2, Rgb{120, 120, 140});
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
  double dmin = 1e300, dmax = -1e300;
  for (std::size_t i = 0; i < n; ++i)
    if (visible[i]) {
      dmin = std::min(dmin, depth[i]);
      dmax = std::max(dmax, depth[i]);
    }
  for (std::size_t k : order) {
    if (!visible[k]) continue;
    // nearer grains brighter (seen through the outer wall), farther ones dimmer
    const double s = dmax > dmin ? 0.55 + 0.45 * (depth[k] - dmin) / (dmax - dmin) : 1.0;
    const Rgb base{std::uint8_t(205 * s), std::uint8_t(215 * s), std::uint8_t(230 * s)};
    img.draw_sphere(px(u[k]), py(z[k]), std::max(0.8, g.radius[k] * scale), base);
  }
  if (opt.decorations && !opt.label.empty())
    img.draw_text(8, 8, opt.label, Rgb{255, 220, 120}, std::max(1, W / 500));
  return img;
}

void write_front_view(const CellScene& sc, const CellParameters& p, double time,
                      const FrontViewOptions& opt, const std::string& png_path) {
  render_front_view(sc, p, time, opt).write_png(png_path);
}

} // namespace airgrain
