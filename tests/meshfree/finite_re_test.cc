// Drag at finite Reynolds number (issue #7, item 4): steady Navier-Stokes through the simple cubic
// sphere array (meshfree/periodic_array.h) with under-relaxed Picard iterations that reuse the LU
// factorization (FlowSettings::relaxation, refactorization_interval), and the pressure drop through
// a fixed random packing against Ergun (1952) (meshfree/random_packing.h).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coupled/air_forces.h"
#include "meshfree/periodic_array.h"
#include "meshfree/random_packing.h"
#include "tests/measured.h"
#include "tests/meshfree/closure_gradient.h"

using namespace airgrain::meshfree;
using airgrain::meshfree::test_closures::closure_gradient;

namespace {
PeriodicArrayResult array_at(double re) {
  PeriodicArrayCase pc;
  pc.solid_fraction = 0.343;
  pc.nodes_per_diameter = 8;
  pc.reynolds = re;
  pc.density_updates = 0; // rho from the Stokes velocity: the Re reached is reported
  pc.relaxation = 0.7;
  pc.refactorization_interval = 3;
  return periodic_array_drag(pc);
}

double ergun_gradient(double rho, double mu, double phi, double d, double u) {
  return closure_gradient(airgrain::DragModel::ergun, rho, mu, phi, d, u);
}
} // namespace

TEST(FiniteReynolds, SphereArrayDragRisesWithReynoldsNumberAndConservesMomentum) {
  // c = 0.343, 8 nodes per diameter: Stokes K within 10 % of Zick & Homsy (docs/meshfree.md §4)
  const double k0 = array_at(0).drag_factor;
  std::vector<double> re, k;
  for (double target : {1.0, 2.0, 5.0, 10.0}) {
    const auto r = array_at(target);
    re.push_back(r.reynolds);
    k.push_back(r.drag_factor);
    const std::string tag = "Re=" + std::to_string(r.reynolds).substr(0, 4);
    std::printf("sphere array c=0.343: Re %.3f K %.4f K/K0 %.4f (%d Picard iterations)\n",
                r.reynolds, r.drag_factor, r.drag_factor / k0, r.picard_iterations);
    // 3 %: the Stokes balance at this resolution is 2.0 %; measured 2.0, 1.9, 1.6, 0.5 %
    airgrain::testing::report_measured("meshfree sphere-array momentum balance, c=0.343, " + tag,
                                       r.force_balance_error, 0, 0.03,
                                       "conservation: traction = f V_air");
    EXPECT_LT(r.force_balance_error, 0.03) << tag;
  }
  // inertia raises the drag at every step
  EXPECT_GT(k[0], k0);
  for (std::size_t i = 1; i < k.size(); ++i) EXPECT_GT(k[i], k[i - 1]) << "Re " << re[i];
  // Flow-reversal symmetry of the cubic array (flow along a lattice axis) makes K even in U, so
  // K - K0 ~ Re^2 as Re -> 0; Hill, Koch & Ladd (2001) find the growth turning linear at Re = O(1).
  // The local exponent between Re = 1 and 2 must lie between those limits (measured 1.5).
  const double n = std::log((k[1] - k0) / (k[0] - k0)) / std::log(re[1] / re[0]);
  airgrain::testing::report_measured("meshfree sphere-array exponent of K-K0 in Re (1..2)", n, 1.5,
                                     0.6, "symmetry: 2 as Re->0; 1 at Re=O(1) (Hill et al. 2001)");
  EXPECT_GT(n, 0.9);
  EXPECT_LT(n, 2.1);
  // An isolated sphere (Schiller & Naumann: 1 + 0.15 Re^0.687 = 1.69 at Re 9) gains far more than
  // a dense ordered array, whose gaps screen the wake: the measured rise at Re ~ 9 must stay below
  // half of the isolated sphere's (measured 7.4 % against 69 %)
  const double sn = 1 + 0.15 * std::pow(re[3], 0.687);
  airgrain::testing::report_measured("meshfree sphere-array (K/K0-1) over Schiller-Naumann's, Re~9",
                                     (k[3] / k0 - 1) / (sn - 1), 0, 0.5,
                                     "Schiller & Naumann 1933 (isolated sphere): upper bound");
  EXPECT_LT(k[3] / k0 - 1, 0.5 * (sn - 1));
}

TEST(FiniteReynolds, NewtonReachesThePicardSolutionFasterAndGoesFurther) {
  // Newton (FlowSettings::newton_after = 0, no under-relaxation) solves the same discrete
  // equations as Picard: the same K to the iteration tolerance (1e-8 relative change; 1e-4 allows
  // for the different last iterates), in fewer iterations (measured 6 against 20 at Re 4.8)
  auto newton_at = [](double re) {
    PeriodicArrayCase pc;
    pc.solid_fraction = 0.343;
    pc.nodes_per_diameter = 8;
    pc.reynolds = re;
    pc.density_updates = 0;
    pc.relaxation = 1;
    pc.newton_after = 0;
    return periodic_array_drag(pc);
  };
  const auto picard = array_at(5.0), newton = newton_at(5.0);
  std::printf("Re %.3f: Picard K %.5f (%d iterations), Newton K %.5f (%d iterations)\n",
              picard.reynolds, picard.drag_factor, picard.picard_iterations, newton.drag_factor,
              newton.picard_iterations);
  EXPECT_NEAR(newton.drag_factor / picard.drag_factor, 1.0, 1e-4);
  EXPECT_LT(newton.picard_iterations, picard.picard_iterations);
  // Re 12 aimed at from the Stokes flow: Picard does not converge in 60 iterations (§5b); Newton
  // reaches Re ~ 10.7 (measured 11 iterations), conserving momentum as at lower Re (3 %, above)
  const auto far = newton_at(12.0);
  std::printf("Newton, Re %.3f: K %.4f (%d iterations), balance %.4f\n", far.reynolds,
              far.drag_factor, far.picard_iterations, far.force_balance_error);
  airgrain::testing::report_measured("meshfree sphere-array momentum balance, Newton Re~10.7",
                                     far.force_balance_error, 0, 0.03,
                                     "conservation: traction = f V_air");
  EXPECT_LT(far.force_balance_error, 0.03);
  EXPECT_GT(far.reynolds, 10.0);
  EXPECT_GT(far.drag_factor, newton.drag_factor); // inertia raises the drag further
}

TEST(FiniteReynolds, NearSurfaceStencilsMakeTheArrayStableAndReachPoreReynoldsNumber35) {
  // The default cloud's semi-discrete Stokes operator has growing modes at the near-surface pore
  // nodes (measured fastest +65.5 nu/h^2); the wider near-surface stencils and surface-pressure
  // fit remove them all (measured -0.49 nu/h^2, the slowest decaying mode): a sign test, the
  // spectrum of a consistent, stable discretization of the Stokes operator is in the left half
  auto cloud_case = [](double near_surface, double wall_fit) {
    PeriodicArrayCase pc;
    pc.solid_fraction = 0.343;
    pc.nodes_per_diameter = 8;
    pc.near_surface_stencil_factor = near_surface;
    pc.wall_pressure_stencil_factor = wall_fit;
    return pc;
  };
  const double old_rate = periodic_array_stokes_growth_rate(cloud_case(0, 1));
  const double new_rate = periodic_array_stokes_growth_rate(cloud_case(3, 2));
  std::printf("fastest Stokes growth rate [nu/h^2]: default %.3g, near-surface stencils %.3g\n",
              old_rate, new_rate);
  EXPECT_GT(old_rate, 1.0);
  EXPECT_LT(new_rate, 0.0);
  airgrain::testing::report_measured("meshfree array Stokes growth rate, near-surface stencils",
                                     new_rate, -0.5, 0.5, "sign: stable spectrum is negative");
  // Newton from the Stokes flow (no density updates: the Re reached is reported) with 4 x
  // monomials near the surface: converges up to target Re 30, i.e. Re = rho U d / mu ~ 27 on the
  // superficial velocity, ~ 41 on the mean pore velocity U / (1 - c) (paper: ~ 35). The default
  // stencils do not converge above Re ~ 11 (test above)
  std::vector<double> k;
  for (double target : {0.0, 10.0, 20.0, 30.0}) {
    PeriodicArrayCase pc = cloud_case(4, 2);
    pc.reynolds = target;
    pc.density_updates = 0;
    pc.relaxation = 1;
    pc.newton_after = 0;
    const auto r = periodic_array_drag(pc);
    std::printf("near-surface stencils: target %.0f Re %.3f K %.4f (%d Newton iterations), "
                "balance %.4f\n",
                target, r.reynolds, r.drag_factor, r.picard_iterations, r.force_balance_error);
    ASSERT_GE(r.picard_iterations, 0) << "target Re " << target; // converged
    // 15 %: the wider near-surface stencils smooth the near-wall Laplacian, so the traction
    // misses more of f V_air than with the default (2 %); measured 11.5-12.4 % at Re 0-27, and it
    // falls under refinement (3 x monomials, Stokes: 6.9, 4.9, 3.8 % at 8, 10, 12 per diameter)
    EXPECT_LT(r.force_balance_error, 0.15) << "target Re " << target;
    if (!k.empty()) EXPECT_GT(r.drag_factor, k.back()) << "target Re " << target;
    k.push_back(r.drag_factor);
    if (target == 30.0) {
      airgrain::testing::report_measured("meshfree array pore Re reached, near-surface stencils",
                                         r.reynolds / (1 - 0.343), 41, 6,
                                         "issue #7 hard case: pore Re ~ 35 stays stable");
      EXPECT_GT(r.reynolds / (1 - 0.343), 35.0);
    }
  }
}

TEST(RandomPacking, GeneratorIsReproducibleAndFreeOfOverlaps) {
  double edge = 0, edge2 = 0;
  const auto a = random_packing(16, 0.35, 1.0, 7, 0.05, edge);
  const auto b = random_packing(16, 0.35, 1.0, 7, 0.05, edge2);
  ASSERT_EQ(a.size(), 16u);
  EXPECT_DOUBLE_EQ(edge, edge2);
  EXPECT_NEAR(16 * M_PI / 6 / std::pow(edge, 3), 0.35, 1e-12);
  double closest = 1e9;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre, b[i].centre);
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      Point<3> r = a[j].centre - a[i].centre;
      for (int k = 0; k < 3; ++k) r[k] -= edge * std::round(r[k] / edge);
      closest = std::min(closest, r.norm());
    }
  }
  EXPECT_GE(closest, 1.05 - 1e-9); // the minimum gap 0.05 d
}

TEST(RandomPacking, StokesPressureDropMatchesErgun) {
  // 8 spheres at c = 0.3 with surface gaps >= 0.1 d (= h/2 at 5 nodes per diameter), three packings
  double sum = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    RandomPackingCase pc;
    pc.grains = 8;
    pc.solid_fraction = 0.3;
    pc.min_gap = 0.1;
    pc.packing_seed = seed;
    pc.nodes_per_diameter = 5;
    const auto r = random_packing_flow(pc);
    const double ratio =
        r.pressure_gradient / ergun_gradient(1, 1, 1 - r.solid_fraction, 1, r.superficial_velocity);
    sum += ratio;
    // 5 %: measured 0.4-3.1 % on these packings
    airgrain::testing::report_measured(
        "meshfree packing momentum balance, seed " + std::to_string(seed), r.force_balance_error, 0,
        0.05, "conservation: sum of drags = f V_air");
    EXPECT_LT(r.force_balance_error, 0.05);
  }
  const double mean = sum / 3;
  // Ergun within 15 % (the tolerance). Measured 1.08, 1.02, 1.11 (mean 1.07). Not an
  // asymptotic result: at 4 and 6 nodes per diameter seed 1 gives 1.24 and 1.20, and Ergun's 150
  // is itself 17-23 % below the lattice-Boltzmann random-array fits (Carman-Kozeny 180; Koch &
  // Hill 2001); see docs/meshfree.md §6.
  airgrain::testing::report_measured("meshfree packing -dp/dx / Ergun, c=0.3, 5/diameter, 3 seeds",
                                     mean, 1, 0.15, "Ergun 1952 via coupled/air_forces.h");
  EXPECT_NEAR(mean, 1, 0.15);
}

TEST(RandomPacking, ResolvedStokesPressureDropApproachesTheLatticeBoltzmannFit) {
  // c = 0.35 with gaps >= 0.05 d, the block solver (UMFPACK fails at 10 nodes per diameter here).
  // Measured (docs/meshfree.md §6): -dp/dx / Ergun 1.056, 1.164, 1.241 at 6, 8, 10 per diameter,
  // rising towards the lattice-Boltzmann fit of Beetstra et al. (1.316 x Ergun at this c):
  // 0.885 and 0.943 of it at 8 and 10 per diameter.
  double ratio[2];
  int k = 0;
  for (double n : {8.0, 10.0}) {
    RandomPackingCase pc;
    pc.grains = 8;
    pc.solid_fraction = 0.35;
    pc.min_gap = 0.05;
    pc.packing_seed = 1;
    pc.nodes_per_diameter = n;
    pc.solver = LinearSolver::trilinos_block;
    // SIMPLE + I/mu converges up to 10 per diameter here and is 2.5-4x faster than the default
    // least-squares commutator at 8-10 (docs/meshfree.md §5); the commutator's own packing run
    // is the slow meshfree_packing_refinement_test
    pc.steady_schur = SchurApproximation::viscous;
    const auto r = random_packing_flow(pc);
    ratio[k++] =
        r.pressure_gradient / closure_gradient(airgrain::DragModel::beetstra, 1, 1,
                                               1 - r.solid_fraction, 1, r.superficial_velocity);
    // 5 %: measured 0.6 % and 1.5 %
    EXPECT_LT(r.force_balance_error, 0.05) << n;
  }
  // the pressure drop rises with resolution (the gaps of 0.05 d are below h = 0.1 d) ...
  EXPECT_GT(ratio[1], ratio[0] + 0.02);
  // ... and at 10 per diameter lies within 10 % of the fit: -6 % of it is the resolution still
  // missing (the ratio rose 6.5 % from 8 to 10), the rest the scatter between 8-sphere packings
  // (+-5 % at c = 0.3) and the fit's own accuracy; Ergun itself lies 24 % below
  airgrain::testing::report_measured(
      "meshfree packing -dp/dx / Beetstra (LB fit), c=0.35, 10/diameter", ratio[1], 1, 0.10,
      "Beetstra, van der Hoef & Kuipers 2007 via coupled/air_forces.h");
  EXPECT_NEAR(ratio[1], 1, 0.10);
}
