#include "granular/dem_system.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "granular/spatial_sort.h"
#include "granular/threading.h"

namespace airgrain {

namespace {
const char* name_of(NormalModel m) {
  return m == NormalModel::hertz ? "hertz" : "linear";
}
const char* name_of(FrictionModel m) {
  switch (m) {
  case FrictionModel::none:
    return "no";
  case FrictionModel::coulomb:
    return "coulomb";
  case FrictionModel::velocity_weakening:
    return "velocity-weakening (Eq. 1)";
  case FrictionModel::rate_and_state:
    return "rate-and-state (aging law)";
  }
  return "?";
}
} // namespace

// The contact kernels, one instantiation per (normal law, friction law, rolling resistance).
template <class Normal, class Friction, bool Rolling, bool CapTotal> struct Kernels {
  // One contact between grain i and a partner (grain j or a wall) seen from i. Returns the normal
  // force magnitude and puts the tangential force on i into `ft` (and the rolling torque on i into
  // `rolling_torque`); updates the history.
  static inline double contact(const Normal& normal, const Friction& friction, ContactState& s,
                               const Vec3& n, double delta, double r_eff, double m_eff,
                               const Vec3& vr, const Vec3& wr, const Vec3& omega_rel, double dt,
                               bool tangential_damping, double rolling_mu, Vec3& rolling_torque,
                               Vec3& ft) {
    // Relative velocity at the contact point: v_i - v_j + n x (r_i w_i + r_j w_j).
    const double vn = dot(vr, n);
    const Vec3 vt = vr - vn * n;
    const Vec3 vtr = vt + cross(n, wr);
    const NormalForce nf = normal(delta, r_eff, m_eff, vn);
    if constexpr (!Friction::tangential) {
      (void)vt, (void)vtr, (void)friction, (void)tangential_damping, (void)omega_rel;
      (void)rolling_mu, (void)rolling_torque, (void)wr;
      s.age += dt;
      s.fn = float(nf.fn);
      s.overlap = float(delta);
      ft = Vec3{};
      return nf.fn;
    } else {
      const double gamma_t = tangential_damping ? nf.gamma_t : 0.0;
      // Mindlin spring with history: xi += v_t dt, projected on the tangent plane.
      s.shear += dt * vtr;
      s.shear -= dot(s.shear, n) * n;
      double slip = 0; // |V_rel|, only for laws that depend on it
      if constexpr (Friction::slip_dependent) slip = norm(vtr);
      const double mu = friction.coefficient(slip, s.theta);
      if constexpr (Friction::has_state) s.theta = friction.evolve_state(s.theta, slip, dt);
      const double ft_max = mu * std::abs(nf.fn);
      s.sliding = 0;
      if constexpr (CapTotal) {
        // Coulomb cap on the whole tangential force:
        //   F_t = -k_t xi - gamma_t v_t;  |F_t| > mu_c F_n: F_t *= mu_c F_n/|F_t|, xi = -F_t/k_t
        // (the spring is left holding the capped force, so steady sliding stays at the cap; storing
        // xi = -(F_t + gamma_t v_t)/k_t as LAMMPS does lets the next step fall below it).
        ft = -nf.kt * s.shear - gamma_t * vtr;
        const double ft2 = norm2(ft);
        if (ft2 > ft_max * ft_max) {
          ft *= ft2 > 0 ? ft_max / std::sqrt(ft2) : 0.0;
          s.shear = (-1.0 / nf.kt) * ft;
          s.sliding = 1;
        }
      } else {
        // LIGGGHTS 3.x tangential_model_history: the spring alone is capped,
        //   F_t = -k_t xi; |F_t| > mu_c F_n: F_t *= mu_c F_n/|F_t|, xi = -F_t/k_t;
        //   else F_t -= gamma_t v_t (the dashpot is not capped, so at contact onset the tangential
        //   impulse can exceed mu_c times the normal one).
        ft = -nf.kt * s.shear;
        const double ft2 = norm2(ft);
        if (ft2 > ft_max * ft_max) {
          if (ft2 > 0) {
            ft *= ft_max / std::sqrt(ft2);
            s.shear = (-1.0 / nf.kt) * ft;
          } else {
            ft = {};
          }
          s.sliding = 1;
        } else {
          ft -= gamma_t * vtr;
        }
      }
      s.age += dt;
      s.fn = float(nf.fn);
      s.set_ft(ft);
      s.overlap = float(delta);
      if constexpr (Rolling) {
        // Constant directional torque (CDT, Zhou et al. 1999): M_r = -mu_r R* F_n w_rel/|w_rel|.
        const double w = norm(omega_rel);
        rolling_torque = w > 1e-12 ? (-rolling_mu * r_eff * nf.fn / w) * omega_rel : Vec3{};
      } else {
        (void)omega_rel;
        (void)rolling_mu;
        (void)rolling_torque;
      }
      return nf.fn;
    }
  }

  static void reset(ContactState& s, double theta0) {
    s = ContactState{};
    s.theta = theta0;
  }

  // Rows [b, e) of the half list. Forces on partners j in [b, e) are added in place; on partners
  // outside (another thread's block, or a ghost) they go to `deferred` and are added after the
  // parallel region, so no two threads ever write the same grain. One thread: b = 0, e = n_total,
  // nothing is deferred.
  static void pair_rows(DemSystem& sys, const Normal& normal, const Friction& friction,
                        std::size_t b, std::size_t e, std::size_t own_end,
                        std::vector<DemSystem::Deferred>& deferred, DemSystem::Tally& tally) {
    Particles& p = sys.particles;
    NeighborList& nl = sys.neighbors;
    const double dt = sys.history_step();
    const bool td = sys.settings.tangential_damping;
    const double mur = sys.settings.rolling_friction;
    const double theta0 = sys.settings.new_contact_theta;
    double max_ratio = 0;
    std::int64_t max_id = -1;
    std::size_t contacts = 0;
    const Vec3* __restrict x = p.x.data();
    const Vec3* __restrict v = p.v.data();
    const Vec3* __restrict om = p.omega.data();
    const double* __restrict rad = p.radius.data();
    const double* __restrict mass = p.mass.data();
    Vec3* __restrict f = p.f.data();
    Vec3* __restrict tq = p.torque.data();
    const std::uint32_t* __restrict first = nl.first.data();
    const std::uint32_t* __restrict partner = nl.partner.data();
    ContactState* __restrict state = nl.state.data();
    for (std::size_t i = b; i < e; ++i) {
      const Vec3 xi = x[i];
      const double ri = rad[i];
      Vec3 fi{}, ti{};
      for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) {
        const std::uint32_t j = partner[k];
        const Vec3 d = xi - x[j];
        const double rj = rad[j];
        const double rsum = ri + rj;
        const double r2 = norm2(d);
        ContactState& s = state[k];
        if (r2 >= rsum * rsum) {
          if (s.age > 0) reset(s, theta0);
          continue;
        }
        const double r = std::sqrt(r2);
        const Vec3 nrm = d * (1.0 / r);
        const double delta = rsum - r;
        const double r_eff = ri * rj / rsum;
        const double m_eff = mass[i] * mass[j] / (mass[i] + mass[j]);
        const Vec3 vr = v[i] - v[j];
        // Lever arms to the contact point c = r - delta/2 (as LIGGGHTS 3.x), in the sliding
        // velocity and the torques.
        const double cri = ri - 0.5 * delta, crj = rj - 0.5 * delta;
        const Vec3 wr = cri * om[i] + crj * om[j];
        Vec3 mr, ft;
        const double fn = contact(normal, friction, s, nrm, delta, r_eff, m_eff, vr, wr,
                                  om[i] - om[j], dt, td, mur, mr, ft);
        const Vec3 fij = fn * nrm + ft;
        fi += fij;
        Vec3 tj{};
        if constexpr (Friction::tangential) {
          const Vec3 t = cross(nrm, ft); // torque on i: -c_i n x F_t, on j: -c_j n x F_t
          ti -= cri * t;
          tj -= crj * t;
        }
        if constexpr (Rolling) {
          ti += mr;
          tj -= mr;
        }
        if (j >= b && j < own_end) {
          f[j] -= fij;
          tq[j] += tj;
        } else {
          deferred.push_back(DemSystem::Deferred{j, -1.0 * fij, tj});
        }
        ++contacts;
        const double ratio = delta / (2 * std::min(ri, rj));
        if (ratio > max_ratio) {
          max_ratio = ratio;
          max_id = p.id[i];
        }
      }
      f[i] += fi;
      tq[i] += ti;
    }
    tally.max_ratio = max_ratio;
    tally.max_id = max_id;
    tally.contacts = contacts;
  }

  static void pairs(DemSystem& sys, const Normal& normal, const Friction& friction) {
    Particles& p = sys.particles;
    const std::size_t nthreads = sys.thread_blocks_.size() - 1;
    if (nthreads <= 1) {
      DemSystem::Tally t;
      sys.deferred_[0].clear();
      pair_rows(sys, normal, friction, 0, p.n_local(), p.n_total(), sys.deferred_[0], t);
      sys.diagnostics.max_overlap_ratio = t.max_ratio;
      sys.diagnostics.max_overlap_id = t.max_id;
      sys.diagnostics.n_contacts = t.contacts;
      return;
    }
    std::vector<DemSystem::Tally>& tally = sys.tally_;
#pragma omp parallel for num_threads(int(nthreads)) schedule(static, 1)
    for (std::size_t t = 0; t < nthreads; ++t) {
      sys.deferred_[t].clear();
      pair_rows(sys, normal, friction, sys.thread_blocks_[t], sys.thread_blocks_[t + 1],
                sys.thread_blocks_[t + 1], sys.deferred_[t], tally[t]);
    }
    // Contributions across block faces and to ghosts, in a fixed order (deterministic).
    DemSystem::Tally all;
    for (std::size_t t = 0; t < nthreads; ++t) {
      for (const DemSystem::Deferred& d : sys.deferred_[t]) {
        p.f[d.j] += d.f;
        p.torque[d.j] += d.t;
      }
      all.contacts += tally[t].contacts;
      if (tally[t].max_ratio > all.max_ratio) {
        all.max_ratio = tally[t].max_ratio;
        all.max_id = tally[t].max_id;
      }
    }
    sys.diagnostics.max_overlap_ratio = all.max_ratio;
    sys.diagnostics.max_overlap_id = all.max_id;
    sys.diagnostics.n_contacts = all.contacts;
  }

  static void walls(DemSystem& sys, const Normal& normal, const Friction& friction,
                    std::vector<Vec3>& wall_force) {
    Particles& p = sys.particles;
    const double dt = sys.history_step();
    const bool td = sys.settings.tangential_damping;
    const double mur = sys.settings.rolling_friction;
    const double theta0 = sys.settings.new_contact_theta;
    const int nthreads = int(sys.thread_blocks_.size()) - 1;
    std::vector<DemSystem::Tally>& tally = sys.tally_;
    std::vector<Vec3>& totals = sys.wall_totals_;
    std::size_t contacts = 0;
    double max_ratio = sys.diagnostics.max_overlap_ratio;
    for (std::size_t w = 0; w < sys.walls.size(); ++w) {
      const Wall& wall = sys.walls[w];
      DemSystem::WallList& list = sys.wall_lists[w];
      const std::uint32_t* grain = list.grain.data();
      ContactState* st = list.state.data();
      // A grain appears once in a wall's list: blocks of one list never share a grain.
      const std::size_t used =
          for_blocks(nthreads, list.grain.size(), [&](std::size_t t, std::size_t b, std::size_t e) {
            Vec3 total{};
            DemSystem::Tally ty;
            for (std::size_t k = b; k < e; ++k) {
              const std::size_t i = grain[k];
              double delta;
              Vec3 nrm;
              if (!wall.touches(p.x[i], p.radius[i], delta, nrm)) {
                if (st[k].age > 0) reset(st[k], theta0);
                continue;
              }
              const double ri = p.radius[i];
              Vec3 mr, ft;
              const double ci = ri - 0.5 * delta; // lever arm, as LIGGGHTS fix wall/gran
              const double fn =
                  contact(normal, friction, st[k], nrm, delta, ri, p.mass[i],
                          p.v[i] - wall.velocity, ci * p.omega[i], p.omega[i], dt, td, mur, mr, ft);
              const Vec3 fi = fn * nrm + ft;
              p.f[i] += fi;
              total -= fi;
              if constexpr (Friction::tangential) p.torque[i] -= ci * cross(nrm, ft);
              if constexpr (Rolling) p.torque[i] += mr;
              ++ty.contacts;
              const double ratio = delta / (2 * ri);
              if (ratio > ty.max_ratio) {
                ty.max_ratio = ratio;
                ty.max_id = p.id[i];
              }
            }
            totals[t] = total;
            tally[t] = ty;
          });
      Vec3 total{};
      for (std::size_t t = 0; t < used; ++t) {
        total += totals[t];
        contacts += tally[t].contacts;
        if (tally[t].max_ratio > max_ratio) {
          max_ratio = tally[t].max_ratio;
          sys.diagnostics.max_overlap_id = tally[t].max_id;
        }
      }
      wall_force[w] = total;
    }
    sys.diagnostics.max_overlap_ratio = max_ratio;
    sys.diagnostics.n_wall_contacts = contacts;
  }
};

namespace {

// Builds the normal-law objects for grain-grain (pp) and grain-wall (pw) contacts.
HertzContact hertz_for(const Material& a, const Material& b, double beta, bool limit) {
  HertzContact h;
  h.set_moduli(effective_youngs_modulus(a, b), effective_shear_modulus(a, b));
  h.beta = beta;
  h.limit_force = limit;
  return h;
}
LinearContact linear_for(double kn, double kt_over_kn, double beta, bool limit) {
  LinearContact l;
  l.kn = kn;
  l.kt_over_kn = kt_over_kn;
  l.beta = beta;
  l.limit_force = limit;
  return l;
}

template <class Normal> Normal make_normal(const DemSettings& s, bool wall, double beta);
template <> HertzContact make_normal<HertzContact>(const DemSettings& s, bool wall, double beta) {
  return hertz_for(s.grain_material, wall ? s.wall_material : s.grain_material, beta,
                   s.limit_normal_force);
}
template <> LinearContact make_normal<LinearContact>(const DemSettings& s, bool wall, double beta) {
  return linear_for(wall ? s.linear_kn_wall : s.linear_kn, s.kt_over_kn, beta,
                    s.limit_normal_force);
}
template <class Friction> Friction make_friction(const DemSettings& s);
template <> NoFriction make_friction<NoFriction>(const DemSettings&) {
  return {};
}
template <> CoulombFriction make_friction<CoulombFriction>(const DemSettings& s) {
  return s.coulomb;
}
template <>
VelocityWeakeningFriction make_friction<VelocityWeakeningFriction>(const DemSettings& s) {
  return s.velocity_weakening;
}
template <> RateStateFriction make_friction<RateStateFriction>(const DemSettings& s) {
  return s.rate_state;
}

template <class Normal, class Friction, bool Rolling, bool CapTotal> void pair_entry(DemSystem& s) {
  Kernels<Normal, Friction, Rolling, CapTotal>::pairs(
      s, make_normal<Normal>(s.settings, false, s.beta()), make_friction<Friction>(s.settings));
}

} // namespace

// Wall kernels need the private wall-force buffer; a friend-accessible trampoline.
template <class Normal, class Friction, bool Rolling, bool CapTotal> struct WallTrampoline {
  static void run(DemSystem& s, std::vector<Vec3>& wf) {
    Kernels<Normal, Friction, Rolling, CapTotal>::walls(
        s, make_normal<Normal>(s.settings, true, s.beta()), make_friction<Friction>(s.settings),
        wf);
  }
};

DemSystem::DemSystem(const DemSettings& s) : settings(s) {}

void DemSystem::attach_timers(TimerTable* t) {
  timers_ = t;
}

double DemSystem::min_radius() const {
  double r = 1e300;
  for (std::size_t i = 0; i < particles.n_local(); ++i) r = std::min(r, particles.radius[i]);
  return r;
}
double DemSystem::max_radius() const {
  double r = 0;
  for (std::size_t i = 0; i < particles.n_local(); ++i) r = std::max(r, particles.radius[i]);
  return r;
}
double DemSystem::cutoff() const {
  return 2 * max_radius() + skin_;
}

Vec3 DemSystem::effective_gravity(double t) const {
  if (!settings.gravity_on) return {};
  Vec3 g = settings.gravity;
  g.z -= settings.frame_motion.second_derivative(t);
  return g;
}

std::string DemSystem::describe_models() const {
  std::ostringstream os;
  os << name_of(settings.normal_model) << " normal contact, tangential history ("
     << (settings.tangential_cap == TangentialCap::total ? "total force capped"
                                                         : "LIGGGHTS spring cap")
     << "), " << name_of(settings.friction_model) << " friction";
  if (settings.rolling_resistance) os << ", rolling resistance (constant torque)";
  return os.str();
}

namespace {
template <class N, class F, bool Rolling>
void pick_cap(bool cap_total, DemSystem::ForceFn& pf, void (*&wf)(DemSystem&, std::vector<Vec3>&)) {
  if (cap_total) {
    pf = &pair_entry<N, F, Rolling, true>;
    wf = &WallTrampoline<N, F, Rolling, true>::run;
  } else {
    pf = &pair_entry<N, F, Rolling, false>;
    wf = &WallTrampoline<N, F, Rolling, false>::run;
  }
}
template <class N, class F>
void pick(bool rolling, bool cap_total, DemSystem::ForceFn& pf,
          void (*&wf)(DemSystem&, std::vector<Vec3>&)) {
  if (rolling)
    pick_cap<N, F, true>(cap_total, pf, wf);
  else
    pick_cap<N, F, false>(cap_total, pf, wf);
}
} // namespace

void DemSystem::setup(bool keep_forces) {
  if (particles.n_local() == 0) throw std::runtime_error("DemSystem::setup: no grains");
  skin_ = settings.skin > 0 ? settings.skin : 0.3 * 2 * min_radius();
  beta_ = beta_for_restitution(settings.normal_model, settings.grain_material.restitution,
                               settings.limit_normal_force, settings.restitution_mapping);
  void (*wf)(DemSystem&, std::vector<Vec3>&) = nullptr;
  const bool rolling = settings.rolling_resistance;
  const bool hertz = settings.normal_model == NormalModel::hertz;
  const bool cap = settings.tangential_cap == TangentialCap::total;
  switch (settings.friction_model) {
  case FrictionModel::none:
    hertz ? pick<HertzContact, NoFriction>(rolling, cap, pair_kernel_, wf)
          : pick<LinearContact, NoFriction>(rolling, cap, pair_kernel_, wf);
    break;
  case FrictionModel::coulomb:
    hertz ? pick<HertzContact, CoulombFriction>(rolling, cap, pair_kernel_, wf)
          : pick<LinearContact, CoulombFriction>(rolling, cap, pair_kernel_, wf);
    break;
  case FrictionModel::velocity_weakening:
    hertz ? pick<HertzContact, VelocityWeakeningFriction>(rolling, cap, pair_kernel_, wf)
          : pick<LinearContact, VelocityWeakeningFriction>(rolling, cap, pair_kernel_, wf);
    break;
  case FrictionModel::rate_and_state:
    hertz ? pick<HertzContact, RateStateFriction>(rolling, cap, pair_kernel_, wf)
          : pick<LinearContact, RateStateFriction>(rolling, cap, pair_kernel_, wf);
    break;
  }
  wall_fn_ = wf;
  if (periodic.any()) {
    for (int d = 0; d < 3; ++d)
      if (periodic.periodic[d] && periodic.hi[d] - periodic.lo[d] < 2.0 * cutoff())
        throw std::runtime_error("periodic box shorter than twice the neighbour cutoff");
  }
  wall_lists.resize(walls.size());
  wall_force_.assign(walls.size(), Vec3{});
  if (timers_) {
    using K = TimerTable::Kind;
    if (settings.grain_contacts)
      t_pairs_ = timers_->add("grain contacts", K::effect, describe_models());
    if (!walls.empty())
      t_walls_ = timers_->add("walls", K::effect, std::to_string(walls.size()) + " walls");
    if (settings.gravity_on)
      t_gravity_ = timers_->add(settings.frame_motion.kind() == TimeFunction::Kind::none
                                    ? "gravity"
                                    : "gravity + vibration (cell frame)",
                                K::effect);
    if (periodic.any()) t_periodic_ = timers_->add("periodic boundaries", K::effect);
    t_neighbor_ = timers_->add("neighbour search", K::phase);
    t_integrate_ = timers_->add("integration", K::phase);
  }
  for (auto& w : walls) w.update(time);
  std::vector<NeighborList::Record> recs =
      restart_records_set_ ? restart_records_ : neighbors.records(particles, periodic);
  std::vector<WallRecord> wall_recs =
      restart_wall_records_set_ ? restart_wall_records_ : wall_records();
  restart_records_.clear();
  restart_records_set_ = false;
  restart_wall_records_.clear();
  restart_wall_records_set_ = false;
  particles.clear_ghosts();
  sort_grains();
  if (periodic.any()) periodic.wrap(particles, wraps_);
  if (periodic.any()) periodic.make_ghosts(particles, cutoff());
  build_list(std::move(recs), std::move(wall_recs));
  if (!keep_forces) {
    // The set-up forces do not advance contact histories (as LIGGGHTS): a contact present at the
    // start counts its first step once.
    history_step_ = 0;
    compute_forces();
    history_step_ = -1;
  }
}

void DemSystem::rebuild() {
  TimerTable::Scope sc(*(timers_ ? timers_ : &dummy_timers_), timers_ ? t_neighbor_ : -1);
  std::vector<NeighborList::Record> recs = neighbors.records(particles, periodic);
  std::vector<WallRecord> wall_recs = wall_records();
  if (settings.spatial_sort) {
    particles.clear_ghosts();
    sort_grains();
  }
  if (periodic.any()) {
    periodic.wrap(particles, wraps_);
    periodic.make_ghosts(particles, cutoff());
  }
  build_list(std::move(recs), std::move(wall_recs));
}

void DemSystem::sort_grains() {
  if (!settings.spatial_sort || particles.n_total() != particles.n_local()) return;
  const std::vector<std::size_t> order = spatial_order(particles, cutoff());
  if (order.empty()) return;
  particles.permute(order);
  fluid.permute(order);
}

void DemSystem::build_list(std::vector<NeighborList::Record> recs,
                           std::vector<WallRecord> wall_recs) {
  if (settings.grain_contacts) {
    neighbors.build(particles, periodic, skin_, wraps_, settings.new_contact_theta,
                    std::move(recs));
  } else { // only the displacement reference for the periodic wrap
    neighbors.first.assign(particles.n_local() + 1, 0);
    neighbors.partner.clear();
    neighbors.state.clear();
    neighbors.skin = skin_;
    neighbors.x_at_build.assign(particles.x.begin(), particles.x.begin() + particles.n_local());
  }
  build_wall_lists(std::move(wall_recs));
  balance_threads();
  wraps_.clear();
}

void DemSystem::balance_threads() {
  // Blocks of consecutive rows with about equal numbers of list entries; small systems run on
  // one thread (a parallel region costs a few microseconds).
  const std::size_t n = particles.n_local();
  const int want = settings.threads > 0 ? settings.threads : available_threads();
  const std::size_t nt =
      std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(want), n / 1024));
  thread_blocks_.assign(nt + 1, 0);
  thread_blocks_[nt] = n;
  const std::vector<std::uint32_t>& first = neighbors.first;
  const bool have_list = first.size() == n + 1 && first[n] > 0;
  for (std::size_t t = 1; t < nt; ++t) {
    if (have_list) {
      const std::uint64_t target = std::uint64_t(first[n]) * t / nt;
      thread_blocks_[t] =
          std::size_t(std::lower_bound(first.begin(), first.end(), target) - first.begin());
    } else {
      thread_blocks_[t] = n * t / nt;
    }
    thread_blocks_[t] = std::clamp(thread_blocks_[t], thread_blocks_[t - 1], n);
  }
  deferred_.resize(nt);
  tally_.resize(nt);
  wall_totals_.resize(nt);
}

std::vector<DemSystem::WallRecord> DemSystem::wall_records() const {
  std::vector<WallRecord> out;
  for (std::size_t w = 0; w < wall_lists.size(); ++w) {
    const WallList& l = wall_lists[w];
    for (std::size_t k = 0; k < l.grain.size(); ++k)
      if (l.state[k].touching() && l.grain[k] < particles.n_local())
        out.push_back(WallRecord{std::uint32_t(w), particles.id[l.grain[k]], l.state[k]});
  }
  return out;
}

const ContactState* DemSystem::wall_contact(std::size_t w, std::size_t i) const {
  if (w >= wall_lists.size()) return nullptr;
  const WallList& l = wall_lists[w];
  const auto it = std::lower_bound(l.grain.begin(), l.grain.end(), std::uint32_t(i));
  if (it == l.grain.end() || *it != i) return nullptr;
  return &l.state[std::size_t(it - l.grain.begin())];
}

void DemSystem::build_wall_lists(std::vector<WallRecord> recs) {
  // Candidates: grains within r + skin of the wall. Until the next build a grain moves less than
  // skin/2 and the wall less than skin/2 (walls_moved_beyond_skin), so no contact is missed.
  const std::size_t n = particles.n_local();
  std::unordered_map<std::int64_t, std::size_t> history; // (wall, id) -> record
  history.reserve(recs.size() * 2);
  const std::int64_t stride = particles.max_id() + 1;
  for (std::size_t k = 0; k < recs.size(); ++k)
    history[std::int64_t(recs[k].wall) * stride + recs[k].id] = k;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    WallList& l = wall_lists[w];
    l.grain.clear();
    l.state.clear();
    l.offset_at_build = walls[w].offset;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(walls[w].separation(particles.x[i], particles.radius[i], skin_) < skin_)) continue;
      l.grain.push_back(std::uint32_t(i));
      ContactState s;
      s.theta = settings.new_contact_theta;
      if (!history.empty()) {
        const auto it = history.find(std::int64_t(w) * stride + particles.id[i]);
        if (it != history.end()) {
          s = recs[it->second].state;
          // Wall histories follow wrapped grains (rotational periodicity): rotate their shear.
          if (periodic.rotational && !wraps_.empty() && wraps_[i])
            s.shear = periodic.rotate(s.shear, wraps_[i]);
        }
      }
      l.state.push_back(s);
    }
  }
}

bool DemSystem::walls_moved_beyond_skin() const {
  const double lim = 0.25 * skin_ * skin_;
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (w < wall_lists.size() && norm2(walls[w].offset - wall_lists[w].offset_at_build) > lim)
      return true;
  return false;
}

void DemSystem::rebuild_neighbors() {
  rebuild();
}

namespace {
// One half kick with implicit drag (granular/fluid_load.h): v' = (v + h/m (f + k u))/(1 + h k/m);
// the delivered impulse h k (u - v') is accumulated for the fluid side.
inline void drag_half_kick(Vec3& v, const Vec3& f, double inv_m, double h, double k, const Vec3& u,
                           Vec3& impulse) {
  const double a = h * inv_m;
  v = (v + a * (f + k * u)) * (1.0 / (1.0 + a * k));
  impulse += (h * k) * (u - v);
}
} // namespace

void DemSystem::initial_integrate() {
  // Velocity Verlet, first half (as LIGGGHTS fix nve/sphere):
  //   v += dt/2 f/m;  x += dt v;  w += dt/2 T/I.
  const double dt = settings.dt, h = 0.5 * dt;
  Particles& p = particles;
  const int nthreads = int(thread_blocks_.size()) - 1;
  if (fluid.active()) {
    for_blocks(nthreads, p.n_local(), [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        drag_half_kick(p.v[i], p.f[i], p.inv_mass[i], h, fluid.drag_k[i], fluid.u_fluid[i],
                       fluid.drag_impulse[i]);
        p.x[i] += dt * p.v[i];
        p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
      }
    });
    return;
  }
  for_blocks(nthreads, p.n_local(), [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      p.v[i] += (h * p.inv_mass[i]) * p.f[i];
      p.x[i] += dt * p.v[i];
      p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
    }
  });
}

void DemSystem::final_integrate() {
  const double h = 0.5 * settings.dt;
  Particles& p = particles;
  const int nthreads = int(thread_blocks_.size()) - 1;
  if (fluid.active()) {
    for_blocks(nthreads, p.n_local(), [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        drag_half_kick(p.v[i], p.f[i], p.inv_mass[i], h, fluid.drag_k[i], fluid.u_fluid[i],
                       fluid.drag_impulse[i]);
        p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
      }
    });
    return;
  }
  for_blocks(nthreads, p.n_local(), [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      p.v[i] += (h * p.inv_mass[i]) * p.f[i];
      p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
    }
  });
}

void DemSystem::compute_forces() {
  Particles& p = particles;
  const int nthreads = int(thread_blocks_.size()) - 1;
  for_blocks(nthreads, p.n_total(), [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      p.f[i] = {};
      p.torque[i] = {};
    }
  });
  TimerTable& tt = timers_ ? *timers_ : dummy_timers_;
  if (settings.grain_contacts) {
    TimerTable::Scope sc(tt, timers_ ? t_pairs_ : -1);
    pair_kernel_(*this);
  } else {
    diagnostics = DemDiagnostics{};
  }
  if (periodic.any()) {
    TimerTable::Scope sc(tt, timers_ ? t_periodic_ : -1);
    periodic.fold_ghost_forces(p);
  }
  if (!walls.empty()) {
    TimerTable::Scope sc(tt, timers_ ? t_walls_ : -1);
    for (auto& w : walls) w.update(time);
    wall_fn_(*this, wall_force_);
  } else {
    diagnostics.n_wall_contacts = 0;
  }
  if (settings.gravity_on) {
    TimerTable::Scope sc(tt, timers_ ? t_gravity_ : -1);
    const Vec3 g = effective_gravity(time);
    for_blocks(nthreads, p.n_local(), [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) p.f[i] += p.mass[i] * g;
    });
  }
  if (fluid.active()) {
    if (fluid.force.size() != p.n_local() || fluid.drag_k.size() != p.n_local())
      throw std::logic_error("DemSystem: fluid load sized for a different number of grains");
    for (std::size_t i = 0; i < p.n_local(); ++i) {
      p.f[i] += fluid.force[i];
      p.torque[i] += fluid.torque[i];
    }
  }
  if (force_hook) force_hook(*this);
}

void DemSystem::step() {
  TimerTable& tt = timers_ ? *timers_ : dummy_timers_;
  {
    TimerTable::Scope sc(tt, timers_ ? t_integrate_ : -1);
    initial_integrate();
  }
  time += settings.dt;
  ++step_count;
  for (auto& w : walls) w.update(time);
  if (neighbors.needs_rebuild(particles) || walls_moved_beyond_skin()) {
    rebuild();
  } else if (periodic.any()) {
    TimerTable::Scope sc(tt, timers_ ? t_periodic_ : -1);
    periodic.update_ghosts(particles);
  }
  compute_forces();
  {
    TimerTable::Scope sc(tt, timers_ ? t_integrate_ : -1);
    final_integrate();
  }
}

double DemSystem::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < particles.n_local(); ++i)
    e += 0.5 * particles.mass[i] * norm2(particles.v[i]);
  return e;
}
double DemSystem::rotational_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < particles.n_local(); ++i)
    if (particles.inv_inertia[i] > 0)
      e += 0.5 * norm2(particles.omega[i]) / particles.inv_inertia[i];
  return e;
}
double DemSystem::gravitational_energy(double z_ref) const {
  double e = 0;
  for (std::size_t i = 0; i < particles.n_local(); ++i)
    e -= particles.mass[i] * dot(settings.gravity, particles.x[i] - Vec3{0, 0, z_ref});
  return e;
}
Vec3 DemSystem::momentum() const {
  Vec3 m{};
  for (std::size_t i = 0; i < particles.n_local(); ++i) m += particles.mass[i] * particles.v[i];
  return m;
}

} // namespace airgrain
