#include "meshfree/assembly.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace airgrain::meshfree {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

AirGrainAssembly::AirGrainAssembly(DemSystem& dem, const AssemblySettings& s)
    : AirGrainAssembly(dem, s, nullptr) {}

AirGrainAssembly::AirGrainAssembly(DemSystem& dem, const AssemblySettings& s,
                                   const AirCheckpoint& from)
    : AirGrainAssembly(dem, s, &from) {}

AirGrainAssembly::AirGrainAssembly(DemSystem& dem, const AssemblySettings& s,
                                   const AirCheckpoint* from)
    : dem_(dem), settings_(s) {
  const std::size_t n = dem.particles.n_local();
  radius_by_id_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id = dem.particles.id[i];
    if (id < 0 || std::size_t(id) >= n)
      throw std::invalid_argument("AirGrainAssembly: grain ids must be 0..n-1");
    if (dem.particles.x[i].y != 0)
      throw std::invalid_argument("AirGrainAssembly: grain centres must lie in the plane y = 0");
    radius_by_id_[id] = dem.particles.radius[i];
  }
  auto& cs = settings_.cloud.cloud;
  cs.boundary = {AxisBoundary::periodic, AxisBoundary::periodic};
  // Eq.: the pressure difference as a mean gradient: p = -G z + p', G = dp / H, p' periodic
  mean_gradient_ = settings_.pressure_difference / cs.box[1];
  settings_.flow.body_force = {0, mean_gradient_, 0};
  settings_.flow.p_inlet = settings_.flow.p_outlet = 0;
  const double h = cs.spacing;
  if (settings_.gauzes) {
    if (settings_.ceiling <= 0) settings_.ceiling = cs.box[1] - h;
    const bool present = std::any_of(dem.walls.begin(), dem.walls.end(),
                                     [](const Wall& w) { return w.name == "gauze (floor)"; });
    if (!present) add_gauzes(dem, settings_);
  }
  dem.fluid.resize(n);
  dem.setup(settings_.keep_dem_forces);
  dt_air_ = std::min(settings_.max_air_dt, std::max(settings_.flow.dt, dem.settings.dt));
  k_ = std::max(1, int(std::lround(dt_air_ / dem.settings.dt)));
  dt_air_ = k_ * dem.settings.dt;
  settings_.flow.dt = dt_air_;
  if (from)
    restore(*from);
  else
    air_ = std::make_unique<MovingGrainFlow<2>>(settings_.cloud, settings_.flow, gather());
}

void add_gauzes(DemSystem& dem, const AssemblySettings& s) {
  const double ceiling = s.ceiling > 0 ? s.ceiling : s.cloud.cloud.box[1] - s.cloud.cloud.spacing;
  if (!(s.floor >= 0 && ceiling > s.floor))
    throw std::invalid_argument("AirGrainAssembly: need 0 <= floor < ceiling <= box height");
  dem.walls.push_back(Wall::plane("gauze (floor)", {0, 0, s.floor}, {0, 0, 1}));
  dem.walls.push_back(Wall::plane("gauze (top)", {0, 0, ceiling}, {0, 0, -1}));
}

std::vector<Grain<2>> AirGrainAssembly::gather() const {
  std::vector<Grain<2>> g(radius_by_id_.size());
  const Particles& p = dem_.particles;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    Grain<2>& q = g[p.id[i]];
    q.centre = Point<2>(p.x[i].x, p.x[i].z);
    q.radius = settings_.air_radius_factor * p.radius[i];
    q.velocity = Point<2>(p.v[i].x, p.v[i].z);
    // spin from x toward z in the plane = -omega_y (e_y x e_z = e_x)
    q.omega = Eigen::Vector3d(0, 0, -p.omega[i].y);
  }
  return g;
}

void AirGrainAssembly::apply_loads() {
  const GrainLoads<2> loads = air_->loads();
  const Particles& p = dem_.particles;
  total_fz_ = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const std::int64_t id = p.id[i];
    // pi (f r)^2 b = (4/3) pi r^3: the disk of the air's radius f r has the sphere's volume
    const double f = settings_.air_radius_factor;
    const double depth = 4.0 / 3.0 * radius_by_id_[id] / (f * f);
    // traction of p' and the viscous stress, plus the mean gradient's -V grad(-G z) = G V e_z
    const double volume = 4.0 / 3.0 * M_PI * std::pow(radius_by_id_[id], 3);
    dem_.fluid.force[i] =
        Vec3{loads.force[id][0] * depth, 0, loads.force[id][1] * depth + mean_gradient_ * volume};
    dem_.fluid.torque[i] = Vec3{0, -loads.torque[id].z() * depth, 0};
    total_fz_ += dem_.fluid.force[i].z;
  }
}

void AirGrainAssembly::set_air_dt(double dt) {
  k_ = std::max(1, int(std::lround(dt / dem_.settings.dt)));
  dt_air_ = k_ * dem_.settings.dt;
  air_->set_time_step(dt_air_);
}

AirCheckpoint AirGrainAssembly::checkpoint() const {
  AirCheckpoint c;
  c.generated_at = air_->generated_at();
  c.air = air_->state();
  c.dt_air = dt_air_;
  c.air_steps = air_steps_;
  return c;
}

void AirGrainAssembly::restore(const AirCheckpoint& c) {
  k_ = std::max(1, int(std::lround(c.dt_air / dem_.settings.dt)));
  dt_air_ = k_ * dem_.settings.dt;
  settings_.flow.dt = dt_air_;
  air_ = std::make_unique<MovingGrainFlow<2>>(settings_.cloud, settings_.flow, c.generated_at,
                                              c.air.cloud_seed);
  air_->restore(c.air);
  air_steps_ = c.air_steps;
}

AirStepReport AirGrainAssembly::step() {
  AirStepReport r;
  const double h = settings_.cloud.cloud.spacing;
  // the grains' positions and velocities now: regenerate the cloud if they moved too far
  r.regenerated = air_->move_grains(gather());
  r.picard = air_->advance();
  if (r.picard < 0)
    throw std::runtime_error(
        "mesh-free air step did not converge at t = " + std::to_string(dem_.time) + " s");
  auto t0 = std::chrono::steady_clock::now();
  apply_loads();
  loads_seconds_ += seconds_since(t0);
  r.dt_air = dt_air_;
  r.dem_steps = k_;
  r.below_tau_floor_range =
      settings_.flow.pressure_stabilization == PressureStabilization::consistent &&
      settings_.flow.tau_dt_floor > 0 &&
      dt_air_ < bdf2_min_step_over_tau_floor * settings_.flow.tau_dt_floor;
  t0 = std::chrono::steady_clock::now();
  dem_.run(k_);
  dem_seconds_ += seconds_since(t0);
  ++air_steps_;
  // the limits for the next step
  const auto& u = air_->flow().u;
  double umax = 0, vmax = 0;
  for (Eigen::Index i = 0; i < u[0].size(); ++i)
    umax = std::max(umax, std::hypot(u[0][i], u[1][i]));
  const Particles& p = dem_.particles;
  for (std::size_t i = 0; i < p.n_local(); ++i) vmax = std::max(vmax, norm(p.v[i]));
  r.courant = umax * dt_air_ / h;
  r.grain_shift = vmax * dt_air_ / h;
  if (!std::isfinite(umax) || !std::isfinite(vmax))
    throw std::runtime_error("mesh-free assembly: non-finite air or grain velocity at t = " +
                             std::to_string(dem_.time) + " s");
  if (r.courant > settings_.max_courant || r.grain_shift > settings_.max_grain_shift) {
    if (dt_air_ / 2 < settings_.min_air_dt || k_ == 1)
      throw std::runtime_error("mesh-free assembly: the air step would fall below " +
                               std::to_string(std::max(settings_.min_air_dt, dem_.settings.dt)) +
                               " s (Courant " + std::to_string(r.courant) + ")");
    set_air_dt(dt_air_ / 2);
  } else if (r.courant < settings_.max_courant / 4 &&
             r.grain_shift < settings_.max_grain_shift / 4 &&
             2 * dt_air_ <= settings_.max_air_dt * (1 + 1e-12)) {
    set_air_dt(2 * dt_air_);
  }
  return r;
}

} // namespace airgrain::meshfree
