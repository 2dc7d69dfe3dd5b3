// An elastic, frictionless gas of Hertz spheres in a fully periodic box conserves its energy to the
// integrator's error bound over 1e5 steps; momentum is conserved to round-off.
#include <gtest/gtest.h>

#include <random>

#include "granular/dem_system.h"
#include "granular/time_step.h"
#include "tests/measured.h"

using namespace airgrain;

namespace {
// Elastic potential energy of the Hertz contacts: U = (8/15) Y* sqrt(R*) delta^(5/2).
double hertz_energy(const DemSystem& sys) {
  const Particles& p = sys.particles;
  const double y =
      effective_youngs_modulus(sys.settings.grain_material, sys.settings.grain_material);
  double u = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (std::uint32_t k = sys.neighbors.first[i]; k < sys.neighbors.first[i + 1]; ++k) {
      const std::uint32_t j = sys.neighbors.partner[k];
      const double d = p.radius[i] + p.radius[j] - norm(p.x[i] - p.x[j]);
      if (d > 0) {
        const double r = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
        u += 8.0 / 15.0 * y * std::sqrt(r) * std::pow(d, 2.5);
      }
    }
  return u;
}
} // namespace

TEST(ElasticGas, EnergyAndMomentumConserved) {
  DemSettings s;
  s.gravity_on = false;
  s.friction_model = FrictionModel::none;
  s.grain_material.restitution = 1.0;
  s.grain_material.youngs_modulus = 5e7;
  DemSystem sys(s);
  const double r = 165e-6, L = 20 * 2 * r;
  sys.periodic.periodic[0] = sys.periodic.periodic[1] = sys.periodic.periodic[2] = true;
  sys.periodic.lo = {0, 0, 0};
  sys.periodic.hi = {L, L, L};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  // 1000 grains on a lattice (solid fraction 0.065), random velocities ~ 0.5 m/s
  int id = 0;
  for (int a = 0; a < 10; ++a)
    for (int b = 0; b < 10; ++b)
      for (int c = 0; c < 10; ++c)
        sys.particles.add(id++, {(a + 0.5) * L / 10, (b + 0.5) * L / 10, (c + 0.5) * L / 10}, r,
                          2500, {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)});
  const TimeStepLimits lim = time_step_limits(sys, 1.5);
  sys.settings.dt = lim.contact_time / 40;
  sys.setup();
  const double e0 = sys.kinetic_energy() + hertz_energy(sys);
  const Vec3 p0 = sys.momentum();
  double worst = 0;
  for (int block = 0; block < 100; ++block) {
    sys.run(1000);
    const double e = sys.kinetic_energy() + hertz_energy(sys);
    worst = std::max(worst, std::abs(e - e0) / e0);
  }
  const Vec3 p1 = sys.momentum();
  // Velocity Verlet is symplectic: its energy error stays bounded, of order (omega dt)^2 for the
  // stiffest contact (omega = pi / t_c), here (pi/40)^2 / 8 ~ 8e-4 at the peak of a collision,
  // averaged over the few grains in contact at once; with the Hertz force's non-smooth onset
  // adding O(dt/t_c)^(5/2) per collision. 1e-3 relative over 1e5 steps bounds both.
  EXPECT_LT(worst, 1e-3);
  airgrain::testing::report_measured("elastic gas: max relative energy error over 1e5 steps", worst,
                                     0, 1e-3, "velocity Verlet error bound");
  // Pair forces are equal and opposite and ghost forces fold back exactly: momentum to round-off.
  const double pscale = 1000 * sys.particles.mass[0] * 0.5;
  EXPECT_LT(norm(p1 - p0) / pscale, 1e-12);
  airgrain::testing::report_measured("elastic gas: momentum change / |p| scale",
                                     norm(p1 - p0) / pscale, 0, 1e-12, "conservation law");
  EXPECT_GT(sys.neighbors.builds, 10); // the gas really moved through rebuilds and images
}
