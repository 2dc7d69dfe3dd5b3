#include "granular/periodic.h"

#include <cmath>

namespace airgrain {

Vec3 PeriodicBoundaries::rotate(const Vec3& v, int m) const {
  if (m == 0) return v;
  const double a = m * sector_angle, c = std::cos(a), s = std::sin(a);
  return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}

Vec3 PeriodicBoundaries::apply_position(std::int32_t code, const Vec3& x) const {
  int sx, sy, sz, m;
  decode(code, sx, sy, sz, m);
  Vec3 r = rotate(x, m);
  r.x += sx * (hi.x - lo.x);
  r.y += sy * (hi.y - lo.y);
  r.z += sz * (hi.z - lo.z);
  return r;
}

Vec3 PeriodicBoundaries::apply_vector(std::int32_t code, const Vec3& v) const {
  return rotate(v, rotation_count(code));
}

Vec3 PeriodicBoundaries::inverse_vector(std::int32_t code, const Vec3& v) const {
  return rotate(v, -rotation_count(code));
}

void PeriodicBoundaries::wrap(Particles& p, std::vector<std::int8_t>& wraps) const {
  const std::size_t n = p.n_local();
  wraps.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      if (!periodic[d]) continue;
      const double L = hi[d] - lo[d];
      double& x = p.x[i][d];
      if (!std::isfinite(x)) continue; // left for the watchdog to report
      if (x < lo[d] || x >= hi[d]) x -= L * std::floor((x - lo[d]) / L);
      if (x >= hi[d]) x -= L; // round-off at the upper edge
    }
    if (rotational) {
      const double phi = std::atan2(p.x[i].y, p.x[i].x);
      int m = 0;
      if (phi < 0)
        m = 1;
      else if (phi >= sector_angle)
        m = -1;
      if (m != 0) {
        p.x[i] = rotate(p.x[i], m);
        p.v[i] = rotate(p.v[i], m);
        p.omega[i] = rotate(p.omega[i], m);
        wraps[i] = static_cast<std::int8_t>(m);
      }
    }
  }
}

void PeriodicBoundaries::make_ghosts(Particles& p, double cutoff) const {
  p.clear_ghosts();
  // Dimension by dimension, images of owned grains and of the ghosts made so far (corners).
  for (int d = 0; d < 3; ++d) {
    if (!periodic[d]) continue;
    const std::size_t n = p.n_total();
    for (std::size_t i = 0; i < n; ++i) {
      const bool is_ghost = i >= p.n_local();
      const std::size_t owner = is_ghost ? p.ghost_owner[i - p.n_local()] : i;
      int s[3] = {0, 0, 0}, m = 0;
      if (is_ghost) decode(p.ghost_transform[i - p.n_local()], s[0], s[1], s[2], m);
      const Vec3 xi = p.x[i];
      for (int dir : {+1, -1}) {
        const bool near = dir > 0 ? xi[d] < lo[d] + cutoff : xi[d] >= hi[d] - cutoff;
        if (!near) continue;
        int t[3] = {s[0], s[1], s[2]};
        t[d] += dir;
        const std::int32_t code = encode(t[0], t[1], t[2], m);
        p.add_ghost(owner, code, apply_position(code, p.x[owner]), apply_vector(code, p.v[owner]),
                    apply_vector(code, p.omega[owner]));
      }
    }
  }
  if (rotational) {
    const std::size_t n = p.n_total();
    for (std::size_t i = 0; i < n; ++i) {
      if (i >= p.n_local()) continue; // sectors are combined with no other periodicity
      const double rho = std::hypot(p.x[i].x, p.x[i].y);
      const double phi = std::atan2(p.x[i].y, p.x[i].x);
      if (rho * std::sin(phi) < cutoff) { // near the plane phi = 0: image at phi + Theta
        const std::int32_t code = encode(0, 0, 0, +1);
        p.add_ghost(i, code, apply_position(code, p.x[i]), apply_vector(code, p.v[i]),
                    apply_vector(code, p.omega[i]));
      }
      if (rho * std::sin(sector_angle - phi) < cutoff) { // near phi = Theta: image at phi - Theta
        const std::int32_t code = encode(0, 0, 0, -1);
        p.add_ghost(i, code, apply_position(code, p.x[i]), apply_vector(code, p.v[i]),
                    apply_vector(code, p.omega[i]));
      }
    }
  }
}

void PeriodicBoundaries::update_ghosts(Particles& p) const {
  const std::size_t nl = p.n_local();
  for (std::size_t g = nl; g < p.n_total(); ++g) {
    const std::size_t o = p.ghost_owner[g - nl];
    const std::int32_t c = p.ghost_transform[g - nl];
    p.x[g] = apply_position(c, p.x[o]);
    p.v[g] = apply_vector(c, p.v[o]);
    p.omega[g] = apply_vector(c, p.omega[o]);
  }
}

void PeriodicBoundaries::fold_ghost_forces(Particles& p) const {
  const std::size_t nl = p.n_local();
  for (std::size_t g = nl; g < p.n_total(); ++g) {
    const std::size_t o = p.ghost_owner[g - nl];
    const std::int32_t c = p.ghost_transform[g - nl];
    p.f[o] += inverse_vector(c, p.f[g]);
    p.torque[o] += inverse_vector(c, p.torque[g]);
    p.f[g] = {};
    p.torque[g] = {};
  }
}

} // namespace airgrain
