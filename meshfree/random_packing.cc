#include "meshfree/random_packing.h"

#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "meshfree/grain_forces.h"
#include "meshfree/periodic_cell.h"

namespace airgrain::meshfree {

std::vector<Grain<3>> random_packing(int n, double c, double d, unsigned seed, double min_gap,
                                     double& edge) {
  if (n < 1 || !(c > 0 && c < 0.5))
    throw std::invalid_argument("random packing: needs grains >= 1 and 0 < solid fraction < 0.5");
  edge = d * std::cbrt(n * M_PI / (6.0 * c));
  std::mt19937 gen(seed);
  auto uniform = [&gen] { return (gen() + 0.5) / 4294967296.0; }; // (0, 1), platform independent
  std::vector<Grain<3>> g(static_cast<std::size_t>(n));
  for (auto& gi : g) {
    gi.radius = d / 2;
    for (int a = 0; a < 3; ++a) gi.centre[a] = uniform() * edge;
  }
  auto wrap = [edge](Point<3>& x) {
    for (int a = 0; a < 3; ++a) x[a] -= edge * std::floor(x[a] / edge);
  };
  auto image = [edge](Point<3> r) { // minimum image
    for (int a = 0; a < 3; ++a) r[a] -= edge * std::round(r[a] / edge);
    return r;
  };
  const double reach = (1 + min_gap) * d;
  for (int sweep = 0; sweep < 100000; ++sweep) {
    bool moved = false;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Point<3> r = image(g[j].centre - g[i].centre);
        const double dist = r.norm();
        if (dist >= reach) continue;
        // push both apart by half the deficit plus 10^-3 d (so that the sweeps end); coincident
        // centres are split along x
        const Point<3> e = dist > 1e-12 * d ? Point<3>(r / dist) : Point<3>::UnitX();
        const double push = 0.5 * (reach - dist) + 1e-3 * d;
        g[i].centre -= push * e;
        g[j].centre += push * e;
        wrap(g[i].centre);
        wrap(g[j].centre);
        moved = true;
      }
    if (!moved) return g;
  }
  throw std::runtime_error("random packing: overlaps left after 10^5 sweeps (solid fraction " +
                           std::to_string(c) + ")");
}

RandomPackingResult random_packing_flow(const RandomPackingCase& c) {
  const auto start = std::chrono::steady_clock::now();
  const double d = 1, mu = 1, f = 1;
  RandomPackingResult r;
  r.grains = random_packing(c.grains, c.solid_fraction, d, c.packing_seed, c.min_gap, r.edge);
  const double v_cell = std::pow(r.edge, 3), v_grain = M_PI / 6 * d * d * d;
  r.solid_fraction = c.grains * v_grain / v_cell;
  CloudSettings<3> s;
  s.box = Point<3>::Constant(r.edge);
  s.spacing = d / c.nodes_per_diameter;
  s.seed = c.node_seed;
  s.surface_layers = c.surface_layers;
  auto cloud = generate_nodes(s, r.grains);
  find_neighbours(cloud, stencil_size(3, c.order),
                  static_cast<int>(c.boundary_stencil_factor * monomial_count(3, c.order)),
                  static_cast<int>(c.near_surface_stencil_factor * monomial_count(3, c.order)));
  const auto ops = build_operators(cloud, c.order);
  r.nodes = cloud.size();
  FlowSettings fs;
  fs.viscosity = mu;
  fs.body_force = {f, 0, 0}; // -<dp/dx> = f: the pressure drop per length
  fs.tolerance = 1e-8;
  fs.wall_pressure_stencil_factor = c.wall_pressure_stencil_factor;
  fs.wall_pressure = WallPressure::extrapolation;
  fs.solver = c.solver;
  fs.steady_schur = c.steady_schur;
  VmsFlow<3> flow(cloud, ops, fs);
  flow.grains = r.grains;
  const CloudInterpolator<3> sample(cloud, c.order);
  const int m = static_cast<int>(std::ceil(2 * r.edge / s.spacing)); // h/2 sampling grid
  const ReynoldsTarget target = reynolds_target(c, d);
  const auto reached = solve_at_reynolds(flow, target, [&](const VmsFlow<3>& fl) {
    return cell_average(sample, cloud, r.grains, fl.u[0], m);
  });
  r.superficial_velocity = reached.superficial_velocity;
  r.reynolds = reached.reynolds;
  r.density = reached.density;
  r.picard_iterations = reached.picard_iterations;
  r.pseudo_steps = reached.pseudo_steps;
  r.pressure_gradient = f;
  const auto loads = grain_loads(flow, r.grains);
  double sum = 0, sum2 = 0;
  for (const auto& F : loads.force) {
    r.drag.push_back(F[0]);
    sum += F[0];
    sum2 += F[0] * F[0];
  }
  const double n = c.grains;
  r.mean_drag = sum / n;
  r.drag_spread = std::sqrt(std::max(0.0, sum2 / n - r.mean_drag * r.mean_drag));
  const double v_air = v_cell - n * v_grain;
  r.force_balance_error = std::abs(sum - f * v_air) / (f * v_air);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

} // namespace airgrain::meshfree
