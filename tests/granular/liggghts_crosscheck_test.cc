// LIGGGHTS cross-check (issue 2, item 5; DESIGN.md §3.3): the same grains, contact model
// (`pair_style gran model hertz tangential history`, `fix wall/gran` on a primitive plane), dt and
// a few hundred steps run in airgrain and in LIGGGHTS 3.8 (Debian `liggghts`) give the same
// positions, velocities and spins. The script, the setting-by-setting mapping and the measured
// differences are in docs/liggghts_crosscheck.md.
//
// The cases go from exact to statistical:
//  1. one grain, oblique and spinning, bouncing on the floor under gravity (slides, then sticks);
//  2. two unequal grains colliding obliquely with spins, no gravity (pair law, both lever arms);
//  3. three grains thrown at the walls of the annular cell: outer and inner cylinder, a lid;
//  4. a settling polydisperse bed of 300 grains, periodic in x and y, on the floor.
// In 1-3 nothing is chaotic: both codes evaluate the same formulas in nearly the same order, so
// they agree to a few units of round-off; in 4 round-off differences (another summation order of
// the contact forces) grow through the contact network but stay far below any physical scale over
// 500 steps. Every case compares each dumped step, so a failure names the first step that diverged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "granular/dem_system.h"
#include "granular/fill.h"
#include "tests/granular/liggghts_runner.h"
#include "tests/measured.h"

using namespace airgrain;
using airgrain::testing::LiggghtsOptions;
using airgrain::testing::LiggghtsResult;
using airgrain::testing::report_measured;

namespace {

constexpr double kRadius = 165e-6; // 330 µm glass beads (DESIGN.md §3.1)

// Reduced-stiffness glass (E = 5e7 Pa, so that a contact lasts ~25 steps of 1 µs), e = 0.9,
// mu = 0.5; the force limit, tangential damping, Tsuji's beta(e) and the cap on the spring alone
// as LIGGGHTS has them.
DemSettings crosscheck_settings() {
  DemSettings s;
  s.dt = 1e-6;
  s.gravity = {0, 0, -9.81};
  s.gravity_on = true;
  s.normal_model = NormalModel::hertz;
  s.friction_model = FrictionModel::coulomb;
  s.coulomb.mu = 0.5;
  s.grain_material = Material{2500.0, 5e7, 0.22, 0.9};
  s.wall_material = s.grain_material;
  s.limit_normal_force = true;
  s.tangential_damping = true;
  s.restitution_mapping = RestitutionMapping::liggghts;
  s.tangential_cap = TangentialCap::liggghts;
  return s;
}

// Largest per-grain differences of one frame (grains matched by id; periodic directions by the
// minimum image, since LIGGGHTS wraps positions into its box).
struct Difference {
  double dx = 0, dv = 0, dw = 0;
  std::int64_t id_x = -1, id_v = -1, id_w = -1;
};

Difference compare(const DemSystem& sys, const DumpFrame& frame) {
  const Particles& p = sys.particles;
  std::map<std::int64_t, const DumpGrain*> by_id;
  for (const DumpGrain& g : frame.grains) by_id[g.id] = &g;
  EXPECT_EQ(frame.grains.size(), p.n_local()) << "LIGGGHTS lost or gained grains";
  Difference d;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    auto it = by_id.find(p.id[i]);
    if (it == by_id.end()) {
      ADD_FAILURE() << "grain " << p.id[i] << " missing in LIGGGHTS's dump";
      continue;
    }
    const DumpGrain& g = *it->second;
    Vec3 dx = p.x[i] - g.x;
    for (int k = 0; k < 3; ++k)
      if (sys.periodic.periodic[k]) {
        const double l = sys.periodic.hi[k] - sys.periodic.lo[k];
        dx[k] -= l * std::round(dx[k] / l);
      }
    const double ex = norm(dx), ev = norm(p.v[i] - g.v), ew = norm(p.omega[i] - g.omega);
    if (ex > d.dx) d.dx = ex, d.id_x = p.id[i];
    if (ev > d.dv) d.dv = ev, d.id_v = p.id[i];
    if (ew > d.dw) d.dw = ew, d.id_w = p.id[i];
  }
  return d;
}

double rms(const std::vector<Vec3>& a, std::size_t n) {
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += norm2(a[i]);
  return std::sqrt(s / double(std::max<std::size_t>(n, 1)));
}

// Runs `steps` steps of `sys` (not yet set up: fresh contact histories, as LIGGGHTS's read_data
// gives) in both codes and compares at every LIGGGHTS dump. The differences are made relative to
// scales of the motion itself: positions to the largest displacement of any grain over the run,
// velocities and spins to the largest rms over the dumped frames.
struct CrossRun {
  Difference worst; // absolute maxima over all frames
  double rel_x = 0, rel_v = 0, rel_w = 0;
  double displacement = 0, v_rms = 0, w_rms = 0;
  std::int64_t first_step_v_above = -1; // first dumped step where |dv| > 1e-12 v_rms (diagnosis)
  std::vector<std::pair<std::int64_t, Difference>> history;
  double liggghts_seconds = 0;
};

CrossRun cross_run(DemSystem& sys, std::int64_t steps, std::int64_t dump_every) {
  LiggghtsOptions opt;
  opt.dump_every = dump_every;
  const LiggghtsResult lr = airgrain::testing::run_liggghts(sys, steps, opt);
  CrossRun c;
  c.liggghts_seconds = lr.loop_seconds;
  const std::vector<Vec3> x0(sys.particles.x.begin(),
                             sys.particles.x.begin() + sys.particles.n_local());
  std::vector<Vec3> x_unwrapped = x0; // airgrain wraps periodic positions too: follow the motion
  sys.setup();
  for (const DumpFrame& f : lr.frames) {
    const std::int64_t target = f.timestep;
    std::vector<Vec3> before(sys.particles.x.begin(),
                             sys.particles.x.begin() + sys.particles.n_local());
    while (sys.step_count < target) {
      before.assign(sys.particles.x.begin(), sys.particles.x.begin() + sys.particles.n_local());
      sys.step();
      for (std::size_t i = 0; i < sys.particles.n_local(); ++i) {
        Vec3 d = sys.particles.x[i] - before[i];
        for (int k = 0; k < 3; ++k)
          if (sys.periodic.periodic[k]) {
            const double l = sys.periodic.hi[k] - sys.periodic.lo[k];
            d[k] -= l * std::round(d[k] / l);
          }
        x_unwrapped[i] += d;
      }
    }
    const Difference d = compare(sys, f);
    c.history.emplace_back(target, d);
    c.v_rms = std::max(c.v_rms, rms(sys.particles.v, sys.particles.n_local()));
    c.w_rms = std::max(c.w_rms, rms(sys.particles.omega, sys.particles.n_local()));
    if (d.dx > c.worst.dx) c.worst.dx = d.dx, c.worst.id_x = d.id_x;
    if (d.dv > c.worst.dv) c.worst.dv = d.dv, c.worst.id_v = d.id_v;
    if (d.dw > c.worst.dw) c.worst.dw = d.dw, c.worst.id_w = d.id_w;
  }
  for (std::size_t i = 0; i < x0.size(); ++i)
    c.displacement = std::max(c.displacement, norm(x_unwrapped[i] - x0[i]));
  c.rel_x = c.worst.dx / c.displacement;
  c.rel_v = c.worst.dv / c.v_rms;
  c.rel_w = c.w_rms > 0 ? c.worst.dw / c.w_rms : 0;
  for (const auto& [step, d] : c.history)
    if (d.dv > 1e-12 * c.v_rms) {
      c.first_step_v_above = step;
      break;
    }
  return c;
}

std::string describe(const CrossRun& c) {
  char b[600];
  std::snprintf(b, sizeof b,
                "max |dx| %.3e m (grain %lld) = %.3e of the largest displacement %.3e m; "
                "max |dv| %.3e m/s (grain %lld) = %.3e of v_rms %.3e m/s; "
                "max |dw| %.3e rad/s (grain %lld) = %.3e of w_rms %.3e rad/s; "
                "|dv| first above 1e-12 v_rms at step %lld",
                c.worst.dx, (long long)c.worst.id_x, c.rel_x, c.displacement, c.worst.dv,
                (long long)c.worst.id_v, c.rel_v, c.v_rms, c.worst.dw, (long long)c.worst.id_w,
                c.rel_w, c.w_rms, (long long)c.first_step_v_above);
  return b;
}

void print_history(const CrossRun& c, std::size_t every = 1) {
  for (std::size_t k = 0; k < c.history.size(); k += every)
    std::printf("  step %5lld  |dx| %.3e  |dv| %.3e  |dw| %.3e\n", (long long)c.history[k].first,
                c.history[k].second.dx, c.history[k].second.dv, c.history[k].second.dw);
}

#define SKIP_WITHOUT_LIGGGHTS()                                                                    \
  do {                                                                                             \
    if (!airgrain::testing::liggghts_available())                                                  \
      GTEST_SKIP() << "liggghts is not installed (no `liggghts` on PATH, $AIRGRAIN_LIGGGHTS "      \
                      "unset): the cross-check needs the Debian package `liggghts`";               \
  } while (0)

} // namespace

// One grain, 10 µm above the floor, falling at 0.5 m/s with 0.32 m/s sideways and a spin: it
// slides, the friction spins it up until the contact point sticks, and it leaves at e ~ 0.9.
TEST(LiggghtsCrossCheck, SingleGrainBouncingOnTheFloor) {
  SKIP_WITHOUT_LIGGGHTS();
  DemSystem sys(crosscheck_settings());
  sys.particles.add(1, {0, 0, kRadius + 10e-6}, kRadius, 2500, {0.3, 0.1, -0.5}, {100, -300, 50});
  sys.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  const CrossRun c = cross_run(sys, 300, 1);
  std::printf("single grain on the floor: %s\n", describe(c).c_str());
  if (c.rel_v > 1e-10) print_history(c);
  // Same formulas evaluated in the same order up to the association of a few sums (F = F_n n + F_t
  // and the gravity added after the wall force in both): a few ulps per step over 300 steps of a
  // non-chaotic contact; 1e-10 leaves room for another libm/compiler while any modelling difference
  // (a lever arm, a damping coefficient, a history update) shows at 1e-6 or above.
  const double tol = 1e-10;
  EXPECT_LT(c.rel_x, tol) << describe(c);
  EXPECT_LT(c.rel_v, tol) << describe(c);
  EXPECT_LT(c.rel_w, tol) << describe(c);
  report_measured("LIGGGHTS cross-check, grain on floor: max|dx|/displacement", c.rel_x, 0, tol,
                  "LIGGGHTS 3.8, same scene");
  report_measured("LIGGGHTS cross-check, grain on floor: max|dv|/v_rms", c.rel_v, 0, tol,
                  "LIGGGHTS 3.8, same scene");
  report_measured("LIGGGHTS cross-check, grain on floor: max|dw|/w_rms", c.rel_w, 0, tol,
                  "LIGGGHTS 3.8, same scene");
}

// Two unequal grains (r = 165 and 120 µm), off-centre by 40 % of the radius sum, approaching at
// 0.6 m/s with spins about all axes: Hertz with R* and m* of the pair, the history spring capped
// by mu F_n, torques through both lever arms.
TEST(LiggghtsCrossCheck, TwoGrainsCollidingObliquelyWithFriction) {
  SKIP_WITHOUT_LIGGGHTS();
  DemSettings s = crosscheck_settings();
  s.gravity_on = false;
  DemSystem sys(s);
  const double r2 = 120e-6, gap = 8e-6, offset = 0.4 * (kRadius + r2);
  const double sep = std::sqrt(std::pow(kRadius + r2, 2) - offset * offset) + gap;
  sys.particles.add(1, {0, 0, 1e-3}, kRadius, 2500, {0.3, 0.05, 0.0}, {200, -150, 400});
  sys.particles.add(2, {sep, offset, 1e-3}, r2, 2500, {-0.3, 0.0, 0.02}, {-100, 300, -250});
  const CrossRun c = cross_run(sys, 300, 1);
  std::printf("two grains, oblique: %s\n", describe(c).c_str());
  if (c.rel_v > 1e-10) print_history(c);
  const double tol = 1e-10; // the reason of the single-grain case: no chaos, round-off only
  EXPECT_LT(c.rel_x, tol) << describe(c);
  EXPECT_LT(c.rel_v, tol) << describe(c);
  EXPECT_LT(c.rel_w, tol) << describe(c);
  report_measured("LIGGGHTS cross-check, oblique pair: max|dx|/displacement", c.rel_x, 0, tol,
                  "LIGGGHTS 3.8, same scene");
  report_measured("LIGGGHTS cross-check, oblique pair: max|dv|/v_rms", c.rel_v, 0, tol,
                  "LIGGGHTS 3.8, same scene");
  report_measured("LIGGGHTS cross-check, oblique pair: max|dw|/w_rms", c.rel_w, 0, tol,
                  "LIGGGHTS 3.8, same scene");
}

// The walls of the annular cell: three grains thrown at the outer cylinder (grains inside), the
// inner cylinder (grains outside) and a lid facing down, under gravity (LIGGGHTS primitive
// zcylinder and zplane walls).
TEST(LiggghtsCrossCheck, GrainsAgainstCylinderWallsAndALid) {
  SKIP_WITHOUT_LIGGGHTS();
  DemSystem sys(crosscheck_settings());
  sys.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  sys.walls.push_back(Wall::cylinder("outer", 2e-3, true));
  sys.walls.push_back(Wall::cylinder("inner", 1e-3, false));
  sys.walls.push_back(Wall::plane("lid", {0, 0, 3e-3}, {0, 0, -1}));
  const double gap = 5e-6;
  sys.particles.add(1, {2e-3 - kRadius - gap, 0, 1e-3}, kRadius, 2500, {0.5, 0.2, 0.1},
                    {100, -300, 50});
  sys.particles.add(2, {0, -1e-3 - kRadius - gap, 1e-3}, kRadius, 2500, {0.1, 0.5, 0.1},
                    {-200, 100, 300});
  sys.particles.add(3, {0, 1.5e-3, 3e-3 - kRadius - gap}, kRadius, 2500, {0.1, 0.1, 0.5},
                    {50, 200, -100});
  const CrossRun c = cross_run(sys, 200, 1);
  std::printf("cylinder walls and lid: %s\n", describe(c).c_str());
  if (c.rel_v > 1e-10) print_history(c);
  // As for the floor; the cylinder's normal (x/rho, y/rho) is rounded differently in the two
  // codes, which shows as ~1e-14 instead of ~1e-16.
  const double tol = 1e-10;
  EXPECT_LT(c.rel_x, tol) << describe(c);
  EXPECT_LT(c.rel_v, tol) << describe(c);
  EXPECT_LT(c.rel_w, tol) << describe(c);
  report_measured("LIGGGHTS cross-check, cylinder walls: max|dv|/v_rms", c.rel_v, 0, tol,
                  "LIGGGHTS 3.8, same scene");
  report_measured("LIGGGHTS cross-check, cylinder walls: max|dw|/w_rms", c.rel_w, 0, tol,
                  "LIGGGHTS 3.8, same scene");
}

// 300 polydisperse beads (330 ± 55 µm, uniform) poured into a 2.64 mm square column, periodic in x
// and y, on the floor, thrown in with random velocities (±0.2 m/s, 0.2 m/s downwards): airgrain
// lets them collide, fall and pile up for 30 ms, exports the still-settling packing (read_data;
// ~200 contacts, a third of the grains on the floor), and both codes run it 500 more steps from
// fresh contact histories.
TEST(LiggghtsCrossCheck, SettlingPolydisperseBedPeriodicInXY) {
  SKIP_WITHOUT_LIGGGHTS();
  const DemSettings s = crosscheck_settings();
  const double l = 8 * 2 * kRadius;
  DemSystem pour(s);
  pour.periodic.periodic[0] = pour.periodic.periodic[1] = true;
  pour.periodic.lo = {0, 0, -1};
  pour.periodic.hi = {l, l, 1};
  pour.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  FillRegion region;
  region.lo = {0, 0, 0};
  region.hi = {l, l, 20 * 2 * kRadius};
  GrainSizes sizes;
  sizes.kind = SizeDistribution::uniform;
  sizes.diameter = 2 * kRadius;
  sizes.spread = 55e-6;
  fill_region(pour, region, sizes, 0, 12345, 1, 300);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (Vec3& v : pour.particles.v) v = {u(rng), u(rng), u(rng) - 0.2};
  pour.setup();
  pour.run(30000);

  // The exported state: positions, velocities, spins, radii; no contact history (read_data has
  // none), so airgrain restarts from a fresh system too.
  DemSystem sys(s);
  sys.periodic = pour.periodic;
  sys.walls = pour.walls;
  const Particles& q = pour.particles;
  std::size_t in_contact_with_floor = 0;
  for (std::size_t i = 0; i < q.n_local(); ++i) {
    sys.particles.add(q.id[i], q.x[i], q.radius[i], 2500, q.v[i], q.omega[i]);
    if (q.x[i].z < q.radius[i]) ++in_contact_with_floor;
  }
  const CrossRun c = cross_run(sys, 500, 25);
  std::printf("settling bed (%zu grains, %zu contacts, %zu on the floor at export; v_rms %.3g "
              "m/s): %s\n",
              sys.particles.n_local(), pour.diagnostics.n_contacts, in_contact_with_floor, c.v_rms,
              describe(c).c_str());
  print_history(c, 4);
  std::printf("  LIGGGHTS loop time %.3g s\n", c.liggghts_seconds);
  ASSERT_GT(pour.diagnostics.n_contacts, 100u) << "the exported bed should be in contact";
  // Round-off differences (another order of summing the contact forces on a grain, ~1e-16
  // relative) are amplified by the contact network, the chaos of many-body collisions; measured:
  // 3e-12 of v_rms after 100 steps, 2e-11 after 500 (about a factor 10 per 250 steps). 1e-8
  // leaves 2.5 decades for another seed of round-off while a real difference in the model gives
  // 1e-3 and more (a tangential lever arm of r instead of r - delta/2 and a history spring updated
  // once more at set-up: 4e-2, docs/liggghts_crosscheck.md). The bound holds for this length of
  // run: twice as many steps would need a hundred times more.
  const double tol = 1e-8;
  EXPECT_LT(c.rel_x, tol) << describe(c);
  EXPECT_LT(c.rel_v, tol) << describe(c);
  EXPECT_LT(c.rel_w, tol) << describe(c);
  report_measured("LIGGGHTS cross-check, settling bed: max|dx|/displacement", c.rel_x, 0, tol,
                  "LIGGGHTS 3.8, same packing");
  report_measured("LIGGGHTS cross-check, settling bed: max|dv|/v_rms", c.rel_v, 0, tol,
                  "LIGGGHTS 3.8, same packing");
  report_measured("LIGGGHTS cross-check, settling bed: max|dw|/w_rms", c.rel_w, 0, tol,
                  "LIGGGHTS 3.8, same packing");
}

// The runner refuses what LIGGGHTS cannot reproduce instead of running a different model.
TEST(LiggghtsCrossCheck, RunnerRefusesSettingsLiggghtsCannotExpress) {
  DemSettings s = crosscheck_settings();
  s.restitution_mapping = RestitutionMapping::exact;
  DemSystem sys(s);
  sys.particles.add(1, {0, 0, kRadius}, kRadius, 2500);
  EXPECT_THROW(airgrain::testing::liggghts_script(sys, 10, "d", "o"), std::invalid_argument);
  sys.settings.restitution_mapping = RestitutionMapping::liggghts;
  sys.settings.friction_model = FrictionModel::velocity_weakening;
  EXPECT_THROW(airgrain::testing::liggghts_script(sys, 10, "d", "o"), std::invalid_argument);
  sys.settings.friction_model = FrictionModel::coulomb;
  sys.settings.tangential_cap = TangentialCap::total;
  EXPECT_THROW(airgrain::testing::liggghts_script(sys, 10, "d", "o"), std::invalid_argument);
  sys.settings.tangential_cap = TangentialCap::liggghts;
  sys.walls.push_back(Wall::plane("tilted", {0, 0, 0}, {0, 0.1, 1}));
  EXPECT_THROW(airgrain::testing::liggghts_script(sys, 10, "d", "o"), std::invalid_argument);
  sys.walls.back() = Wall::plane("floor", {0, 0, 0}, {0, 0, 1});
  const std::string script = airgrain::testing::liggghts_script(sys, 10, "d", "o");
  EXPECT_NE(script.find("pair_style gran model hertz tangential history limitForce on"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("primitive type 1 zplane 0"), std::string::npos) << script;
}
