#include "granular/pair_rolling_springs.h"

#include <cmath>
#include <stdexcept>

#include "granular/dem_system.h"

namespace airgrain {

PairRollingSprings::PairRollingSprings(std::vector<RollingSpringPair> pairs)
    : pairs_(std::move(pairs)), m_(pairs_.size()), limited_(pairs_.size(), 0),
      index_i_(pairs_.size(), 0), index_j_(pairs_.size(), 0) {
  for (const auto& p : pairs_)
    if (!(p.stiffness >= 0) || p.id_i == p.id_j || !(p.limit >= 0) || !(p.limit_coefficient >= 0) ||
        (p.limit == 0 && p.limit_coefficient > 0 && !(p.e_eff > 0)))
      throw std::invalid_argument("PairRollingSprings: need k_r >= 0, two grains, caps >= 0 and "
                                  "E* > 0 for the Hertz cap");
}

namespace {
std::size_t find_grain(const Particles& p, std::int64_t id, std::size_t guess) {
  if (guess < p.n_local() && p.id[guess] == id) return guess;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    if (p.id[i] == id) return i;
  throw std::runtime_error("PairRollingSprings: grain " + std::to_string(id) + " not present");
}
} // namespace

void PairRollingSprings::apply(DemSystem& sys) {
  // x_i - x_j below is not a minimum image: across a periodic seam the pair would silently lose
  // its spring, so periodic systems are refused
  if (sys.periodic.any())
    throw std::invalid_argument("PairRollingSprings: periodic systems are not supported (the pair "
                                "distance is not taken as a minimum image)");
  Particles& p = sys.particles;
  const double dt = sys.history_step();
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const RollingSpringPair& c = pairs_[k];
    const std::size_t i = index_i_[k] = find_grain(p, c.id_i, index_i_[k]);
    const std::size_t j = index_j_[k] = find_grain(p, c.id_j, index_j_[k]);
    const Vec3 d = p.x[i] - p.x[j];
    const double r = norm(d), rsum = p.radius[i] + p.radius[j];
    const double delta = rsum - r;
    limited_[k] = 0;
    if (!(delta > 0) || !(r > 0)) {
      m_[k] = {};
      continue;
    }
    const Vec3 n = d * (1.0 / r);
    RollingSpringLaw law{c.stiffness, c.limit};
    if (c.limit == 0 && c.limit_coefficient > 0) {
      const double r_eff = p.radius[i] * p.radius[j] / rsum;
      const double a = std::sqrt(r_eff * delta);
      const double fn = 4.0 / 3.0 * c.e_eff * a * delta;
      law.limit = c.limit_coefficient * a * fn;
    }
    bool lim = false;
    const Vec3 m = rolling_spring_step(m_[k], n, p.omega[i] - p.omega[j], dt, law, &lim);
    limited_[k] = lim;
    p.torque[i] += m;
    p.torque[j] -= m;
  }
}

bool PairRollingSprings::any_limited() const {
  for (char l : limited_)
    if (l) return true;
  return false;
}

double PairRollingSprings::stored_energy() const {
  double e = 0;
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pairs_[k].stiffness > 0) e += 0.5 * norm2(m_[k]) / pairs_[k].stiffness;
  return e;
}

} // namespace airgrain
