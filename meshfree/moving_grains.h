#pragma once
// Air resolved around grains that move (DESIGN.md §3.5; issue #7, items 1 and 3): the node cloud
// of node_cloud.h follows the grains by regeneration.
//
// Rule (documented in docs/meshfree.md, "Moving grains"): between regenerations the nodes stay
// where they were generated and the no-slip condition u = U + omega x (x - X) uses the grains'
// current velocities on the surface nodes generated around their positions at the last
// generation. As soon as some grain has moved by more than `regeneration_distance` h since then,
// the whole cloud, its stencils and the GMLS operators are rebuilt around the current positions,
// and velocity and pressure are carried onto the new nodes by the order-m GMLS fit of the old
// ones (interpolation.h). The carried velocity is not exactly solenoidal on the new cloud, and the
// BDF2 history of the old nodes is not carried: the step after a regeneration is BDF1, the ones
// after it BDF2 again. With the default 0.25 h a surface node is never more than h/4 off the true
// surface, well inside the h/2 node-free shell of node_cloud.h, so that no pore node ever lies
// inside a grain. Optionally (MovingCloudSettings::check_tries) every generated cloud is checked
// for a growing mode of its air step and generated again with another lattice seed if it has
// one (docs/meshfree.md §7b, "Narrow throats").
#include <array>
#include <memory>
#include <vector>

#include "meshfree/gmls.h"
#include "meshfree/grain_forces.h"
#include "meshfree/node_cloud.h"
#include "meshfree/vms_flow.h"

namespace airgrain::meshfree {

// The near-surface treatment of the 3D fix (docs/meshfree.md) is required here: with the normal
// momentum pressure condition at the surface nodes the carried fields blow up within a few
// regenerations (measured: the drag of tests/meshfree/moving_grains_test.cc reaches 1e9 after
// three), with the extrapolated surface pressure, a layer of pore nodes at R + h/2 and wide
// one-sided stencils they stay smooth. The constructor therefore sets flow.wall_pressure =
// extrapolation.
template <int dim> struct MovingCloudSettings {
  CloudSettings<dim> cloud;            // cloud.surface_layers: at least 1 is enforced
  int order = 2;                       // GMLS polynomial order
  double boundary_stencil_factor = 3;  // one-sided stencils: this many x the monomials (>= k)
  double stencil_factor = 1;           // pore-node stencils: this many x stencil_size(dim, m)
  double regeneration_distance = 0.25; // in units of h
  // Cloud check (unsteady Stokes, direct or block solver; docs/meshfree.md §7b): a cloud
  // whose step map at the current dt has a growing mode is not used. After each generation a
  // random perturbation of the homogeneous problem is run for check_steps BDF steps
  // (VmsFlow::perturbation_growth); if its |u|_2 grew over the last check_window of them by more
  // than check_max_growth, the cloud is generated again with the next lattice jitter seed
  // (cloud.seed + 1, + 2, ...: a deterministic, slightly different lattice around the same
  // grains), at most check_tries clouds in all; if none passes, the one with the least growth is
  // used and counted as unresolved. 0 tries: no check (the rule before).
  int check_tries = 0;
  int check_steps = 60;
  int check_window = 20;
  double check_max_growth = 1.0;
};

// What the cloud checks found (MovingCloudSettings::check_tries).
struct CloudCheckCounts {
  int checked = 0;    // clouds generated and checked
  int rejected = 0;   // of them, found growing (a generation with another seed followed)
  int unresolved = 0; // generations where every try grew (the least growing cloud was used)
  double largest_accepted_growth = 0;
  std::vector<double> last_growths; // of the tries of the last checked generation, in order
  // where the perturbation was largest after the last step of each of these tries (m; z = 0 in
  // 2D): in a growing cloud, where its growing mode lives
  std::vector<std::array<double, 3>> last_mode_at;
};

template <int dim> class MovingGrainFlow {
public:
  // cloud_seed >= 0 (a restart): the first cloud is generated with this lattice seed and not
  // checked, as the checkpointed run had it (State::cloud_seed)
  MovingGrainFlow(const MovingCloudSettings<dim>& settings, const FlowSettings& flow,
                  const std::vector<Grain<dim>>& grains, long long cloud_seed = -1);

  // New positions and rigid-body velocities of the grains (same order and number as at
  // construction); regenerates the cloud when the rule above says so. Returns true if it did.
  bool move_grains(const std::vector<Grain<dim>>& grains);

  // One time step of the air with the current grain velocities on the surface nodes; returns the
  // Picard iterations (-1: no convergence).
  int advance();

  // A new time step for the air: the next step is BDF1 (the history was taken at the old dt).
  void set_time_step(double dt);

  // Force and torque of the air on every grain (grain_forces.h).
  GrainLoads<dim> loads() const { return grain_loads(*flow_, grains_); }

  const VmsFlow<dim>& flow() const { return *flow_; }
  const NodeCloud<dim>& cloud() const { return *cloud_; }
  const std::vector<Grain<dim>>& grains() const { return grains_; }
  int regenerations() const { return regenerations_; }
  const CloudCheckCounts& cloud_checks() const { return checks_; }
  // the lattice jitter seed of the current cloud (cloud.seed unless a check rejected it)
  unsigned cloud_seed() const { return cloud_->settings.seed; }
  // Largest displacement of a grain since the last generation (minimum image), m.
  double displacement_since_generation() const;
  // Wall time of the regenerations (nodes, stencils, operators, carrying the fields), s.
  double regeneration_seconds() const { return regeneration_seconds_; }
  // Wall time of the air steps (assembly and solves), s.
  double flow_seconds() const { return flow_seconds_; }

  // Restart (meshfree/scene_run.cc): the grains the current cloud was generated around — a flow
  // constructed around the same grains has the same nodes, the generation being deterministic —
  // and the flow's state to put back on it: u, p, the BDF2 history u^{n-1}, the fine scales u'
  // (the first Picard iteration of a step advects with u_h + u' of the step before), the air
  // time, the step count since the last BDF1 restart (0: the next step is BDF1) and the
  // regeneration count. Throws std::invalid_argument when the field sizes do not match the cloud.
  struct State {
    std::array<Eigen::VectorXd, dim> u, u_old, fine_scale;
    Eigen::VectorXd p;
    double time = 0;
    int steps = 0, regenerations = 0;
    long long cloud_seed = -1; // the current cloud's lattice seed (-1: unknown, cloud.seed)
  };
  const std::vector<Grain<dim>>& generated_at() const { return generated_at_; }
  State state() const;
  void restore(const State& s);

private:
  void generate(long long forced_seed = -1);

  MovingCloudSettings<dim> settings_;
  FlowSettings flow_settings_;
  std::vector<Grain<dim>> grains_, generated_at_;
  std::unique_ptr<NodeCloud<dim>> cloud_;
  std::unique_ptr<DifferentialOperators<dim>> ops_;
  std::unique_ptr<VmsFlow<dim>> flow_;
  int regenerations_ = 0;
  CloudCheckCounts checks_;
  double regeneration_seconds_ = 0, flow_seconds_ = 0;
};

} // namespace airgrain::meshfree
