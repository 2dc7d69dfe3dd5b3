#include "meshfree/periodic_cell.h"

#include <algorithm>
#include <stdexcept>

namespace airgrain::meshfree {

double cell_average(const CloudInterpolator<3>& sample, const NodeCloud<3>& cloud,
                    const std::vector<Grain<3>>& grains, const Eigen::VectorXd& field, int m) {
  const Point<3>& box = cloud.settings.box;
  double q = 0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) {
        const Point<3> y((i + 0.5) * box[0] / m, (j + 0.5) * box[1] / m, (k + 0.5) * box[2] / m);
        bool in_air = true;
        for (const auto& g : grains)
          if (cloud.difference(y, g.centre).norm() <= g.radius) {
            in_air = false;
            break;
          }
        if (in_air) q += sample(field, y);
      }
  return q / (double(m) * m * m);
}

ReynoldsReached solve_at_reynolds(VmsFlow<3>& flow, const ReynoldsTarget& target,
                                  const std::function<double(const VmsFlow<3>&)>& superficial) {
  const FlowSettings base = flow.settings();
  const double mu = base.viscosity;
  FlowSettings stokes = base;
  stokes.model = FlowModel::stokes;
  stokes.density = 1;
  flow.set_settings(stokes);
  ReynoldsReached r;
  const int solves = target.reynolds > 0 ? 2 + target.density_updates : 1;
  for (int solve = 0; solve < solves; ++solve) {
    if (solve > 0) {
      r.density *= target.reynolds / r.reynolds; // fixed point on rho for the target Re
      FlowSettings next = base;
      next.model = FlowModel::navier_stokes;
      next.density = r.density;
      next.relaxation = target.relaxation;
      next.max_iterations = target.max_iterations;
      next.refactorization_interval = target.refactorization_interval;
      next.newton_after = target.newton_after;
      flow.set_settings(next);
    }
    if (solve > 0 && target.pseudo_cfl > 0) {
      // BDF2 in pseudo-time to the steady state
      FlowSettings marching = flow.settings();
      marching.dt = target.pseudo_cfl * flow.cloud().spacing() / r.superficial_velocity;
      flow.set_settings(marching);
      flow.steps = 0; // BDF1 start
      bool steady = false;
      for (int step = 0; step < target.max_steps && !steady; ++step) {
        const auto before = flow.u;
        const int used = flow.advance();
        if (used < 0)
          throw std::runtime_error("pseudo-time step: Picard iterations did not converge");
        r.picard_iterations += used;
        ++r.pseudo_steps;
        double change = 0, scale = 1e-300;
        for (int c = 0; c < 3; ++c) {
          change = std::max(change, (flow.u[c] - before[c]).cwiseAbs().maxCoeff());
          scale = std::max(scale, flow.u[c].cwiseAbs().maxCoeff());
        }
        steady = change < target.steady_tolerance * scale;
      }
      if (!steady) throw std::runtime_error("pseudo-time marching: no steady state");
      marching.dt = 0;
      flow.set_settings(marching);
    } else {
      const int used = flow.advance();
      if (used < 0) throw std::runtime_error("steady flow: Picard iterations did not converge");
      if (solve > 0) r.picard_iterations += used;
    }
    r.superficial_velocity = superficial(flow);
    r.reynolds = r.density * r.superficial_velocity * target.length / mu;
  }
  return r;
}

} // namespace airgrain::meshfree
