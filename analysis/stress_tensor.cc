#include "analysis/stress_tensor.h"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace airgrain::analysis {

bool SamplingVolume::contains(const Vec3& p) const {
  for (int d = 0; d < 3; ++d)
    if (p[d] < lo[d] || p[d] >= hi[d]) return false;
  return true;
}

double SamplingVolume::fraction_inside(const Vec3& a, const Vec3& b) const {
  double t0 = 0, t1 = 1;
  for (int d = 0; d < 3; ++d) {
    const double da = b[d] - a[d];
    if (da == 0) {
      if (a[d] < lo[d] || a[d] > hi[d]) return 0;
      continue;
    }
    double ta = (lo[d] - a[d]) / da, tb = (hi[d] - a[d]) / da;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t1 <= t0) return 0;
  }
  return t1 - t0;
}

StressTensor stress_tensor(const Snapshot& s, const SamplingVolume& v, double density) {
  if (!(v.volume() > 0)) throw std::invalid_argument("stress_tensor: empty sampling volume");
  StressTensor out;
  out.time = s.time;
  out.volume = v.volume();
  const std::vector<double> m = s.masses(density);
  std::vector<std::size_t> inside;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (v.contains(s.position[i])) inside.push_back(i);
  out.n_grains = inside.size();
  for (std::size_t i : inside) out.mean_velocity += s.velocity[i];
  if (!inside.empty()) out.mean_velocity = out.mean_velocity / double(inside.size());
  double two_ke = 0;
  for (std::size_t i : inside) {
    const Vec3 c = s.velocity[i] - out.mean_velocity;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) out.kinetic[a][b] += m[i] * c[a] * c[b];
    two_ke += m[i] * norm2(c);
  }
  if (!inside.empty()) out.granular_temperature = two_ke / (3.0 * double(inside.size()));
  std::set<std::pair<std::int64_t, std::int64_t>> seen; // each pair once: j > i
  if (s.has_contacts)
    for (const Contact& c : s.contacts.contacts) {
      const auto key = c.id_j < 0
                           ? std::make_pair(c.id_i, c.id_j)
                           : std::make_pair(std::min(c.id_i, c.id_j), std::max(c.id_i, c.id_j));
      if (!seen.insert(key).second) continue;
      const auto it = s.row.find(c.id_i);
      if (it == s.row.end()) continue;
      const Vec3 xi = s.position[it->second];
      const double w = v.fraction_inside(xi - c.branch, xi);
      if (w <= 0) continue;
      out.n_contacts += w;
      const Vec3 f = c.fn * c.normal + c.tangential_force; // force on i from j (Eq. 2)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) out.contact[a][b] += w * c.branch[a] * f[b];
    }
  const double inv_v = 1 / out.volume;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      out.kinetic[a][b] *= -inv_v;
      out.contact[a][b] *= -inv_v;
      out.total[a][b] = out.kinetic[a][b] + out.contact[a][b];
    }
  return out;
}

std::pair<int, int> parse_tensor_component(const std::string& name) {
  if (name.size() != 2 || name.find_first_not_of("xyz") != std::string::npos)
    throw std::invalid_argument("tensor component must be two of x, y, z (e.g. xz)");
  return {name[0] - 'x', name[1] - 'x'};
}

} // namespace airgrain::analysis
