#include "vms_chain/chain_dynamics.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "granular/dem_system.h"
#include "granular/pair_rolling_springs.h"

namespace airgrain::chain {

ChainDynamicsResult run_chain_dynamics(const ChainDynamicsSettings& s) {
  if (s.n_beads < 1 || !(s.overlap > 0) || !(s.overlap < 0.05 * s.diameter) || !(s.dt > 0))
    throw std::invalid_argument(
        "run_chain_dynamics: need n >= 1, 0 < overlap < 0.05 sigma, dt > 0");
  const auto t0 = std::chrono::steady_clock::now();
  DemSettings d;
  d.dt = s.dt;
  d.gravity_on = false;
  d.gravity = {0, 0, 0};
  d.normal_model = NormalModel::hertz;
  d.friction_model = s.friction;
  d.velocity_weakening = s.velocity_weakening;
  d.coulomb = s.coulomb;
  d.grain_material = s.material;
  // modulus_scale multiplies Y* (and G*, keeping nu): E scales the same way.
  d.grain_material.youngs_modulus *= s.modulus_scale;
  d.wall_material = d.grain_material;
  d.rolling_resistance = s.rolling_friction > 0;
  d.rolling_friction = s.rolling_friction;
  DemSystem sys(d);

  const double r = 0.5 * s.diameter, spacing = s.diameter - s.overlap;
  const int n = s.n_beads;
  std::vector<Vec3> x0(n);
  for (int i = 0; i < n; ++i) {
    x0[i] = {(i - 0.5 * (n - 1)) * spacing, 0, 0};
    const std::size_t k = sys.particles.add(i, x0[i], r, s.material.density);
    if (s.lock_rotation) sys.particles.lock_rotation(k);
  }
  const double x_left = x0.front().x - spacing, x_right = x0.back().x + spacing;
  if (s.supports == EndSupport::fixed_beads) {
    // Immobile support beads: an inertia 1e30 times the beads' makes them rigid supports.
    sys.particles.add(n, {x_left, 0, 0}, r, s.material.density * 1e30);
    sys.particles.add(n + 1, {x_right, 0, 0}, r, s.material.density * 1e30);
  } else {
    // Flat walls at the overlap that carries the same Hertz force as a bead pair:
    // (4/3) Y* sqrt(R) d_w^(3/2) = (4/3) Y* sqrt(R/2) d^(3/2)  ->  d_w = d 2^(-1/3).
    const double dw = s.overlap * std::cbrt(0.5);
    sys.walls.push_back(Wall::plane("left support", {x0.front().x - r + dw, 0, 0}, {1, 0, 0}));
    sys.walls.push_back(Wall::plane("right support", {x0.back().x + r - dw, 0, 0}, {-1, 0, 0}));
  }
  const double f_air = s.pressure_difference * M_PI * r * r;
  sys.fluid.resize(sys.particles.n_local());
  for (std::size_t i = 0; i < sys.particles.n_local(); ++i)
    if (sys.particles.id[i] < n)
      sys.fluid.force[i] =
          s.air_forces.empty() ? Vec3{0, f_air, 0} : s.air_forces.at(sys.particles.id[i]);
  // Elastic patch: rolling springs on every bead-bead contact (supports included).
  std::unique_ptr<PairRollingSprings> springs;
  ChainDynamicsResult res;
  if (s.rolling_springs) {
    if (!(s.rolling_stiffness_factor >= 0) || !(s.rolling_limit_coefficient >= 0))
      throw std::invalid_argument("run_chain_dynamics: rolling stiffness factor and limit >= 0");
    const double y_eff = effective_youngs_modulus(d.grain_material, d.grain_material);
    std::vector<RollingSpringPair> pairs;
    RollingSpringPair p;
    p.stiffness = chain_rolling_stiffness(s);
    p.limit_coefficient = s.rolling_limit_coefficient;
    p.e_eff = y_eff;
    for (int i = 0; i + 1 < n; ++i) {
      p.id_i = i, p.id_j = i + 1;
      pairs.push_back(p);
    }
    if (s.supports == EndSupport::fixed_beads) {
      p.id_i = 0, p.id_j = n;
      pairs.push_back(p);
      p.id_i = n - 1, p.id_j = n + 1;
      pairs.push_back(p);
    }
    springs = std::make_unique<PairRollingSprings>(std::move(pairs));
    sys.force_hook = [&springs](DemSystem& ds) { springs->apply(ds); };
    const double a = std::sqrt(0.25 * s.diameter * s.overlap);
    res.rolling_stiffness = p.stiffness;
    res.rolling_limit = s.rolling_limit_coefficient * a * 4.0 / 3.0 * y_eff * a * s.overlap;
  }
  sys.setup();

  res.dt = s.dt;
  {
    const double y_eff = effective_youngs_modulus(d.grain_material, d.grain_material);
    res.initial_contact_force = 4.0 / 3.0 * y_eff * std::sqrt(0.5 * r * s.overlap) * s.overlap;
  }
  // Positions by bead id (the engine may reorder its arrays).
  std::vector<Vec3> x(n + 2);
  auto gather = [&]() {
    for (std::size_t i = 0; i < sys.particles.n_local(); ++i)
      x[sys.particles.id[i]] = sys.particles.x[i];
  };
  auto record = [&]() {
    res.time.push_back(sys.time);
    std::vector<Vec3> u(n);
    for (int i = 0; i < n; ++i) u[i] = x[i] - x0[i];
    res.displacement.push_back(std::move(u));
  };
  // Overlap of contact k (between bead k-1 and bead k; k = 0 and n are the supports).
  auto contact_overlap = [&](int k) {
    if (k > 0 && k < n) return s.diameter - norm(x[k] - x[k - 1]);
    if (s.supports == EndSupport::fixed_beads)
      return k == 0 ? s.diameter - norm(x[0] - x[n]) : s.diameter - norm(x[n + 1] - x[n - 1]);
    double delta;
    Vec3 nrm;
    const Wall& w = sys.walls[k == 0 ? 0 : 1];
    return w.touches(x[k == 0 ? 0 : n - 1], r, delta, nrm) ? delta : -1.0;
  };
  auto any_sliding = [&]() {
    for (const auto& c : sys.neighbors.state)
      if (c.touching() && c.sliding) return true;
    for (const auto& l : sys.wall_lists)
      for (const auto& c : l.state)
        if (c.touching() && c.sliding) return true;
    return false;
  };

  gather();
  record();
  const long long every = std::max<long long>(1, std::llround(s.output_interval / s.dt));
  const long long n_steps = std::llround(s.end_time / s.dt);
  double stop_time = 1e300;
  // The time-dependent air load at time t (linear between the samples).
  const bool load_in_time = !s.air_force_times.empty();
  if (load_in_time && s.air_force_history.size() != s.air_force_times.size())
    throw std::invalid_argument("run_chain_dynamics: air_force_history and air_force_times differ");
  std::size_t k_load = 0;
  auto set_air_load = [&](double t) {
    const std::vector<double>& ts = s.air_force_times;
    while (k_load + 1 < ts.size() && ts[k_load + 1] <= t) ++k_load;
    const double w = k_load + 1 < ts.size() && t > ts[k_load]
                         ? (t - ts[k_load]) / (ts[k_load + 1] - ts[k_load])
                         : 0.0;
    const std::size_t k1 = std::min(k_load + 1, ts.size() - 1);
    for (std::size_t i = 0; i < sys.particles.n_local(); ++i) {
      const int id = sys.particles.id[i];
      if (id >= n) continue;
      const Vec3 a = s.air_force_history[k_load].at(id), b = s.air_force_history[k1].at(id);
      sys.fluid.force[i] = a + w * (b - a);
    }
  };
  for (long long step = 1; step <= n_steps && sys.time < stop_time; ++step) {
    if (load_in_time) set_air_load(sys.time + 0.5 * s.dt); // the load of the step's midpoint
    sys.step();
    gather();
    if (springs && res.rolling_limit_time < 0 && springs->any_limited())
      res.rolling_limit_time = sys.time;
    if (!res.yielded && any_sliding()) {
      res.yielded = true;
      res.yield_time = sys.time;
    }
    if (!res.breached) {
      for (int k = 0; k <= n; ++k)
        if (contact_overlap(k) <= 0) {
          res.breached = true;
          res.chain_lifetime = sys.time;
          res.breach_contact = k;
          if (s.stop_at_breach) stop_time = sys.time + s.after_breach;
          break;
        }
    }
    bool bad = false;
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(x[i].x) || !std::isfinite(x[i].y) || !std::isfinite(x[i].z)) bad = true;
    for (int k = 0; k <= n && !bad; ++k)
      if (contact_overlap(k) > 0.05 * s.diameter) bad = true;
    if (bad) {
      res.unstable = true;
      break;
    }
    if (step % every == 0) record();
    res.steps = step;
  }
  if (res.time.back() < sys.time) record();
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

double chain_time_step_limit(const ChainDynamicsSettings& s) {
  Material m = s.material;
  m.youngs_modulus *= s.modulus_scale;
  const double r = 0.5 * s.diameter;
  const double a = std::sqrt(0.5 * r * s.overlap);
  const double kn = 2.0 * effective_youngs_modulus(m, m) * a;
  const double kt = 8.0 * effective_shear_modulus(m, m) * a;
  const double mass = s.material.density * 4.0 / 3.0 * M_PI * r * r * r;
  double limit = 1.0 / std::sqrt(std::max(kn, 3.5 * kt) / mass);
  if (s.rolling_springs && !s.lock_rotation) {
    const double inertia = 0.4 * mass * r * r;
    const double kr = chain_rolling_stiffness(s);
    if (kr > 0) limit = std::min(limit, 1.0 / std::sqrt(kr / inertia));
  }
  return limit;
}

double chain_rolling_stiffness(const ChainDynamicsSettings& s) {
  Material m = s.material;
  m.youngs_modulus *= s.modulus_scale;
  const double a = std::sqrt(0.25 * s.diameter * s.overlap); // R* = R/2 = sigma/4
  return s.rolling_stiffness_factor * 4.0 / 3.0 * effective_youngs_modulus(m, m) * a * a * a;
}

} // namespace airgrain::chain
