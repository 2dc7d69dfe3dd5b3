// Hard cases: initial overlaps of 10 % of the diameter relax without an explosion (no grain gains
// more speed than the stored elastic energy allows), and a fill reaches its target without
// overlaps.
#include <gtest/gtest.h>

#include <random>

#include "granular/dem_system.h"
#include "granular/dump_io.h"
#include "granular/fill.h"
#include "granular/time_step.h"
#include "tests/measured.h"

using namespace airgrain;

TEST(HardCases, TenPercentOverlapsRelaxWithoutExplosion) {
  DemSettings s;
  s.grain_material.youngs_modulus = 5e7;
  s.grain_material.restitution = 0.9;
  s.friction_model = FrictionModel::velocity_weakening;
  s.gravity_on = false;
  DemSystem sys(s);
  const double r = 165e-6, d = 2 * r, a = 0.9 * d; // cubic lattice, 10 % overlap with 6 neighbours
  int id = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) sys.particles.add(id++, {i * a, j * a, k * a}, r, 2500);
  const TimeStepLimits lim = time_step_limits(sys, 1.0);
  sys.settings.dt = 0.5 * lim.max_dt();
  sys.setup();
  // Stored elastic energy: 3 contacts per grain (interior), U = (8/15) Y* sqrt(R*) delta^(5/2).
  const double y = effective_youngs_modulus(s.grain_material, s.grain_material);
  const double u_contact = 8.0 / 15.0 * y * std::sqrt(0.5 * r) * std::pow(0.1 * d, 2.5);
  const double m = sys.particles.mass[0];
  double vmax = 0;
  for (int k = 0; k < 20000; ++k) {
    sys.step();
    if (k % 100 == 0)
      for (std::size_t i = 0; i < sys.particles.n_local(); ++i) {
        ASSERT_TRUE(isfinite(sys.particles.x[i]) && isfinite(sys.particles.v[i])) << "grain " << i;
        vmax = std::max(vmax, norm(sys.particles.v[i]));
      }
  }
  // No grain can take more than all the energy of its 6 contacts (energy conservation bound):
  const double v_bound = std::sqrt(2 * 6 * u_contact / m);
  EXPECT_LT(vmax, v_bound);
  EXPECT_LT(sys.diagnostics.max_overlap_ratio, 0.02); // relaxed: no lasting deep overlaps
  airgrain::testing::report_measured("10% initial overlap: max grain speed / energy bound",
                                     vmax / v_bound, 0, 1, "energy conservation");
}

TEST(Fill, ReachesTargetWithoutOverlaps) {
  for (auto kind : {SizeDistribution::monodisperse, SizeDistribution::uniform}) {
    DemSystem sys(DemSettings{});
    FillRegion region;
    region.shape = FillRegion::Shape::sector;
    region.r_inner = 0.03;
    region.r_outer = 0.0321;
    region.sector_angle = 5 * M_PI / 180;
    region.lo = {-1, -1, 0};
    region.hi = {1, 1, 0.005};
    GrainSizes sizes;
    sizes.kind = kind;
    const FillResult res = fill_region(sys, region, sizes, 0.5, 11);
    const Particles& p = sys.particles;
    EXPECT_EQ(p.n_local(), res.n_grains);
    // the count is the target fraction of the region volume, to one grain
    EXPECT_NEAR(double(res.n_grains), 0.5 * region.volume() / sizes.mean_volume(), 1.0);
    // grains lie inside the region, whose column may have grown to fill_height (FCC lattice
    // sites lost at the curved walls are made up above)
    FillRegion column = region;
    column.hi.z = res.fill_height + 1e-3; // the top is free; walls and floor are tested
    for (std::size_t i = 0; i < p.n_local(); ++i) {
      ASSERT_TRUE(column.contains(p.x[i], p.radius[i] * 0.999)) << i;
      for (std::size_t j = i + 1; j < p.n_local(); ++j) {
        ASSERT_GE(norm(p.x[i] - p.x[j]), p.radius[i] + p.radius[j]) << i << " " << j;
        // nor across the periodic seam of the sector (images rotated by +- the sector angle)
        for (double a : {region.sector_angle, -region.sector_angle}) {
          const Vec3 img{std::cos(a) * p.x[j].x - std::sin(a) * p.x[j].y,
                         std::sin(a) * p.x[j].x + std::cos(a) * p.x[j].y, p.x[j].z};
          ASSERT_GE(norm(p.x[i] - img), p.radius[i] + p.radius[j]) << "seam " << i << " " << j;
        }
      }
    }
  }
}

TEST(DumpIo, RoundTripIsExact) {
  Particles p;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 50; ++i)
    p.add(100 + i, {u(rng), u(rng), u(rng)}, 1e-4 * (1.5 + u(rng)), 2500, {u(rng), u(rng), u(rng)},
          {u(rng), u(rng), u(rng)});
  const std::string path = ::testing::TempDir() + "/airgrain_dump_test.dump";
  write_dump(path, p, 42, {-1, -1, -1}, {1, 1, 1}, "pp ff ff");
  const DumpFrame f = read_dump(path);
  ASSERT_EQ(f.grains.size(), 50u);
  EXPECT_EQ(f.timestep, 42);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(f.grains[i].id, p.id[i]);
    EXPECT_EQ(f.grains[i].x.x, p.x[i].x); // %.17g round-trips doubles exactly
    EXPECT_EQ(f.grains[i].v.z, p.v[i].z);
    EXPECT_EQ(f.grains[i].omega.y, p.omega[i].y);
    EXPECT_EQ(f.grains[i].radius, p.radius[i]);
  }
}

TEST(TimeStep, RayleighAndHertzTimesOfGlassBeads) {
  // t_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766) for r = 165 um glass: G = 63e9 / 2.44
  const Material g = Material::glass_beads();
  const double expect_tr =
      M_PI * 165e-6 * std::sqrt(2500 / (63e9 / 2.44)) / (0.1631 * 0.22 + 0.8766);
  EXPECT_NEAR(rayleigh_time(165e-6, g), expect_tr, 1e-12 * expect_tr);
  EXPECT_NEAR(rayleigh_time(165e-6, g), 1.774e-7, 1e-9); // hand value, DESIGN 3.3 check
  DemSettings s;
  DemSystem sys(s);
  sys.particles.add(0, {0, 0, 0}, 165e-6, 2500);
  const TimeStepLimits lim = time_step_limits(sys, 0.5);
  EXPECT_NEAR(lim.max_dt(), 0.2 * expect_tr, 1e-15); // the Rayleigh limit binds for stiff glass
  EXPECT_GT(lim.contact_time, 1e-6);
}
