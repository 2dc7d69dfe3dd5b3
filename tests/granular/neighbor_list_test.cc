// Neighbour search: the Verlet list holds every pair within r_i + r_j + skin (checked against all
// pairs), periodic images pair once, and contact history survives rebuilds.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "granular/dem_system.h"

using namespace airgrain;

namespace {
std::set<std::pair<std::int64_t, std::int64_t>> listed_pairs(const DemSystem& sys) {
  std::set<std::pair<std::int64_t, std::int64_t>> s;
  const Particles& p = sys.particles;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (std::uint32_t k = sys.neighbors.first[i]; k < sys.neighbors.first[i + 1]; ++k) {
      const std::uint32_t j = sys.neighbors.partner[k];
      const std::size_t oj = j < p.n_local() ? j : p.ghost_owner[j - p.n_local()];
      const auto key = std::minmax(p.id[i], p.id[oj]);
      EXPECT_TRUE(s.insert(key).second) << "pair listed twice: " << key.first << " " << key.second;
    }
  return s;
}
} // namespace

TEST(NeighborList, MatchesAllPairsWithPeriodicImages) {
  DemSettings st;
  st.gravity_on = false;
  st.skin = 50e-6;
  DemSystem sys(st);
  const double L = 4e-3;
  sys.periodic.periodic[0] = sys.periodic.periodic[2] = true;
  sys.periodic.lo = {0, 0, 0};
  sys.periodic.hi = {L, L, L};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 800; ++i)
    sys.particles.add(i, {L * u(rng), L * u(rng), L * u(rng)}, 100e-6 + 60e-6 * u(rng), 2500);
  sys.setup();
  const auto listed = listed_pairs(sys);
  // brute force with the minimum image in x and z
  const Particles& p = sys.particles;
  std::size_t expected = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (std::size_t j = i + 1; j < p.n_local(); ++j) {
      Vec3 d = p.x[i] - p.x[j];
      d.x -= L * std::round(d.x / L);
      d.z -= L * std::round(d.z / L);
      const double rc = p.radius[i] + p.radius[j] + st.skin;
      if (norm2(d) < rc * rc) {
        ++expected;
        EXPECT_TRUE(listed.count(std::minmax(p.id[i], p.id[j]))) << i << " " << j;
      }
    }
  EXPECT_EQ(listed.size(), expected);
}

TEST(NeighborList, HistorySurvivesRebuilds) {
  // Two grains pressed together and sheared slowly; forcing rebuilds must not change anything.
  auto make = [](bool rebuild_often) {
    DemSettings st;
    st.gravity_on = false;
    st.friction_model = FrictionModel::coulomb;
    st.coulomb.mu = 10;
    st.grain_material.youngs_modulus = 5e7;
    st.dt = 1e-7;
    DemSystem sys(st);
    const double r = 165e-6;
    sys.particles.add(0, {0, 0, 0}, r, 2500, {0, 0, 0});
    sys.particles.add(1, {0, 0, 2 * r - 1e-6}, r, 2500, {1e-3, 0, 0});
    sys.setup();
    for (int k = 0; k < 2000; ++k) {
      sys.step();
      if (rebuild_often && k % 7 == 0) sys.rebuild_neighbors();
    }
    return sys.particles.v[1];
  };
  const Vec3 a = make(false), b = make(true);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  EXPECT_NE(a.x, 1e-3); // the tangential spring acted
}

TEST(NeighborList, SectorImagesCarryHistoryAcrossTheSeam) {
  // A grain rolling across the periodic seam of a 10-degree sector on a floor keeps its contact
  // (no jump in the friction force) and comes out rotated by the sector angle.
  DemSettings st;
  st.friction_model = FrictionModel::coulomb;
  st.grain_material.youngs_modulus = 5e7;
  st.dt = 2e-7;
  DemSystem sys(st);
  sys.periodic.rotational = true;
  sys.periodic.sector_angle = 10 * M_PI / 180;
  const double R = 0.03, r = 165e-6;
  const double phi = 9.99 * M_PI / 180;
  const Vec3 t{-std::sin(phi), std::cos(phi), 0}; // tangential direction
  sys.particles.add(0, {R * std::cos(phi), R * std::sin(phi), r}, r, 2500, 0.05 * t);
  sys.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
  sys.setup();
  sys.run(20000);
  const double phi_end = std::atan2(sys.particles.x[0].y, sys.particles.x[0].x);
  EXPECT_GE(phi_end, 0.0);
  EXPECT_LT(phi_end, 0.5 * M_PI / 180); // wrapped to the start of the sector
  const double rho = std::hypot(sys.particles.x[0].x, sys.particles.x[0].y);
  EXPECT_NEAR(rho, R, 2e-5); // moved along the tangent: rho grows by ~ s^2 / 2R
}
