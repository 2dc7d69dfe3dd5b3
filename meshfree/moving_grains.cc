#include "meshfree/moving_grains.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "meshfree/interpolation.h"

namespace airgrain::meshfree {

template <int dim>
MovingGrainFlow<dim>::MovingGrainFlow(const MovingCloudSettings<dim>& settings,
                                      const FlowSettings& flow,
                                      const std::vector<Grain<dim>>& grains, long long cloud_seed)
    : settings_(settings), flow_settings_(flow), grains_(grains) {
  if (!(settings.regeneration_distance > 0))
    throw std::invalid_argument("MovingGrainFlow: regeneration distance must be > 0");
  settings_.cloud.surface_layers = std::max(1, settings_.cloud.surface_layers);
  flow_settings_.wall_pressure = WallPressure::extrapolation;
  if (settings_.check_tries > 0 &&
      !(settings_.check_window > 0 && settings_.check_window < settings_.check_steps))
    throw std::invalid_argument("MovingGrainFlow: need 0 < check window < check steps");
  generate(cloud_seed);
}

template <int dim> double MovingGrainFlow<dim>::displacement_since_generation() const {
  double d = 0;
  const NodeCloud<dim>& c = *cloud_;
  for (std::size_t g = 0; g < grains_.size(); ++g)
    d = std::max(d, c.difference(grains_[g].centre, generated_at_[g].centre).norm());
  return d;
}

template <int dim> bool MovingGrainFlow<dim>::move_grains(const std::vector<Grain<dim>>& grains) {
  if (grains.size() != grains_.size())
    throw std::invalid_argument("MovingGrainFlow: the number of grains changed");
  grains_ = grains;
  flow_->grains = grains_;
  if (displacement_since_generation() <= settings_.regeneration_distance * cloud_->spacing())
    return false;
  generate();
  return true;
}

template <int dim> int MovingGrainFlow<dim>::advance() {
  const auto start = std::chrono::steady_clock::now();
  flow_->grains = grains_;
  const int used = flow_->advance();
  flow_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return used;
}

template <int dim> void MovingGrainFlow<dim>::set_time_step(double dt) {
  flow_settings_.dt = dt;
  flow_->set_settings(flow_settings_);
  flow_->steps = 0;
}

template <int dim> typename MovingGrainFlow<dim>::State MovingGrainFlow<dim>::state() const {
  State s;
  s.u = flow_->u;
  s.u_old = flow_->previous_velocity();
  s.fine_scale = flow_->fine_scale;
  s.p = flow_->p;
  s.time = flow_->time;
  s.steps = flow_->steps;
  s.regenerations = regenerations_;
  s.cloud_seed = cloud_seed();
  return s;
}

template <int dim> void MovingGrainFlow<dim>::restore(const State& s) {
  const auto n = static_cast<Eigen::Index>(cloud_->size());
  bool sizes_match = s.p.size() == n;
  for (int c = 0; c < dim; ++c)
    sizes_match = sizes_match && s.u[c].size() == n && s.fine_scale[c].size() == n &&
                  (s.steps == 0 || s.u_old[c].size() == n);
  if (!sizes_match)
    throw std::invalid_argument("MovingGrainFlow::restore: fields of " +
                                std::to_string(s.p.size()) + " nodes for a cloud of " +
                                std::to_string(n) + " nodes (not the checkpoint's cloud)");
  flow_->u = s.u;
  flow_->p = s.p;
  flow_->fine_scale = s.fine_scale;
  if (s.steps > 0) flow_->set_previous_velocity(s.u_old);
  flow_->time = s.time;
  flow_->steps = s.steps;
  regenerations_ = s.regenerations;
}

template <int dim> void MovingGrainFlow<dim>::generate(long long forced_seed) {
  const auto start = std::chrono::steady_clock::now();
  const int m = settings_.order;
  std::unique_ptr<NodeCloud<dim>> cloud;
  std::unique_ptr<DifferentialOperators<dim>> ops;
  std::unique_ptr<VmsFlow<dim>> flow;
  auto build = [&](unsigned seed) {
    CloudSettings<dim> cs = settings_.cloud;
    cs.seed = seed;
    cloud = std::make_unique<NodeCloud<dim>>(generate_nodes(cs, grains_));
    find_neighbours(*cloud, static_cast<int>(settings_.stencil_factor * stencil_size(dim, m)),
                    static_cast<int>(settings_.boundary_stencil_factor * monomial_count(dim, m)));
    ops = std::make_unique<DifferentialOperators<dim>>(build_operators(*cloud, m));
    flow = std::make_unique<VmsFlow<dim>>(*cloud, *ops, flow_settings_);
    flow->grains = grains_;
  };
  const bool check = forced_seed < 0 && settings_.check_tries > 0 &&
                     flow_settings_.model == FlowModel::stokes && flow_settings_.dt > 0 &&
                     (flow_settings_.solver == LinearSolver::direct ||
                      flow_settings_.solver == LinearSolver::trilinos_block);
  if (!check) {
    build(forced_seed >= 0 ? unsigned(forced_seed) : settings_.cloud.seed);
  } else {
    // the cloud check (MovingCloudSettings): the next seed while the step map grows
    double best_growth = 0;
    unsigned best_seed = settings_.cloud.seed;
    bool passed = false;
    checks_.last_growths.clear();
    checks_.last_mode_at.clear();
    for (int k = 0; k < settings_.check_tries && !passed; ++k) {
      const unsigned seed = settings_.cloud.seed + unsigned(k);
      build(seed);
      Eigen::VectorXd mode;
      const double g =
          flow->perturbation_growth(settings_.check_steps, settings_.check_window, 7, &mode);
      ++checks_.checked;
      checks_.last_growths.push_back(g);
      Eigen::Index top = 0;
      mode.maxCoeff(&top);
      std::array<double, 3> at{0, 0, 0};
      for (int a = 0; a < dim; ++a) at[a] = cloud->x[top][a];
      checks_.last_mode_at.push_back(at);
      passed = g <= settings_.check_max_growth;
      if (!passed) ++checks_.rejected;
      if (k == 0 || g < best_growth) {
        best_growth = g;
        best_seed = seed;
      }
    }
    if (!passed) {
      ++checks_.unresolved;
      build(best_seed);
    }
    checks_.largest_accepted_growth = std::max(checks_.largest_accepted_growth, best_growth);
  }
  flow->grains = grains_;
  if (flow_) {
    // Carry u and p onto the new nodes by the order-m GMLS fit of the old ones; the boundary
    // values (no-slip, pressure planes) are imposed again by the next step.
    const CloudInterpolator<dim> fit(*cloud_, m);
    std::vector<int> node;
    Eigen::VectorXd w;
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      fit.weights(cloud->x[i], node, w);
      for (std::size_t j = 0; j < node.size(); ++j) {
        for (int c = 0; c < dim; ++c) flow->u[c][i] += w[j] * flow_->u[c][node[j]];
        flow->p[i] += w[j] * flow_->p[node[j]];
      }
    }
    flow->time = flow_->time;
    // flow->steps stays 0: the next step is BDF1 (the old nodes' history is not carried)
    ++regenerations_;
  }
  flow_ = std::move(flow); // the old flow refers to the old cloud: replace it first
  ops_ = std::move(ops);
  cloud_ = std::move(cloud);
  generated_at_ = grains_;
  regeneration_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template class MovingGrainFlow<2>;
template class MovingGrainFlow<3>;

} // namespace airgrain::meshfree
