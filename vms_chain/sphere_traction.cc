#include "vms_chain/sphere_traction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace airgrain::chain {

namespace {
std::array<double, 3> unit(const std::array<double, 3>& d) {
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(n > 0) || !std::isfinite(n))
    throw std::invalid_argument("SphereTraction: a sample direction is zero or not finite");
  return {d[0] / n, d[1] / n, d[2] / n};
}
} // namespace

SphereTraction::SphereTraction(const std::vector<std::array<double, 3>>& directions,
                               const std::vector<std::array<double, 3>>& tractions, bool mirror_z,
                               unsigned neighbours)
    : neighbours_(neighbours) {
  if (directions.empty() || directions.size() != tractions.size())
    throw std::invalid_argument("SphereTraction: needs samples, one traction per direction");
  if (neighbours == 0) throw std::invalid_argument("SphereTraction: neighbours must be >= 1");
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const auto d = unit(directions[i]);
    const auto& t = tractions[i];
    if (!std::isfinite(t[0]) || !std::isfinite(t[1]) || !std::isfinite(t[2]))
      throw std::invalid_argument("SphereTraction: a sample traction is not finite");
    directions_.push_back(d);
    tractions_.push_back(t);
    if (mirror_z) {
      directions_.push_back({d[0], d[1], -d[2]});
      tractions_.push_back({t[0], t[1], -t[2]});
    }
  }
}

std::array<double, 3> SphereTraction::operator()(const std::array<double, 3>& direction) const {
  const auto n = unit(direction);
  const unsigned k = std::min<std::size_t>(neighbours_, directions_.size());
  // the k nearest (squared chord distance, sample index), ascending, by insertion
  std::vector<std::pair<double, std::size_t>> near(k, {std::numeric_limits<double>::max(), 0});
  for (std::size_t j = 0; j < directions_.size(); ++j) {
    const auto& d = directions_[j];
    const double d2 = (d[0] - n[0]) * (d[0] - n[0]) + (d[1] - n[1]) * (d[1] - n[1]) +
                      (d[2] - n[2]) * (d[2] - n[2]);
    if (d2 >= near.back().first) continue;
    unsigned i = k - 1;
    for (; i > 0 && near[i - 1].first > d2; --i) near[i] = near[i - 1];
    near[i] = {d2, j};
  }
  std::array<double, 3> t{0, 0, 0};
  double wsum = 0;
  for (const auto& [d2, j] : near) {
    const double w = 1 / (d2 + 1e-18);
    for (unsigned c = 0; c < 3; ++c) t[c] += w * tractions_[j][c];
    wsum += w;
  }
  for (double& c : t) c /= wsum;
  return t;
}

} // namespace airgrain::chain
