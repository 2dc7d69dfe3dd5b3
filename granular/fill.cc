#include "granular/fill.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace airgrain {

double GrainSizes::max_diameter() const {
  switch (kind) {
  case SizeDistribution::monodisperse:
    return diameter;
  case SizeDistribution::uniform:
    return diameter + spread;
  case SizeDistribution::gaussian:
    return diameter + 2 * spread;
  }
  return diameter;
}

double GrainSizes::mean_volume() const {
  const double c = M_PI / 6.0;
  switch (kind) {
  case SizeDistribution::monodisperse:
    return c * diameter * diameter * diameter;
  case SizeDistribution::uniform: {
    const double a = diameter - spread, b = diameter + spread;
    return c * (std::pow(b, 4) - std::pow(a, 4)) / (4 * (b - a));
  }
  case SizeDistribution::gaussian: {
    // <d^3> = mu^3 + 3 mu s^2 (truncation at 2 s changes it by < 1 %)
    return c * (diameter * diameter * diameter + 3 * diameter * spread * spread);
  }
  }
  return 0;
}

bool FillRegion::contains(const Vec3& x, double r) const {
  const double g = r * (1 + wall_gap);
  if (x.z - g < lo.z || x.z + g > hi.z) return false;
  if (shape == Shape::box)
    return x.x - g >= lo.x && x.x + g <= hi.x && x.y - g >= lo.y && x.y + g <= hi.y;
  const double rho = std::hypot(x.x, x.y);
  if (rho - g < r_inner || rho + g > r_outer) return false;
  if (shape == Shape::sector) {
    const double phi = std::atan2(x.y, x.x);
    if (phi < 0 || phi >= sector_angle) return false;
    // a full radius from each periodic plane, so that grains facing each other across the seam
    // do not overlap
    if (rho * std::sin(phi) < g || rho * std::sin(sector_angle - phi) < g) return false;
  }
  return true;
}

double FillRegion::volume() const {
  const double h = hi.z - lo.z;
  switch (shape) {
  case Shape::box:
    return (hi.x - lo.x) * (hi.y - lo.y) * h;
  case Shape::annulus:
    return M_PI * (r_outer * r_outer - r_inner * r_inner) * h;
  case Shape::sector:
    return 0.5 * sector_angle * (r_outer * r_outer - r_inner * r_inner) * h;
  }
  return 0;
}

FillResult fill_region(DemSystem& sys, const FillRegion& region, const GrainSizes& sizes,
                       double target_fraction, std::uint64_t seed, std::int64_t first_id,
                       std::size_t target_count) {
  if (target_count == 0 && (target_fraction <= 0 || target_fraction >= 0.74))
    throw std::invalid_argument("target solid fraction must lie in (0, 0.74)");
  std::mt19937_64 rng(seed);
  const double v_mean = sizes.mean_volume();
  const double d_max = sizes.max_diameter();
  const std::size_t n_target =
      target_count > 0 ? target_count
                       : std::size_t(std::llround(target_fraction * region.volume() / v_mean));
  if (n_target == 0) throw std::invalid_argument("region too small for one grain");
  // FCC nearest-neighbour spacing for the target fraction, no closer than the largest grain.
  const double frac_for_spacing = target_count > 0 ? 0.55 : target_fraction;
  double s = std::cbrt(std::sqrt(2.0) * v_mean / frac_for_spacing);
  s = std::max(s, d_max * (1 + region.wall_gap));
  const double a = s * std::sqrt(2.0); // cubic cell edge
  const Vec3 basis[4] = {
      {0, 0, 0}, {0.5 * a, 0.5 * a, 0}, {0.5 * a, 0, 0.5 * a}, {0, 0.5 * a, 0.5 * a}};
  // Horizontal extent of the lattice.
  double x0, x1, y0, y1;
  if (region.shape == FillRegion::Shape::box) {
    x0 = region.lo.x;
    x1 = region.hi.x;
    y0 = region.lo.y;
    y1 = region.hi.y;
  } else {
    x0 = y0 = -region.r_outer;
    x1 = y1 = region.r_outer;
  }
  // Radii drawn first; lattice sites taken bottom-up, extending the column as needed.
  std::normal_distribution<double> gauss(sizes.diameter, sizes.spread);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<double> radii(n_target);
  for (double& r : radii) {
    double d = sizes.diameter;
    if (sizes.kind == SizeDistribution::uniform)
      d = sizes.diameter + sizes.spread * uni(rng);
    else if (sizes.kind == SizeDistribution::gaussian) {
      do d = gauss(rng);
      while (std::abs(d - sizes.diameter) > 2 * sizes.spread);
    }
    r = 0.5 * d;
  }
  FillRegion tall = region;
  tall.hi.z = 1e300;
  std::vector<Vec3> sites;
  const double jitter = std::max(0.0, 0.5 * (s - d_max) / std::sqrt(3.0));
  for (int k = 0; sites.size() < n_target; ++k) {
    if (k > 1000000) throw std::invalid_argument("region too small to hold the grains");
    std::vector<Vec3> layer;
    for (int b = 0; b < 4; ++b) {
      const double z = region.lo.z + 0.5 * d_max * (1 + region.wall_gap) + k * a + basis[b].z;
      for (double x = x0 + basis[b].x; x <= x1; x += a)
        for (double y = y0 + basis[b].y; y <= y1; y += a) {
          const Vec3 p{x, y, z};
          if (tall.contains(p, 0.5 * d_max)) layer.push_back(p);
        }
    }
    std::sort(layer.begin(), layer.end(), [](const Vec3& p, const Vec3& q) { return p.z < q.z; });
    for (const Vec3& p : layer) {
      if (sites.size() == n_target) break;
      sites.push_back(p);
    }
    if (k > 0 && layer.empty() && sites.empty())
      throw std::invalid_argument("region too narrow for the grains");
  }
  FillResult res;
  res.lattice_spacing = s;
  double ztop = region.lo.z;
  for (std::size_t i = 0; i < n_target; ++i) {
    const Vec3 jit{jitter * uni(rng), jitter * uni(rng), jitter * uni(rng)};
    Vec3 pos = sites[i] + jit;
    if (!tall.contains(pos, radii[i])) pos = sites[i]; // no jitter into a wall
    sys.particles.add(first_id + std::int64_t(i), pos, radii[i],
                      sys.settings.grain_material.density);
    ztop = std::max(ztop, pos.z + radii[i]);
  }
  res.n_grains = n_target;
  res.fill_height = ztop;
  FillRegion upto = region;
  upto.hi.z = ztop;
  double vs = 0;
  for (double r : radii) vs += 4.0 / 3.0 * M_PI * r * r * r;
  res.solid_fraction = vs / upto.volume();
  return res;
}

double settle(DemSystem& sys, double max_time, double energy_per_grain) {
  const double t0 = sys.time;
  const std::size_t n = sys.particles.n_local();
  const std::int64_t check = 200;
  while (sys.time - t0 < max_time) {
    sys.run(check);
    if ((sys.kinetic_energy() + sys.rotational_energy()) / double(n) < energy_per_grain) break;
  }
  return sys.time - t0;
}

} // namespace airgrain
