#include "coupled/air_coupling.h"

#include "coupled/added_mass.h"
#include "granular/threading.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace airgrain {

AirCoupling::AirCoupling(const AirGrid& grid, const AirProperties& props,
                         const AirCouplingSettings& s)
    : air_(grid, props), settings_(s) {
  // physical cell sizes (the theta step r dtheta is smallest at the inner, largest at the outer
  // radius)
  const double h0_lo = grid.step_length(0, grid.radius(-1, 0));
  const double h0_hi = grid.step_length(0, grid.radius(-1, grid.n[1] - 1));
  const double hmax = std::max({h0_hi, grid.h[1], grid.h[2]});
  const double hmin = std::min({h0_lo, grid.h[1], grid.h[2]});
  kernel_width_ = s.kernel_width > 0 ? s.kernel_width : 0.5 * hmax;
  // the stencil holds at most 24 nodes per direction: 6 widths <= 22 cells
  if (kernel_width_ > 3.5 * hmin)
    throw std::invalid_argument("air coupling: kernel width " + std::to_string(kernel_width_) +
                                " m exceeds 3.5 cells (" + std::to_string(3.5 * hmin) + " m)");
  reaction_.resize(grid);
}

void AirCoupling::attach_timers(TimerTable* t) {
  timers_ = t;
  if (!t) return;
  t_air_ = t->find("air");
  if (t_air_ < 0) t_air_ = t->add("air", TimerTable::Kind::phase, "air solver step");
  t_coupling_ = t->find("coupling");
  if (t_coupling_ < 0)
    t_coupling_ = t->add("coupling", TimerTable::Kind::phase,
                         "air fraction, interpolation, air-grain forces, spreading");
}

template <class F> void AirCoupling::for_grains(std::size_t n, F&& f) const {
  for_blocks(threads_, n, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) f(i);
  });
}

template <class F>
void AirCoupling::spread(std::size_t n, const std::vector<std::vector<double>*>& out, F&& f) const {
  const std::size_t m = out.size();
  std::vector<std::vector<std::vector<double>>> copies(std::size_t(std::max(1, threads_)));
  const std::size_t blocks =
      for_blocks(threads_, n, [&](std::size_t t, std::size_t begin, std::size_t end) {
        std::vector<std::vector<double>*> dst(out);
        if (t > 0) { // block 0 adds into out itself
          copies[t].resize(m);
          for (std::size_t j = 0; j < m; ++j) {
            copies[t][j].assign(out[j]->size(), 0.0);
            dst[j] = &copies[t][j];
          }
        }
        for (std::size_t i = begin; i < end; ++i) f(i, dst.data());
      });
  for (std::size_t t = 1; t < blocks; ++t)
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t k = 0; k < out[j]->size(); ++k) (*out[j])[k] += copies[t][j][k];
}

void AirCoupling::build_stencils(const Particles& p) {
  const AirGrid& g = air_.grid();
  const std::size_t n = p.n_local();
  stencils_.resize(n * 6);
  basis_.resize(n);
  const double b = kernel_width_;
  for_grains(n, [&](std::size_t i) {
    // grain position in grid coordinates: (x, y, z) or (theta, r, z), where the Gaussian Psi is
    // taken in physical distance (arc length r dtheta along theta)
    const Vec3 xg = g.grid_coordinates(p.x[i]);
    const double rg = std::hypot(p.x[i][0], p.x[i][1]);
    basis_[i] = {rg > 0 ? p.x[i][0] / rg : 1.0, rg > 0 ? p.x[i][1] / rg : 0.0};
    for (int d = 0; d < 3; ++d) {
      // grain coordinate in cell units, kept inside non-periodic directions
      const double step = g.step_length(d, rg);
      double s = (xg[d] - g.origin[d]) / g.h[d];
      if (!g.periodic(d)) s = std::clamp(s, 0.0, double(g.n[d]));
      const double reach = std::max(3 * b, step) / step;
      for (int kind = 0; kind < 2; ++kind) {
        const double off = kind == 0 ? 0.5 : 0.0; // centres at q + 1/2, faces at q
        Stencil1D& st = stencils_[i * 6 + 2 * d + kind];
        st.count = 0;
        double sum = 0;
        const int q0 = int(std::ceil(s - reach - off)), q1 = int(std::floor(s + reach - off));
        for (int q = q0; q <= q1 && st.count < 24; ++q) {
          int idx = q;
          if (g.periodic(d)) {
            idx = (q % g.n[d] + g.n[d]) % g.n[d];
          } else {
            const int last = kind == 0 ? g.n[d] - 1 : g.n[d];
            if (q < 0 || q > last) continue;
            // wall faces carry no unknown: Psi is renormalized on the interior faces
            if (kind == 1 && g.fixed_face(d, q)) continue;
          }
          const double r = (q + off - s) * step;
          // Psi: a Gaussian of width b (smooth, positive, derivatives of all orders, Eq. 7)
          const double w = std::exp(-r * r / (2 * b * b));
          st.index[st.count] = idx;
          st.weight[st.count] = w;
          sum += w;
          ++st.count;
        }
        // normalized: each grain's weights sum to one, so sum_nodes V_p Psi = V_p (solid volume)
        // and sum_nodes F Psi = F (exchanged momentum) exactly, on any metric
        for (int m = 0; m < st.count; ++m) st.weight[m] /= sum;
      }
    }
  });
}

template <class F> void AirCoupling::for_nodes(std::size_t i, int c, F&& f) const {
  const AirGrid& g = air_.grid();
  const Stencil1D& sx = stencils_[i * 6 + 0 + (c == 0 ? 1 : 0)];
  const Stencil1D& sy = stencils_[i * 6 + 2 + (c == 1 ? 1 : 0)];
  const Stencil1D& sz = stencils_[i * 6 + 4 + (c == 2 ? 1 : 0)];
  for (int a = 0; a < sz.count; ++a)
    for (int b = 0; b < sy.count; ++b) {
      const double wzy = sz.weight[a] * sy.weight[b];
      const double vol = g.volume(c, sy.index[b]); // control volume of the node (metric)
      for (int e = 0; e < sx.count; ++e) {
        const std::size_t idx = c < 0 ? g.cell_index(sx.index[e], sy.index[b], sz.index[a])
                                      : g.face_index(c, sx.index[e], sy.index[b], sz.index[a]);
        f(idx, wzy * sx.weight[e], vol);
      }
    }
}

Vec3 AirCoupling::to_grid(std::size_t i, const Vec3& v) const {
  return air_.grid().to_grid(v, basis_[i][0], basis_[i][1]);
}
Vec3 AirCoupling::to_cartesian(std::size_t i, const Vec3& v) const {
  return air_.grid().to_cartesian(v, basis_[i][0], basis_[i][1]);
}

void AirCoupling::compute_air_fraction(const Particles& p) {
  const AirGrid& g = air_.grid();
  const double floor = air_.properties().min_air_fraction;
  const std::size_t n = p.n_local();
  std::vector<double> solid_cell(g.n_cells(), 0.0);
  FaceFields solid;
  solid.resize(g);
  // Eq. (7) on the grid: phi_a = 1 - (solid volume weighted by Psi) / control volume, floored
  spread(n, {&solid_cell, &solid.c[0], &solid.c[1], &solid.c[2]},
         [&](std::size_t i, std::vector<double>* const* dst) {
           const double vp = 4.0 / 3.0 * M_PI * p.radius[i] * p.radius[i] * p.radius[i];
           for_nodes(i, -1, [&](std::size_t k, double w, double V) { (*dst[0])[k] += vp * w / V; });
           for (int c = 0; c < 3; ++c)
             for_nodes(i, c,
                       [&](std::size_t k, double w, double V) { (*dst[1 + c])[k] += vp * w / V; });
         });
  for (std::size_t k = 0; k < g.n_cells(); ++k)
    air_.phi_cell[k] = std::max(floor, 1.0 - solid_cell[k]);
  for (int c = 0; c < 3; ++c)
    for (std::size_t k = 0; k < solid.c[c].size(); ++k)
      air_.phi_face.c[c][k] = std::max(floor, 1.0 - solid.c[c][k]);
  phi_grain_.assign(n, 1.0);
  for_grains(n, [&](std::size_t i) {
    double phi = 0;
    for_nodes(i, -1, [&](std::size_t k, double w, double) { phi += w * air_.phi_cell[k]; });
    phi_grain_[i] = phi;
  });
}

void AirCoupling::initialize(DemSystem& dem) {
  threads_ = std::max(1, dem.threads());
  dem.fluid.resize(dem.particles.n_local());
  if (settings_.added_mass) {
    // the explicit added mass is stable below the grain's own mass (coupled/added_mass.h)
    const Particles& p = dem.particles;
    const double cm = air_forces::added_mass_coefficient(air_.properties().min_air_fraction);
    for (std::size_t i = 0; i < p.n_local(); ++i) {
      const double vp = 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
      if (cm * air_.properties().density * vp >= p.mass[i])
        throw std::invalid_argument(
            "air coupling: added mass C_m rho_a V_p = " +
            std::to_string(cm * air_.properties().density * vp) + " kg of grain " +
            std::to_string(p.id[i]) + " reaches its mass " + std::to_string(p.mass[i]) +
            " kg: the explicit added mass needs rho_p / rho_a > C_m = " + std::to_string(cm));
    }
    dem.fluid.enable_added_mass();
  }
  build_stencils(dem.particles);
  compute_air_fraction(dem.particles);
  air_.reset_air_fraction_history();
  compute_loads(dem, true);
  compute_loads(dem, false);
  added_mass_history_ = settings_.added_mass;
  initialized_ = true;
}

void AirCoupling::resume(DemSystem& dem, const AirSolverState& state,
                         const AirCouplingTotals& totals) {
  if (dem.fluid.force.size() != dem.particles.n_local())
    throw std::invalid_argument("air coupling: the checkpoint holds no fluid load of the grains");
  threads_ = std::max(1, dem.threads());
  build_stencils(dem.particles);
  compute_air_fraction(dem.particles); // phi at the grains; the grid fields come from the state
  air_.set_state(state);
  totals_ = totals;
  if (settings_.added_mass && !dem.fluid.added_mass_active())
    throw std::invalid_argument("air coupling: the checkpoint holds no added-mass history");
  added_mass_history_ = settings_.added_mass;
  initialized_ = true;
}

void AirCoupling::compute_loads(DemSystem& dem, bool before_step) {
  const Particles& p = dem.particles;
  const std::size_t n = p.n_local();
  const AirGrid& g = air_.grid();
  const double rho = air_.properties().density, mu = air_.properties().viscosity;
  // a face field at grain i, in Cartesian components
  auto interpolate = [&](std::size_t i, const FaceFields& f) {
    Vec3 v;
    for (int c = 0; c < 3; ++c)
      for_nodes(i, c, [&](std::size_t k, double w, double) { v[c] += w * f.c[c][k]; });
    return to_cartesian(i, v);
  };
  if (before_step) {
    // drag coefficients and lifts from the air at the start of the step
    k_grain_.assign(n, 0.0);
    lift_.assign(n, Vec3{});
    torque_new_.assign(n, Vec3{});
    const bool need_vorticity =
        settings_.saffman_lift || settings_.magnus_lift || settings_.air_torque;
    std::vector<Vec3> vort;
    if (need_vorticity) {
      vort.resize(g.n_cells());
      for (int k = 0; k < g.n[2]; ++k)
        for (int j = 0; j < g.n[1]; ++j)
          for (int i = 0; i < g.n[0]; ++i)
            vort[g.cell_index(i, j, k)] = air_.cell_vorticity(i, j, k);
    }
    for_grains(n, [&](std::size_t i) {
      const double d = 2 * p.radius[i];
      const Vec3 ua = interpolate(i, air_.u);
      const Vec3 w = ua - p.v[i];
      k_grain_[i] = air_forces::drag_k(settings_.drag, rho, mu, phi_grain_[i], norm(w), d);
      if (settings_.added_mass) {
        // Du/Dt along the grain path and dv/dt over the last air step (coupled/added_mass.h)
        FluidLoad& fl = dem.fluid;
        Vec3 f_am{};
        if (added_mass_history_ && dt_air_ > 0)
          f_am = air_forces::added_mass_force(rho, M_PI * d * d * d / 6, phi_grain_[i],
                                              (ua - fl.fluid_velocity_before[i]) / dt_air_,
                                              (p.v[i] - fl.grain_velocity_before[i]) / dt_air_);
        fl.fluid_velocity_before[i] = ua;
        fl.grain_velocity_before[i] = p.v[i];
        fl.added_mass[i] = f_am;
        lift_[i] += f_am; // acts on the grain through the coming interval, reaction on the air
      }
      Vec3 torque{};
      if (need_vorticity) {
        Vec3 curl{};
        for_nodes(i, -1, [&](std::size_t k, double wt, double) { curl += wt * vort[k]; });
        curl = to_cartesian(i, curl);
        if (settings_.saffman_lift) lift_[i] += air_forces::saffman_mei_lift(rho, mu, d, w, curl);
        const Vec3 Om = 0.5 * curl - p.omega[i];
        if (settings_.magnus_lift) lift_[i] += air_forces::magnus_lift(rho, mu, d, w, Om);
        if (settings_.air_torque) torque = air_forces::rotational_drag_torque(rho, mu, d, Om);
      }
      torque_new_[i] = torque;
    });
    return;
  }
  FaceFields gradp;
  if (settings_.pressure_gradient) air_.pressure_gradient(gradp);
  const Vec3 g_eff = dem.effective_gravity(dem.time);
  Particles& p_mut = dem.particles;
  std::vector<Vec3> torque_old = dem.fluid.torque;
  for (std::size_t i = 0; i < n; ++i) dem.fluid.torque[i] = torque_new_[i];
  for_grains(n, [&](std::size_t i) {
    const double vp = 4.0 / 3.0 * M_PI * p.radius[i] * p.radius[i] * p.radius[i];
    dem.fluid.u_fluid[i] = interpolate(i, air_.u);
    dem.fluid.drag_k[i] = k_grain_[i];
    Vec3 f = lift_[i];
    // -V_p grad p, with the imposed mean gradient -G of periodic boxes
    if (settings_.pressure_gradient)
      f += vp * (to_cartesian(i, air_.driving_gradient) - interpolate(i, gradp));
    if (settings_.buoyancy) f -= vp * rho * g_eff; // Archimedes
    // the next half kick uses the stored p.f, computed with the previous load: swap the load in
    // place so that the DEM delivers exactly dt_air times this force (exact momentum ledger)
    p_mut.f[i] += f - dem.fluid.force[i];
    p_mut.torque[i] += dem.fluid.torque[i] - torque_old[i];
    dem.fluid.force[i] = f;
  });
}

Vec3 AirCoupling::volume_integral(const FaceFields& f) const {
  const AirGrid& g = air_.grid();
  Vec3 s;
  for (int c = 0; c < 3; ++c) {
    const auto m = g.dims(c);
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j) {
        const double V = g.volume(c, j);
        for (int i = 0; i < m[0]; ++i) s[c] += f.c[c][g.face_index(c, i, j, k)] * V;
      }
  }
  return s;
}

AirStepInfo AirCoupling::step(DemSystem& dem, double dt_air) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  if (!initialized_) initialize(dem);
  dt_air_ = dt_air;
  threads_ = std::max(1, dem.threads());
  Particles& p = dem.particles;
  const std::size_t n = p.n_local();
  const AirGrid& g = air_.grid();
  if (dem.fluid.force.size() != n) dem.fluid.resize(n);
  // 2. grain -> cell maps from the current positions, phi of Eq. (7)
  build_stencils(p);
  // 1. the impulse the DEM delivered since the last air step, in grid components at the grain
  Vec3 J_total{};
  for (std::size_t i = 0; i < n; ++i) J_total += to_grid(i, dem.fluid.drag_impulse[i]);
  totals_.to_grains += J_total;
  compute_air_fraction(p);
  // 3. drag coefficients and lifts for the coming interval
  compute_loads(dem, true);
  // 4. reactions on the air
  if (settings_.two_way) {
    for (int c = 0; c < 3; ++c) {
      std::fill(air_.beta.c[c].begin(), air_.beta.c[c].end(), 0.0);
      std::fill(air_.beta_ug.c[c].begin(), air_.beta_ug.c[c].end(), 0.0);
      // correction: minus the delivered impulse, minus what the implicit drag already gave
      for (std::size_t k = 0; k < reaction_.c[c].size(); ++k)
        reaction_.c[c][k] = -air_.last_drag().c[c][k];
    }
    spread(n,
           {&air_.beta.c[0], &air_.beta.c[1], &air_.beta.c[2], &air_.beta_ug.c[0],
            &air_.beta_ug.c[1], &air_.beta_ug.c[2], &reaction_.c[0], &reaction_.c[1],
            &reaction_.c[2]},
           [&](std::size_t i, std::vector<double>* const* dst) {
             // grid components at the grain (cylindrical: (theta, r, z) of its polar angle)
             const Vec3 J = to_grid(i, dem.fluid.drag_impulse[i]);
             const Vec3 v = to_grid(i, p.v[i]), lift = to_grid(i, lift_[i]);
             for (int c = 0; c < 3; ++c) {
               const double kv = k_grain_[i] * v[c], kk = k_grain_[i];
               const double r = -(J[c] / dt_air + lift[c]);
               std::vector<double>&beta = *dst[c], &beta_ug = *dst[3 + c], &reaction = *dst[6 + c];
               for_nodes(i, c, [&](std::size_t f, double w, double V) {
                 beta[f] += kk * w / V;
                 beta_ug[f] += kv * w / V;
                 reaction[f] += r * w / V;
               });
             }
           });
    air_.force = reaction_;
    totals_.to_air += dt_air * volume_integral(reaction_);
  }
  for (std::size_t i = 0; i < n; ++i) totals_.to_grains += dt_air * to_grid(i, lift_[i]);
  dem.fluid.reset_impulse();
  const auto t1 = clock::now();
  // 5. the air step
  const AirStepInfo info = air_.step(dt_air, dem.effective_gravity(dem.time + dt_air));
  const auto t2 = clock::now();
  if (settings_.two_way) {
    const Vec3 E = dt_air * volume_integral(air_.last_drag());
    totals_.to_air += E;
    totals_.pending = E;
  }
  // 6. the loads the grains carry through the next K DEM steps
  compute_loads(dem, false);
  const auto t3 = clock::now();
  if (timers_) {
    timers_->add_time(t_coupling_, std::chrono::duration<double>((t1 - t0) + (t3 - t2)).count());
    timers_->add_time(t_air_, std::chrono::duration<double>(t2 - t1).count());
  }
  return info;
}

} // namespace airgrain
