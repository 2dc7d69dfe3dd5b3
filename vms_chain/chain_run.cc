#include "vms_chain/chain_run.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include <unistd.h>

#include "analysis/plot.h"
#include "core/checkpoint_files.h"
#include "core/exit_codes.h"
#include "core/input_error.h"
#include "core/iso_time.h"
#include "core/json_writer.h"
#include "core/parameters.h"
#include "core/progress.h"
#include "core/run_directory.h"
#include "core/run_manifest.h"
#include "core/series_csv.h"
#include "core/signals.h"
#include "core/timers.h"
#include "core/version.h"
#include "vms_chain/axisymmetric_flow.h"
#include "vms_chain/chain_3d.h"
#include "vms_chain/chain_parameters.h"
#include "vms_chain/chain_pictures.h"
#include "vms_chain/cross_flow.h"
#include "vms_chain/hertz.h"
#include "vms_chain/march_checkpoint.h"

namespace airgrain::chain {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Hertz figures of the bead pair at the bead model's overlap (sphere on the mid-plane).
HertzContactPair bead_hertz(const BeadContactSettings& s) {
  return HertzContactPair::sphere_on_rigid_plane(s.radius, s.youngs_modulus, s.poisson_ratio);
}

struct HertzErrors {
  double a_force, p_force, a_overlap, p_overlap, force, shear, shear_depth;
};
HertzErrors hertz_errors(const BeadContactSettings& s, const BeadContactResult& r) {
  const HertzContactPair hz = bead_hertz(s);
  const AxisShearPeak pk = huber_max_shear(s.poisson_ratio);
  const double a = hz.contact_radius_at_force(r.force), p0 = hz.peak_pressure_at_force(r.force);
  return {r.contact_radius / a - 1,
          r.peak_pressure / p0 - 1,
          r.contact_radius / hz.contact_radius(s.approach) - 1,
          r.peak_pressure / hz.peak_pressure(s.approach) - 1,
          r.force / hz.force(s.approach) - 1,
          r.max_shear / p0 / pk.value - 1,
          r.max_shear_depth / a / pk.depth_over_a - 1};
}

void check_time_step(const ChainParameters& p, const ChainDynamicsSettings& d) {
  const double limit = chain_time_step_limit(d);
  if (d.dt > limit && !p.accept_unsafe_dt)
    throw InputError(p.source_file, "Time/time step", num(d.dt),
                     "at most " + num(limit) +
                         " s (Verlet limit 1/sqrt(k/m) of the prestressed chain), or set "
                         "Time/accept unsafe time step = true");
}

class ChainRun {
public:
  explicit ChainRun(const CommandLine& cl) : cl_(cl) {}
  int execute();

private:
  void write_manifest();
  int run_chain_study();
  int solve_cross_flow(std::vector<Vec3>& forces, std::vector<double>& times,
                       std::vector<std::vector<Vec3>>& history, int t_out,
                       std::vector<std::vector<BeadTractionSample>>* traction = nullptr);
  int run_accuracy_study();
  int run_chain_3d();
  int run_lifetime_3d(Chain3dModel& chain, const Chain3dSettings& s, const Chain3dResult& pre,
                      const Chain3dResult& air);
  int run_accuracy_study_3d();
  int run_lifetime_sweep();
  void write_history(const ChainDynamicsResult& r, const std::string& stem);

  const CommandLine& cl_;
  dealii::ParameterHandler prm_;
  ChainParameters p_;
  std::unique_ptr<RunDirectory> dir_;
  TimerTable timers_;
  Stopwatch wall_;
  std::string started_;
  // --restart DIR: the newest march checkpoint of DIR (read before anything is written)
  std::unique_ptr<Chain3dMarchState> resume_;
  std::string resume_file_;
  void read_restart(const std::string& dir);
  JsonWriter figures_; // filled by the modes, inserted into run.json
  std::vector<std::pair<std::string, double>> figure_list_;
  void figure(const std::string& k, double v) { figure_list_.emplace_back(k, v); }
};

void ChainRun::write_manifest() {
  JsonWriter j;
  j.begin_object();
  j.value("program", "airgrain-chain");
  j.value("git", git_version);
  j.value("case", p_.source_file);
  j.value("started", started_);
  j.value("ended", utc_now_iso());
  j.value("wall_seconds", wall_.seconds());
  j.begin_object("figures");
  for (const auto& [k, v] : figure_list_) j.value(k, v);
  j.end_object();
  write_time_shares(j, timers_, wall_.seconds());
  j.raw("parameters", parameters_as_json(prm_));
  j.end_object();
  write_file_atomically(dir_->file("run.json"), j.str());
}

void ChainRun::write_history(const ChainDynamicsResult& r, const std::string& stem) {
  const int n = r.displacement.empty() ? 0 : int(r.displacement.front().size());
  std::vector<std::string> cols{"time [s]"};
  for (int i = 0; i < n; ++i) cols.push_back("ux_" + std::to_string(i + 1) + " [m]");
  for (int i = 0; i < n; ++i) cols.push_back("uy_" + std::to_string(i + 1) + " [m]");
  {
    SeriesCsv csv(dir_->file(stem + ".csv"), cols);
    for (std::size_t k = 0; k < r.time.size(); ++k) {
      std::vector<double> row{r.time[k]};
      for (int i = 0; i < n; ++i) row.push_back(r.displacement[k][i].x);
      for (int i = 0; i < n; ++i) row.push_back(r.displacement[k][i].y);
      csv.row(row);
    }
  }
  write_displacement_plot(r.time, r.displacement, r.chain_lifetime, dir_->file(stem + ".png"));
}

// The 3D air flow across the chain (paper Fig. 4 a), solved once, with its outputs and figures:
// `forces` gets the per-bead forces (steady, or the mean of the time-dependent flow), `times` and
// `history` the per-step forces of a time-dependent march (empty for a steady solve). Returns 0,
// or the exit code of a flow that did not converge (its history and last state written).
int ChainRun::solve_cross_flow(std::vector<Vec3>& forces, std::vector<double>& times,
                               std::vector<std::vector<Vec3>>& history, int t_out,
                               std::vector<std::vector<BeadTractionSample>>* traction) {
  const int t_air = timers_.add("air cross flow", TimerTable::Kind::effect,
                                "Taylor-Hood 3D Stokes/Navier-Stokes across the chain (CGAL mesh)");
  CrossFlowSettings cs = p_.cross_flow;
  cs.verbose = !cl_.quiet;
  CrossFlow flow(cs);
  CrossFlowResult fr;
  {
    auto sc = timers_.scope(t_air);
    fr = flow.solve();
  }
  figure("cross_flow_converged", fr.converged ? 1 : 0);
  figure("cross_flow_dofs", fr.n_dofs);
  figure("cross_flow_cells", fr.n_cells);
  figure("cross_flow_picard_iterations", fr.picard_iterations);
  figure("cross_flow_linear_iterations", fr.linear_iterations);
  figure("cross_flow_mesh_seconds", fr.mesh_seconds);
  figure("cross_flow_wall_seconds", fr.wall_seconds);
  if (!fr.converged) {
    // the steps marched so far and the last state tell where it went wrong
    write_cross_flow_history(fr, dir_->file(""));
    if (!fr.history.empty()) flow.write_vtu(dir_->file("cross_flow.vtu"));
    write_manifest();
    std::cerr << "airgrain-chain: the air cross flow did not converge: " << fr.message << "\n";
    return exit_numerical_instability;
  }
  const double r = p_.bead.radius, f_prescribed = p_.dynamics.pressure_difference * M_PI * r * r;
  std::array<double, 3> total{0, 0, 0}, total_surface{0, 0, 0};
  forces.assign(p_.dynamics.n_beads, Vec3{0, 0, 0});
  {
    auto sc = timers_.scope(t_out);
    flow.write_vtu(dir_->file("cross_flow.vtu"));
    write_cross_flow_pictures(flow, cs.geometry, dir_->file(""));
    write_cross_flow_history(fr, dir_->file(""));
    SeriesCsv csv(dir_->file("bead_air_force.csv"),
                  {"bead", "x [m]", "F_x [N]", "F_y [N]", "F_z [N]", "F_y pressure part [N]",
                   "F_y viscous part [N]", "prescribed dp pi R^2 [N]", "F_y / prescribed"});
    for (int i = 0; i < p_.dynamics.n_beads; ++i) {
      const CrossFlowForce& f = fr.bead_force[i];
      forces[i] = {f.total[0], f.total[1], f.total[2]}; // chain frame: x along, y across
      for (int c = 0; c < 3; ++c)
        total[c] += f.total[c], total_surface[c] += f.pressure[c] + f.viscous[c];
      csv.row({double(i + 1), cs.geometry.centres[i][0], f.total[0], f.total[1], f.total[2],
               f.pressure[1], f.viscous[1], f_prescribed, f.total[1] / f_prescribed});
    }
  }
  const int n = p_.dynamics.n_beads;
  if (traction) *traction = fr.bead_traction;
  // the per-step history of the time-dependent flow (the load as the air builds up; the
  // pseudo steps of a steady solve are not a history in time)
  if (fr.pseudo_steps == 0)
    for (const CrossFlowSample& h : fr.history) {
      times.push_back(h.time);
      std::vector<Vec3> f;
      for (const auto& b : h.bead_force) f.push_back({b[0], b[1], b[2]});
      history.push_back(std::move(f));
    }
  figure("cross_flow_total_force_y_N", total[1]);
  figure("cross_flow_mean_bead_force_y_N", total[1] / n);
  figure("cross_flow_first_bead_force_y_N", fr.bead_force.front().total[1]);
  figure("cross_flow_middle_bead_force_y_N", fr.bead_force[n / 2].total[1]);
  figure("cross_flow_total_force_x_N", total[0]);
  figure("cross_flow_total_force_z_N", total[2]);
  figure("cross_flow_surface_integral_total_y_N", total_surface[1]);
  figure("prescribed_bead_force_N", f_prescribed);
  figure("cross_flow_mean_bead_force_over_prescribed", total[1] / n / f_prescribed);
  figure("cross_flow_wall_force_y_N", fr.wall_reaction[1]);
  // y momentum balance of the channel: dp A = beads + walls + net momentum outflow (+ the air's
  // rate of change of momentum, time-dependent: of the last step)
  if (fr.history.empty()) {
    figure("cross_flow_force_balance", (total[1] + fr.wall_reaction[1] + fr.convective_flux) /
                                           (p_.dynamics.pressure_difference * fr.inlet_area));
  } else {
    const CrossFlowSample& last = fr.history.back();
    figure("cross_flow_force_balance",
           (last.bead_force_y + last.wall_force_y + last.convective_flux + last.inertia_y +
            last.outlet_backflow_y + last.inlet_dynamic_y) /
               (p_.dynamics.pressure_difference * fr.inlet_area));
    figure("cross_flow_last_step_inlet_dynamic_y_N", last.inlet_dynamic_y);
  }
  if (fr.pseudo_steps > 0) {
    // the steady state by pseudo-transient continuation
    figure("cross_flow_pseudo_steps", fr.pseudo_steps);
    figure("cross_flow_steady_residual", fr.steady_residual);
    figure("cross_flow_last_pseudo_time_step_s", fr.history.back().time_step);
    figure("cross_flow_last_step_inertia_y_N", fr.history.back().inertia_y);
  } else if (!fr.history.empty()) {
    const CrossFlowSample& last = fr.history.back();
    figure("cross_flow_time_steps", fr.time_steps);
    figure("cross_flow_averaged_steps", fr.averaged_steps);
    figure("cross_flow_max_courant", fr.max_courant);
    figure("cross_flow_end_time_s", last.time);
    figure("cross_flow_last_step_bead_force_y_N", last.bead_force_y);
    figure("cross_flow_last_step_inertia_y_N", last.inertia_y);
    figure("cross_flow_last_step_outlet_backflow_y_N", last.outlet_backflow_y);
  }
  figure("cross_flow_rate_m3_per_s", fr.flow_rate);
  figure("cross_flow_mean_velocity_m_per_s", fr.mean_outlet_velocity);
  figure("cross_flow_max_speed_m_per_s", fr.max_velocity);
  // Re = rho u sigma / mu with the largest speed (in the gaps between the beads and the walls)
  const double re = cs.density * fr.max_velocity * p_.dynamics.diameter / cs.viscosity;
  figure("cross_flow_reynolds_max_speed_sigma", re);
  const double mach = fr.max_velocity / 343.0; // speed of sound in air at 20 C
  figure("cross_flow_max_mach_number", mach);
  if (mach > 0.3 || re > 1000)
    std::cerr << "airgrain-chain: warning: the air cross flow reaches Mach " << num(mach)
              << " and Re " << num(re)
              << "; the steady laminar incompressible model is outside its range there\n";
  if (!cl_.quiet)
    std::cerr << "air cross flow: " << fr.n_cells << " tetrahedra, " << fr.n_dofs << " dofs, "
              << fr.picard_iterations << " Picard iterations, " << fr.linear_iterations
              << " FGMRES iterations, " << num(fr.wall_seconds) << " s (mesh "
              << num(fr.mesh_seconds) << " s); max |u| " << num(fr.max_velocity) << " m/s, Re "
              << num(re) << "; force per bead " << num(total[1] / n)
              << " N across the chain = " << num(total[1] / n / f_prescribed)
              << " x prescribed dp pi R^2\n";
  return 0;
}

int ChainRun::run_chain_study() {
  const int t_fe = timers_.add("prestress", TimerTable::Kind::effect,
                               "Galerkin bead: mesh, active-set contact, AMG-CG");
  const int t_out = timers_.add("output", TimerTable::Kind::phase, "VTU, CSV and PNG");
  const int t_dyn = timers_.add("breakage", TimerTable::Kind::effect,
                                "rigid-bead chain under the air load (FE contact modulus)");
  const int t_dem = timers_.add("hertz chain", TimerTable::Kind::effect,
                                "the same chain with granular/'s Hertz-Mindlin laws");
  const bool quiet = cl_.quiet;

  // 1. Prestress: the Galerkin bead at the overlap, and at (1 +- 5 %) the overlap for the tangent
  // normal stiffness.
  BeadContactModel bead(p_.bead);
  BeadContactResult res;
  double k_fe = 0;
  {
    auto sc = timers_.scope(t_fe);
    res = bead.solve();
    // central difference over +-5 % of the overlap (wide enough that the discrete steps of the
    // active set average out; the O(h^2) bias for F ~ delta^(3/2) is 1e-4)
    BeadContactSettings lo = p_.bead, hi = p_.bead;
    lo.approach *= 0.95;
    hi.approach *= 1.05;
    BeadContactModel b_lo(lo), b_hi(hi);
    const double f_lo = b_lo.solve().force, f_hi = b_hi.solve().force;
    // dF/d(delta) of the pair: the pair's overlap is twice the approach
    k_fe = (f_hi - f_lo) / (2.0 * (hi.approach - lo.approach));
  }
  if (!res.converged) {
    std::cerr << "airgrain-chain: the contact active set did not settle in "
              << res.active_set_iterations << " iterations\n";
    return exit_numerical_instability;
  }
  const HertzContactPair pair = HertzContactPair::equal_spheres(
      p_.bead.radius, p_.bead.youngs_modulus, p_.bead.poisson_ratio);
  const HertzErrors e = hertz_errors(p_.bead, res);
  const double delta = p_.dynamics.overlap;
  const double k_hertz = pair.normal_stiffness(delta);
  const double kt_mindlin = mindlin_tangential_stiffness(res.contact_radius, p_.bead.youngs_modulus,
                                                         p_.bead.poisson_ratio);
  const double kt_granular = 8.0 *
                             effective_shear_modulus(p_.dynamics.material, p_.dynamics.material) *
                             std::sqrt(pair.r_eff * delta);
  {
    auto sc = timers_.scope(t_out);
    bead.write_vtu(dir_->file("bead_prestress.vtu"));
    write_stress_pictures(bead, {p_.dynamics.n_beads, p_.bead.radius, delta}, dir_->file(""));
    // Per contact: every contact of the chain (supports included) carries the same solution.
    SeriesCsv csv(dir_->file("contacts.csv"),
                  {"contact", "x [m]", "contact radius [m]", "peak pressure [Pa]", "force [N]",
                   "Hertz contact radius [m]", "Hertz peak pressure [Pa]", "Hertz force [N]",
                   "FE normal stiffness [N/m]", "Hertz normal stiffness [N/m]",
                   "Mindlin tangential stiffness [N/m]"});
    const int n = p_.dynamics.n_beads;
    const double spacing = p_.dynamics.diameter - delta;
    for (int k = 0; k <= n; ++k)
      csv.row({double(k), (k - 0.5 * n) * spacing, res.contact_radius, res.peak_pressure, res.force,
               pair.contact_radius(delta), pair.peak_pressure(delta), pair.force(delta), k_fe,
               k_hertz, kt_mindlin});
    SeriesCsv ax(dir_->file("axis_stress.csv"),
                 {"depth [m]", "sigma_r [Pa]", "sigma_z [Pa]", "tau_1 [Pa]", "Huber sigma_r [Pa]",
                  "Huber sigma_z [Pa]"});
    const double a_f = bead_hertz(p_.bead).contact_radius_at_force(res.force);
    const double p_f = bead_hertz(p_.bead).peak_pressure_at_force(res.force);
    for (const auto& q : res.axis) {
      const HuberAxisStress h = huber_axis_stress(q.depth / a_f, p_.bead.poisson_ratio);
      ax.row({q.depth, q.sigma_r, q.sigma_z, q.max_shear, h.sigma_r * p_f, h.sigma_z * p_f});
    }
    SeriesCsv pr(dir_->file("contact_pressure.csv"), {"r [m]", "p [Pa]", "Hertz p [Pa]"});
    for (const auto& [r, pv] : res.pressure)
      pr.row({r, pv, r < a_f ? p_f * std::sqrt(1 - r * r / (a_f * a_f)) : 0.0});
  }
  figure("contact_force_N", res.force);
  figure("contact_radius_m", res.contact_radius);
  figure("peak_pressure_Pa", res.peak_pressure);
  figure("hertz_error_contact_radius_at_force", e.a_force);
  figure("hertz_error_peak_pressure_at_force", e.p_force);
  figure("hertz_error_contact_radius_at_overlap", e.a_overlap);
  figure("hertz_error_peak_pressure_at_overlap", e.p_overlap);
  figure("hertz_error_force_at_overlap", e.force);
  figure("huber_error_max_shear", e.shear);
  figure("huber_error_max_shear_depth", e.shear_depth);
  figure("fe_normal_stiffness_N_per_m", k_fe);
  figure("hertz_normal_stiffness_N_per_m", k_hertz);
  figure("mindlin_tangential_stiffness_fe_radius_N_per_m", kt_mindlin);
  figure("granular_tangential_stiffness_N_per_m", kt_granular);
  figure("prestress_dofs", res.n_dofs);
  figure("prestress_wall_seconds", res.wall_seconds);
  if (!quiet)
    std::cerr << "prestress: " << res.n_dofs << " dofs, " << res.active_set_iterations
              << " active-set iterations; F = " << res.force << " N, a = " << res.contact_radius
              << " m (Hertz(F) " << 100 * e.a_force << " %), p0 = " << res.peak_pressure
              << " Pa (Hertz(F) " << 100 * e.p_force << " %), k_n FE/Hertz = " << k_fe / k_hertz
              << "\n";

  // 2. The air load: prescribed (Delta p pi R^2 across the chain on every bead) or from the air
  // flow along the chain solved by the stabilized Navier-Stokes model (scene switch).
  ChainDynamicsSettings d = p_.dynamics;
  if (p_.air_load == AirLoadModel::flow) {
    const int t_air = timers_.add("air flow", TimerTable::Kind::effect,
                                  "SUPG/PSPG axisymmetric Navier-Stokes around the chain");
    AxisymmetricFlow flow(p_.flow);
    AxisymmetricFlowResult fr;
    {
      auto sc = timers_.scope(t_air);
      fr = flow.solve();
    }
    figure("flow_converged", fr.converged ? 1 : 0);
    figure("flow_dofs", fr.n_dofs);
    figure("flow_cells", fr.n_cells);
    figure("flow_newton_iterations", fr.newton_iterations);
    figure("flow_linear_iterations", fr.linear_iterations);
    figure("flow_direct_solves", fr.direct_solves);
    figure("flow_wall_seconds", fr.wall_seconds);
    if (!fr.converged) {
      write_manifest();
      std::cerr << "airgrain-chain: the air flow did not converge: " << fr.message << "\n";
      return exit_numerical_instability;
    }
    const double r = p_.bead.radius, f_prescribed = p_.dynamics.pressure_difference * M_PI * r * r;
    double total = 0;
    d.air_forces.assign(p_.dynamics.n_beads, Vec3{0, 0, 0});
    {
      auto sc = timers_.scope(t_out);
      flow.write_vtu(dir_->file("flow.vtu"));
      write_flow_pictures(flow, p_.flow, dir_->file(""));
      SeriesCsv csv(dir_->file("bead_air_force.csv"),
                    {"bead", "x [m]", "axial force [N]", "pressure part [N]", "viscous part [N]",
                     "prescribed dp pi R^2 [N]", "axial / prescribed"});
      for (int i = 0; i < p_.dynamics.n_beads; ++i) {
        const BodyForce& f = fr.bead_force[i];
        d.air_forces[i] = {f.axial, 0, 0}; // the flow axis is the chain axis x
        total += f.axial;
        csv.row({double(i + 1), p_.flow.bead_centres[i], f.axial, f.axial_pressure, f.axial_viscous,
                 f_prescribed, f.axial / f_prescribed});
      }
    }
    const double gap = p_.flow.tube_radius - r;
    figure("flow_total_axial_force_N", total);
    figure("flow_mean_bead_force_N", total / p_.dynamics.n_beads);
    figure("flow_first_bead_force_N", fr.bead_force.front().axial);
    figure("flow_last_bead_force_N", fr.bead_force.back().axial);
    figure("prescribed_bead_force_N", f_prescribed);
    figure("flow_mean_bead_force_over_prescribed", total / p_.dynamics.n_beads / f_prescribed);
    figure("flow_rate_m3_per_s", fr.flow_rate);
    figure("flow_wall_axial_force_N", fr.wall_axial_force);
    // axial momentum balance of the tube: dp pi R_t^2 = chain + wall (+ the momentum flux change)
    figure("flow_force_balance",
           (total + fr.wall_axial_force) / (p_.dynamics.pressure_difference * M_PI *
                                            p_.flow.tube_radius * p_.flow.tube_radius));
    figure("flow_max_speed_m_per_s", fr.max_velocity);
    const double re_gap = p_.flow.density * fr.max_velocity * gap / p_.flow.viscosity;
    const double mach = fr.max_velocity / 343.0; // speed of sound in air at 20 C
    figure("flow_gap_reynolds", re_gap);
    figure("flow_max_mach_number", mach);
    // The model is steady, laminar and incompressible: say so when the solution leaves that range
    // (Mach > 0.3: density changes above ~5 %; gap Reynolds number > 2000: laminar tube flow is
    // no longer the expected state).
    if (mach > 0.3 || re_gap > 2000)
      std::cerr << "airgrain-chain: warning: the air flow reaches Mach " << num(mach)
                << " and a gap Reynolds number " << num(re_gap)
                << "; the steady laminar incompressible model is outside its range there\n";
    figure("flow_inlet_mean_pressure_Pa", fr.inlet_mean_pressure);
    figure("flow_outlet_mean_pressure_Pa", fr.outlet_mean_pressure);
    if (!quiet)
      std::cerr << "air flow: " << fr.n_dofs << " dofs, " << fr.newton_iterations
                << " Newton iterations, " << num(fr.wall_seconds) << " s; max |u| "
                << num(fr.max_velocity) << " m/s; force per bead " << num(total / d.n_beads)
                << " N along the chain (prescribed dp pi R^2 = " << num(f_prescribed) << " N)\n";
  }

  // The 3D air flow across the chain: its per-bead forces (steady, or the mean of the
  // time-dependent flow, or its history) are the air load of the breakage stage.
  std::vector<double> history_times;
  std::vector<std::vector<Vec3>> history_forces;
  if (p_.air_load == AirLoadModel::cross_flow) {
    if (const int code = solve_cross_flow(d.air_forces, history_times, history_forces, t_out))
      return code;
    if (p_.cross_flow_load_in_time) {
      d.air_force_times = history_times;
      d.air_force_history = history_forces;
    }
  }

  // 3. Breakage of the floating chain: the FE-informed chain (contact modulus from the
  // Galerkin bead's load), and the Hertz-Mindlin chain of granular/.
  const double fe_scale = res.force / pair.force(delta);
  d.modulus_scale = p_.contact_modulus == ContactModulus::galerkin ? fe_scale : 1.0;
  check_time_step(p_, d);
  ChainDynamicsResult dyn;
  {
    auto sc = timers_.scope(t_dyn);
    dyn = run_chain_dynamics(d);
  }
  {
    auto sc = timers_.scope(t_out);
    write_history(dyn, "displacement");
  }
  // Time-dependent cross flow: t_chain under the other load as well (mean or history).
  if (!history_times.empty()) {
    ChainDynamicsSettings other = d;
    other.air_force_times.clear(), other.air_force_history.clear();
    if (!p_.cross_flow_load_in_time)
      other.air_force_times = history_times, other.air_force_history = history_forces;
    ChainDynamicsResult o;
    {
      auto sc = timers_.scope(t_dyn);
      o = run_chain_dynamics(other);
    }
    const double t_other = o.breached ? o.chain_lifetime : -1.0;
    figure(p_.cross_flow_load_in_time ? "chain_lifetime_mean_air_load_s"
                                      : "chain_lifetime_air_load_history_s",
           t_other);
    figure(p_.cross_flow_load_in_time ? "chain_lifetime_air_load_history_s"
                                      : "chain_lifetime_mean_air_load_s",
           dyn.breached ? dyn.chain_lifetime : -1.0);
    if (!quiet)
      std::cerr << "breakage under the " << (p_.cross_flow_load_in_time ? "mean" : "history of the")
                << " air load: "
                << (o.breached ? "t_chain = " + num(o.chain_lifetime) + " s"
                               : std::string("no breach"))
                << "\n";
  }
  figure("modulus_scale", d.modulus_scale);
  figure("dt_s", d.dt);
  figure("dt_limit_s", chain_time_step_limit(d));
  figure("chain_lifetime_s", dyn.breached ? dyn.chain_lifetime : -1.0);
  figure("breach_contact", dyn.breach_contact);
  figure("yield_time_s", dyn.yielded ? dyn.yield_time : -1.0);
  figure("breakage_steps", double(dyn.steps));
  figure("breakage_wall_seconds", dyn.wall_seconds);
  figure("fe_informed_total_wall_seconds", dyn.wall_seconds + res.wall_seconds);
  if (d.rolling_springs) {
    figure("rolling_stiffness_N_m_per_rad", dyn.rolling_stiffness);
    figure("rolling_limit_N_m", dyn.rolling_limit);
    figure("rolling_limit_time_s", dyn.rolling_limit_time);
  }
  if (!quiet)
    std::cerr << "breakage: "
              << (dyn.yielded ? "yield at " + num(dyn.yield_time) + " s" : "no slip") << ", "
              << (dyn.breached ? "t_chain = " + num(dyn.chain_lifetime) + " s at contact " +
                                     std::to_string(dyn.breach_contact)
                               : std::string("no breach"))
              << " (" << dyn.steps << " steps, " << dyn.wall_seconds << " s)"
              << (d.rolling_springs
                      ? "; rolling springs k_r = " + num(dyn.rolling_stiffness) +
                            " N m, first at the cap " +
                            (dyn.rolling_limit_time < 0 ? std::string("never")
                                                        : num(dyn.rolling_limit_time) + " s")
                      : std::string())
              << "\n";
  if (dyn.unstable) {
    write_manifest();
    std::cerr << "airgrain-chain: the chain state became non-finite or overlapped > 5 % sigma\n";
    return exit_numerical_instability;
  }
  if (p_.compare_with_hertz_chain) {
    ChainDynamicsSettings h = d; // the same air load
    h.modulus_scale = 1.0;
    ChainDynamicsResult hr;
    {
      auto sc = timers_.scope(t_dem);
      hr = run_chain_dynamics(h);
    }
    write_history(hr, "displacement_hertz_chain");
    figure("hertz_chain_lifetime_s", hr.breached ? hr.chain_lifetime : -1.0);
    figure("hertz_chain_yield_time_s", hr.yielded ? hr.yield_time : -1.0);
    figure("hertz_chain_wall_seconds", hr.wall_seconds);
    if (!quiet)
      std::cerr << "Hertz chain (granular/): "
                << (hr.breached ? "t_chain = " + num(hr.chain_lifetime) + " s"
                                : std::string("no breach"))
                << " (" << hr.wall_seconds << " s)\n";
  }
  return exit_done;
}

int ChainRun::run_accuracy_study() {
  const int t_fe = timers_.add("prestress", TimerTable::Kind::effect, "Galerkin bead solves");
  SeriesCsv csv(dir_->file("accuracy.csv"),
                {"degree", "cells per contact radius", "dofs", "h/a", "error a(F)", "error p0(F)",
                 "error tau_max", "error F(delta)", "wall seconds"});
  std::vector<analysis::PlotSeries> series;
  int color = 0;
  for (const unsigned deg : p_.study_degrees) {
    analysis::PlotSeries sr;
    sr.label = "Q" + std::to_string(deg);
    sr.color = analysis::plot_color(color++);
    sr.markers = true;
    for (const double n : p_.study_cells_per_radius) {
      BeadContactSettings s = p_.bead;
      s.degree = deg;
      s.cells_per_contact_radius = n;
      // median wall time of three solves
      std::vector<double> walls;
      BeadContactResult r;
      for (int rep = 0; rep < 3; ++rep) {
        auto sc = timers_.scope(t_fe);
        BeadContactModel m(s);
        r = m.solve();
        walls.push_back(r.wall_seconds);
      }
      std::sort(walls.begin(), walls.end());
      const HertzErrors e = hertz_errors(s, r);
      const double a = bead_hertz(s).contact_radius(s.approach);
      csv.row({double(deg), n, double(r.n_dofs), r.contact_cell_size / a, e.a_force, e.p_force,
               e.shear, e.force, walls[1]});
      sr.x.push_back(walls[1]);
      sr.y.push_back(std::max(std::abs(e.a_force), std::abs(e.p_force)));
      if (!cl_.quiet)
        std::cerr << "Q" << deg << ", " << n << " cells/a: " << r.n_dofs << " dofs, a err "
                  << 100 * e.a_force << " %, p0 err " << 100 * e.p_force << " %, tau err "
                  << 100 * e.shear << " %, " << walls[1] << " s\n";
    }
    series.push_back(sr);
  }
  analysis::Plot plot("HERTZ ERROR AGAINST WALL TIME", "WALL TIME PER SOLVE (S)",
                      "MAX(|A ERR|, |P0 ERR|)");
  plot.log_x().log_y();
  for (auto& s : series) plot.add(s);
  plot.write_png(dir_->file("accuracy.png"));
  return exit_done;
}

// The 3D chain's own lifetime (Prestress/3D/Lifetime, vms_chain/chain_3d_dynamics.h): the march
// from the prestress under the chain's air load, its outputs and figures, and beside it the same
// chain of rigid beads in granular/'s DEM (the N - 2 inner beads between two fixed beads: the
// clamped end beads of the FE chain), rotation free and with the elastic patch, capped and not.
int ChainRun::run_lifetime_3d(Chain3dModel& chain, const Chain3dSettings& s,
                              const Chain3dResult& pre, const Chain3dResult& air) {
  const int t_march = timers_.add("lifetime 3d", TimerTable::Kind::effect,
                                  "3D chain: Newmark march of M w'' + (K + K_G) w = f_air");
  const int t_rigid = timers_.add("rigid-bead chain", TimerTable::Kind::effect,
                                  "the same chain of rigid beads (granular/ DEM)");
  const int t_out = timers_.add("lifetime output", TimerTable::Kind::phase, "CSV and PNG");
  const unsigned nb = s.n_beads, nc = nb - 1, mid = nb / 2;
  // the prestress's geometric stiffness of a rigid rotation of the middle bead, against the
  // virial of its two contact forces -(F_left + F_right) R
  double k_rot = 0;
  Chain3dMarchResult r;
  // lifetime_3d.csv, a row per output time as the march records it (flushed: a march that is
  // stopped, or whose solve fails, keeps its rows so far; their time counts as the march's)
  std::vector<std::string> cols{"time [s]"};
  for (unsigned k = 0; k < nb; ++k) cols.push_back("ux_" + std::to_string(k + 1) + " [m]");
  for (unsigned k = 0; k < nb; ++k) cols.push_back("uy_" + std::to_string(k + 1) + " [m]");
  for (unsigned k = 0; k < nb; ++k) cols.push_back("rotation_" + std::to_string(k + 1) + " [rad]");
  for (unsigned k = 0; k < nc; ++k) cols.push_back("overlap_" + std::to_string(k + 1) + " [m]");
  for (unsigned k = 0; k < nc; ++k)
    cols.push_back("normal_force_" + std::to_string(k + 1) + " [N]");
  for (unsigned k = 0; k < nc; ++k)
    cols.push_back("tangential_force_" + std::to_string(k + 1) + " [N]");
  for (unsigned k = 0; k < nc; ++k)
    cols.push_back("rolling_moment_" + std::to_string(k + 1) + " [N m]");
  for (unsigned k = 0; k < nc; ++k) cols.push_back("pairs_in_contact_" + std::to_string(k + 1));
  for (unsigned k = 0; k < nc; ++k) cols.push_back("pairs_slipping_" + std::to_string(k + 1));
  // a restart keeps the rows up to its checkpoint and writes on from there
  SeriesCsv csv(dir_->file("lifetime_3d.csv"), cols, resume_ != nullptr,
                resume_ ? resume_->step * p_.march_3d.time_step : 0.0);
  const auto write_row = [&](const Chain3dMarchResult& so_far) {
    const std::size_t i = so_far.time.size() - 1;
    std::vector<double> row{so_far.time[i]};
    for (unsigned k = 0; k < nb; ++k) row.push_back(so_far.centre_displacement[i][k][0]);
    for (unsigned k = 0; k < nb; ++k) row.push_back(so_far.centre_displacement[i][k][1]);
    for (unsigned k = 0; k < nb; ++k) row.push_back(so_far.centre_rotation[i][k]);
    for (unsigned k = 0; k < nc; ++k) row.push_back(so_far.overlap[i][k]);
    for (unsigned k = 0; k < nc; ++k) row.push_back(so_far.normal_force[i][k]);
    for (unsigned k = 0; k < nc; ++k) row.push_back(so_far.tangential_force[i][k]);
    for (unsigned k = 0; k < nc; ++k) row.push_back(so_far.rolling_moment[i][k]);
    for (unsigned k = 0; k < nc; ++k) row.push_back(so_far.active_pairs[i][k]);
    for (unsigned k = 0; k < nc; ++k) row.push_back(so_far.slip_pairs[i][k]);
    csv.row(row);
  };
  {
    auto sc = timers_.scope(t_march);
    k_rot = chain.rotation_stiffness(mid, true);
    if (!cl_.quiet)
      std::cerr << "3d lifetime: march to " << num(p_.march_3d.end_time) << " s, dt "
                << num(p_.march_3d.time_step) << " s ("
                << (p_.march_3d.geometric_stiffness ? "with" : "without")
                << " the geometric stiffness, contacts "
                << (p_.march_3d.contacts == MarchContacts::frozen ? "frozen" : "by active set")
                << (p_.march_3d.kinematics == ContactKinematics::finite_rotations
                        ? ", finite rotations"
                        : "")
                << ")\n";
    Chain3dMarchSettings ms = p_.march_3d;
    const auto n_steps = std::int64_t(std::ceil(ms.end_time / ms.time_step - 1e-9));
    ProgressDisplay progress(!cl_.quiet && ProgressDisplay::stderr_is_terminal(), n_steps);
    ms.progress = [&](unsigned step, double t) { progress.update(step, t, nb); };
    ms.output = write_row;
    // checkpoints/checkpoint_<step>.h5, written to a temporary file and renamed; the newest two
    // kept. SIGINT/SIGTERM during the march: a checkpoint, then exit 130/143
    const std::string checkpoints =
        ms.checkpoint_every > 0 || resume_ ? dir_->subdirectory("checkpoints") : "";
    if (!checkpoints.empty())
      ms.checkpoint = [&](const Chain3dMarchState& st) {
        char name[48];
        std::snprintf(name, sizeof name, "/checkpoint_%09u.h5", st.step);
        const std::string path = checkpoints + name;
        write_march_checkpoint(path + ".tmp", st);
        commit_file_atomically(path + ".tmp", path);
        keep_latest_checkpoints(checkpoints, 2);
      };
    install_interrupt_handlers();
    ms.stop_requested = [] { return pending_interrupt() != 0; };
    ms.resume = resume_.get();
    if (resume_ && !cl_.quiet)
      std::cerr << "3d lifetime: continuing from step " << resume_->step
                << " (t = " << num(resume_->step * ms.time_step) << " s) of " << resume_file_
                << "\n";
    try {
      r = chain.march(ms);
    } catch (const std::invalid_argument& e) {
      if (!resume_) throw;
      throw InputError(resume_file_, "checkpoint", e.what(),
                       "a checkpoint of this run's chain (the same mesh and prestress)");
    }
    progress.finish();
  }
  figure("3d_lifetime_resumed_from_step", r.resumed_from);
  if (r.interrupted) {
    std::cerr << "airgrain-chain: interrupted at t = " << num(r.steps * p_.march_3d.time_step)
              << " s (step " << r.steps << ")"
              << (latest_checkpoint(dir_->path() + "/checkpoints").empty()
                      ? std::string("")
                      : "; continue with --restart " + dir_->path())
              << "\n";
    return exit_code_for_signal(pending_interrupt());
  }
  const double virial =
      -(pre.contacts[mid - 1].normal_force + pre.contacts[mid].normal_force) * s.radius;
  if (r.linear_solver_failed) {
    std::cerr << "airgrain-chain: a linear solve (AMG-CG) of the 3D lifetime march did not "
                 "converge at t = "
              << num(r.steps * p_.march_3d.time_step) << " s\n";
    return exit_numerical_instability;
  }
  if (r.diverged) {
    std::cerr << "airgrain-chain: the contacts of the 3D lifetime march ran away in the step after "
                 "t = "
              << num(r.steps * p_.march_3d.time_step) << " s, even at the smallest step "
              << num(p_.march_3d.time_step / double(1u << p_.march_3d.max_step_cuts))
              << " s; lower Prestress/3D/Lifetime/time step (now " << num(p_.march_3d.time_step)
              << " s) or allow more Prestress/3D/Lifetime/step cuts (now "
              << p_.march_3d.max_step_cuts << "). lifetime_3d.csv holds the outputs up to there\n";
    return exit_numerical_instability;
  }
  {
    auto sc = timers_.scope(t_out);
    std::vector<std::vector<Vec3>> shown; // from the prestressed state, for the picture
    for (std::size_t i = 0; i < r.time.size(); ++i) {
      std::vector<Vec3> d(nb);
      for (unsigned k = 0; k < nb; ++k)
        d[k] = {r.centre_displacement[i][k][0] - pre.centre_displacement[k][0],
                r.centre_displacement[i][k][1] - pre.centre_displacement[k][1], 0};
      shown.push_back(d);
    }
    write_displacement_plot(r.time, shown, r.breached ? r.chain_lifetime : -1.0,
                            dir_->file("displacement_3d.png"));
  }
  figure("3d_lifetime_chain_lifetime_s", r.breached ? r.chain_lifetime : -1.0);
  figure("3d_lifetime_breach_contact", r.breach_contact);
  figure("3d_lifetime_growth_rate_per_s", r.growth_rate);
  figure("3d_lifetime_yield_time_s", r.yielded ? r.yield_time : -1.0);
  figure("3d_lifetime_max_tangential_over_mu_normal", r.max_friction_ratio);
  figure("3d_lifetime_max_tension_fraction", r.max_tension_fraction);
  figure("3d_lifetime_max_rolling_moment_over_liftoff", r.max_rolling_moment_ratio);
  figure("3d_lifetime_liftoff_time_s", r.liftoff_time);
  figure("3d_lifetime_contacts_active_set",
         p_.march_3d.contacts == MarchContacts::active_set ? 1.0 : 0.0);
  figure("3d_lifetime_separation_time_s", r.separation_time);
  figure("3d_lifetime_contact_kinematics_finite_rotations",
         p_.march_3d.kinematics == ContactKinematics::finite_rotations ? 1.0 : 0.0);
  figure("3d_lifetime_max_gap_correction_over_overlap", r.max_gap_correction_over_overlap);
  figure("3d_lifetime_max_normal_force_over_prestress", r.max_normal_force_over_prestress);
  const double contact_iterations_per_step = r.steps ? double(r.contact_iterations) / r.steps : 0.0;
  figure("3d_lifetime_contact_iterations_per_step", contact_iterations_per_step);
  figure("3d_lifetime_unconverged_steps", r.unconverged_steps);
  figure("3d_lifetime_amg_rebuilds", r.amg_rebuilds);
  figure("3d_lifetime_cut_steps", r.cut_steps);
  figure("3d_lifetime_smallest_time_step_s", r.smallest_time_step);
  // the prestress's P-Delta amplification of the air load's static deflection (the middle bead,
  // against the K-only static solve of the air load): A = 1 / (1 - P / P_cr) for a load that
  // deflects the chain in its buckling mode (Southwell)
  if (r.static_solved && air.centre_displacement.size() == nb) {
    const double u_k = air.centre_displacement[mid][1] - pre.centre_displacement[mid][1];
    const double a = u_k != 0 ? r.static_deflection[mid] / u_k : 0.0;
    figure("3d_lifetime_static_deflection_middle_m", r.static_deflection[mid]);
    figure("3d_lifetime_static_amplification", a);
  }
  figure("3d_lifetime_static_load_work_J", r.static_load_work);
  figure("3d_lifetime_static_positive_definite", r.static_positive_definite() ? 1.0 : 0.0);
  figure("3d_lifetime_static_cg_iterations", r.static_iterations);
  // CG stopped at a direction of negative curvature: K + K_G is not positive definite, and the
  // fastest unstable mode of the frozen-contact chain grows at sigma (chain_3d_dynamics.h)
  figure("3d_lifetime_static_negative_curvature", r.static_negative_curvature ? 1.0 : 0.0);
  if (!r.unstable_modes.empty()) {
    // the fastest mode as 3d_lifetime_unstable_mode_*, the j-th (j >= 2, Lifetime/unstable
    // modes > 1) as 3d_lifetime_unstable_mode_<j>_*
    figure("3d_lifetime_unstable_mode_iterations", r.unstable_mode_iterations);
    figure("3d_lifetime_unstable_modes_converged", r.unstable_modes_converged ? 1.0 : 0.0);
    std::vector<std::string> columns{"bead"};
    for (std::size_t j = 0; j < r.unstable_modes.size(); ++j) {
      const auto& mode = r.unstable_modes[j];
      const std::string key =
          "3d_lifetime_unstable_mode" + (j == 0 ? std::string() : "_" + std::to_string(j + 1));
      figure(key + "_growth_rate_per_s", mode.growth_rate);
      figure(key + "_eigenvalue_per_s2", mode.eigenvalue);
      figure(key + "_converged", mode.converged ? 1.0 : 0.0);
      // the mode's symmetry about the middle of the chain: sum y_b y_(N-1-b) / sum y_b^2, +1
      // for a bow (the air load's own symmetry), -1 for an S
      const auto& y = mode.deflection;
      double same = 0, all = 0;
      for (std::size_t b = 0; b < y.size(); ++b) {
        same += y[b] * y[y.size() - 1 - b];
        all += y[b] * y[b];
      }
      figure(key + "_symmetry", all > 0 ? same / all : 0.0);
      columns.push_back(j == 0 ? std::string("u_y / max |u_y|")
                               : "mode " + std::to_string(j + 1) + " u_y / max |u_y|");
    }
    // one row per bead: the bead, then each mode's u_y, fastest first
    SeriesCsv csv(dir_->file("unstable_mode_3d.csv"), columns);
    for (std::size_t b = 0; b < r.unstable_modes[0].deflection.size(); ++b) {
      std::vector<double> row{double(b + 1)};
      for (const auto& mode : r.unstable_modes) row.push_back(mode.deflection[b]);
      csv.row(row);
    }
  }
  figure("3d_lifetime_time_step_s", p_.march_3d.time_step);
  figure("3d_lifetime_steps", r.steps);
  figure("3d_lifetime_cg_iterations_per_step", r.steps ? double(r.cg_iterations) / r.steps : 0.0);
  figure("3d_lifetime_setup_seconds", r.setup_seconds);
  figure("3d_lifetime_wall_seconds", r.wall_seconds);
  figure("3d_rotation_geometric_stiffness_N_m", k_rot);
  figure("3d_rotation_geometric_stiffness_over_virial", virial != 0 ? k_rot / virial : 0.0);
  if (!cl_.quiet)
    std::cerr << "3d lifetime: "
              << (r.breached ? "t_chain = " + num(r.chain_lifetime) + " s at contact " +
                                   std::to_string(r.breach_contact + 1)
                             : std::string("no breach"))
              << ", growth rate " << num(r.growth_rate) << " 1/s, largest |T|/(mu F_n) "
              << num(r.max_friction_ratio) << ", largest rolling moment / lift-off "
              << num(r.max_rolling_moment_ratio) << " (" << r.steps << " steps, "
              << num(r.wall_seconds) << " s)\n";
  if (!cl_.quiet && p_.march_3d.contacts == MarchContacts::active_set)
    std::cerr << "3d lifetime: active set " << num(contact_iterations_per_step)
              << " iterations per step, " << r.unconverged_steps << " steps unsettled, "
              << r.amg_rebuilds << " AMG rebuilds, " << r.cut_steps << " steps cut (smallest "
              << num(r.smallest_time_step) << " s); "
              << (r.separation_time >= 0
                      ? "contact " + std::to_string(r.separation_contact + 1) +
                            " without a pair in contact at " + num(r.separation_time) + " s"
                      : std::string("every contact keeps a pair in contact"))
              << "\n";
  if (!cl_.quiet)
    std::cerr << "3d lifetime: the contacts' normal forces reach "
              << num(r.max_normal_force_over_prestress) << " x the prestress's; the rigid-motion "
              << "part of the gaps "
              << (p_.march_3d.kinematics == ContactKinematics::finite_rotations
                      ? "(taken exactly) reaches "
                      : "(left out: linear kinematics) would reach ")
              << num(r.max_gap_correction_over_overlap) << " x the overlap\n";
  if (r.unconverged_steps > 0)
    std::cerr << "airgrain-chain: warning: the contacts' active set did not settle within "
              << p_.march_3d.max_contact_iterations << " iterations in " << r.unconverged_steps
              << " of " << r.steps << " steps (Prestress/3D/Lifetime/contact iterations)\n";
  if (!p_.compare_march_with_rigid_beads) return exit_done;
  // the same chain of rigid beads: the inner beads with the FE chain's air load on them
  ChainDynamicsSettings d = p_.dynamics;
  d.n_beads = int(nb) - 2;
  d.supports = EndSupport::fixed_beads;
  d.overlap = s.overlap;
  d.diameter = 2 * s.radius;
  d.air_forces.clear();
  d.air_force_times.clear();
  d.air_force_history.clear();
  for (unsigned k = 1; k + 1 < nb; ++k) {
    if (!s.bead_air_force.empty()) d.air_forces.push_back({0, s.bead_air_force[k], 0});
    if (!s.bead_air_traction.empty())
      d.air_forces.push_back({s.bead_air_traction[k].force[0], s.bead_air_traction[k].force[1], 0});
  }
  d.end_time = p_.march_3d.end_time;
  d.stop_at_breach = true;
  d.after_breach = 0;
  const HertzContactPair pair =
      HertzContactPair::equal_spheres(s.radius, s.youngs_modulus, s.poisson_ratio);
  d.modulus_scale = pre.contacts[mid].normal_force / pair.force(s.overlap);
  d.lock_rotation = false;
  // rotation free; the elastic patch with its lift-off cap; the elastic patch without the cap (a
  // patch pinned to the material, as the FE's tied pairs)
  struct Variant {
    const char* tag;
    const char* name;
    bool springs;
    double cap;
  };
  for (const Variant& v :
       {Variant{"3d_lifetime_rigid_free", "rotation free", false, 0.0},
        Variant{"3d_lifetime_rigid_elastic_patch", "elastic patch", true,
                d.rolling_limit_coefficient},
        Variant{"3d_lifetime_rigid_pinned_patch", "elastic patch, no cap", true, 0.0}}) {
    ChainDynamicsSettings e = d;
    e.rolling_springs = v.springs;
    e.rolling_limit_coefficient = v.cap;
    check_time_step(p_, e);
    ChainDynamicsResult dr;
    {
      auto sc = timers_.scope(t_rigid);
      dr = run_chain_dynamics(e);
    }
    // the growth rate of the largest |u_y| over the second half of the march, as the FE's
    std::vector<double> amplitude;
    for (const auto& row : dr.displacement) {
      double a = 0;
      for (const Vec3& u : row) a = std::max(a, std::abs(u.y));
      amplitude.push_back(a);
    }
    const double t_end = dr.breached ? dr.chain_lifetime : (dr.time.empty() ? 0.0 : dr.time.back());
    const double growth = exponential_growth_rate(dr.time, amplitude, 0.5 * t_end, t_end);
    const std::string tag = v.tag;
    figure(tag + "_chain_lifetime_s", dr.breached ? dr.chain_lifetime : -1.0);
    figure(tag + "_growth_rate_per_s", growth);
    figure(tag + "_wall_seconds", dr.wall_seconds);
    if (!cl_.quiet)
      std::cerr << "rigid beads (" << v.name << "): "
                << (dr.breached ? "t_chain = " + num(dr.chain_lifetime) + " s"
                                : std::string("no breach"))
                << ", growth rate " << num(growth) << " 1/s (" << num(dr.wall_seconds) << " s)\n";
  }
  return exit_done;
}

// The 3D chain (Prestress/model = 3d): the prestress of the N beads with Coulomb friction, the air
// load Delta p on the lower half of every bead from that state, per-contact figures, VTU and the
// pictures on the plane through the axis; then two beads at the same resolution for the FE normal
// and tangential contact stiffness against the Hertz-Mindlin laws of granular/ (and, with
// Prestress/3D/Lifetime, the chain's lifetime march).
int ChainRun::run_chain_3d() {
  const int t_fe = timers_.add("prestress 3d", TimerTable::Kind::effect,
                               "3D chain: mesh, active-set frictional contact, AMG-CG");
  const int t_air = timers_.add("air load 3d", TimerTable::Kind::effect,
                                "3D chain under Delta p from the prestressed state");
  const int t_fc = timers_.add("fine and coarse", TimerTable::Kind::effect,
                               "two beads in 3D: dF/d(delta) and T/delta_t");
  const int t_out = timers_.add("output", TimerTable::Kind::phase, "VTU, CSV and PNG");
  Chain3dSettings s = p_.chain3d;
  std::vector<std::vector<double>> traction_area; // the flow's sample areas (traction load)
  // the air flow across the chain (Air load/model = cross flow) gives each bead its own load:
  // with Prestress/3D/cross-flow load = bead force, the pressure on its lower half whose net
  // force, Delta p_k pi R^2, is the flow's force on it along y (its x and z parts are left out);
  // with traction, the flow's traction over the whole bead, with the flow's net force along x
  // and y
  if (p_.air_load == AirLoadModel::cross_flow) {
    std::vector<Vec3> forces;
    std::vector<double> times;
    std::vector<std::vector<Vec3>> history;
    std::vector<std::vector<BeadTractionSample>> traction;
    traction_area.clear();
    if (const int code = solve_cross_flow(forces, times, history, t_out,
                                          p_.cross_flow_traction_3d ? &traction : nullptr))
      return code;
    double lowest = forces.front()[1], highest = lowest;
    s.bead_air_force.clear();
    s.bead_air_traction.clear();
    for (unsigned k = 0; k < forces.size(); ++k) {
      const Vec3& f = forces[k];
      if (p_.cross_flow_traction_3d) {
        Chain3dSettings::BeadAirTraction b;
        const auto& c = p_.cross_flow.geometry.centres[k];
        for (const BeadTractionSample& t : traction[k]) {
          b.direction.push_back({t.position[0] - c[0], t.position[1] - c[1], t.position[2] - c[2]});
          b.traction.push_back(t.traction);
        }
        traction_area.emplace_back();
        for (const BeadTractionSample& t : traction[k]) traction_area.back().push_back(t.area);
        b.force = {f[0], f[1]};
        s.bead_air_traction.push_back(std::move(b));
      } else
        s.bead_air_force.push_back(f[1]);
      lowest = std::min(lowest, f[1]);
      highest = std::max(highest, f[1]);
    }
    figure("3d_air_load_from_cross_flow", 1);
    figure("3d_air_load_is_traction", p_.cross_flow_traction_3d ? 1 : 0);
    figure("3d_air_load_lowest_bead_force_N", lowest);
    figure("3d_air_load_highest_bead_force_N", highest);
  }
  const double mu = s.friction;
  const HertzContactPair pair =
      HertzContactPair::equal_spheres(s.radius, s.youngs_modulus, s.poisson_ratio);
  Chain3dModel chain(s);
  Chain3dResult pre, air;
  {
    auto sc = timers_.scope(t_fe);
    pre = chain.solve_normal();
  }
  if (!cl_.quiet)
    std::cerr << "3d prestress: " << pre.n_dofs << " dofs, " << pre.n_cells << " cells, "
              << pre.active_set_iterations << " active-set iterations, " << pre.wall_seconds
              << " s on " << pre.mpi_ranks << " MPI rank(s)\n";
  const bool loaded = s.air_pressure > 0;
  if (loaded) {
    auto sc = timers_.scope(t_air);
    air = chain.solve_shift(0.0);
  } else
    air = pre;
  if (!pre.converged || !air.converged) {
    if (pre.linear_solver_failed || air.linear_solver_failed)
      std::cerr << "airgrain-chain: a 3D linear solve (AMG-CG) did not converge\n";
    else if (air.free_bead >= 0)
      std::cerr << "airgrain-chain: under the air load the contacts of bead " << air.free_bead
                << " slip through (no sticking contact: the chain is a mechanism at Delta p = "
                << s.air_pressure << " Pa, which this static model cannot solve)\n";
    else
      std::cerr << "airgrain-chain: the 3D contact active set did not settle in "
                << s.max_active_set_iterations << " iterations\n";
    return exit_numerical_instability;
  }
  const unsigned n_contacts = s.n_beads - 1;
  const bool walls = s.supports == EndSupport3d::walls;
  const HertzContactPair wall_pair =
      HertzContactPair::sphere_on_rigid_plane(s.radius, s.youngs_modulus, s.poisson_ratio);
  if (walls && !air.held && !cl_.quiet)
    std::cerr << "3d: the walls do not hold the chain: the load " << air.air_force
              << " N exceeds their friction, the chain slides (unbalanced " << air.unbalanced_force
              << " N)\n";
  {
    auto sc = timers_.scope(t_out);
    chain.write_vtu(dir_->file("chain_3d.vtu"));
    SeriesCsv csv(dir_->file("contacts_3d.csv"),
                  {"contact", "x [m]", "contact radius [m]", "peak pressure [Pa]",
                   "normal force [N]", "tangential force [N]", "Hertz contact radius at F [m]",
                   "Hertz peak pressure at F [Pa]", "pairs in contact", "sticking", "slipping",
                   "tangential force / (mu normal force)", "prestress normal force [N]"});
    // one row: a contact's FE result beside Hertz at its force (pair: bead-bead or bead-wall)
    auto contact_row = [&](double index, double x, const Contact3dResult& c,
                           const HertzContactPair& hertz, double prestress_force) {
      csv.row({index, x, c.contact_radius, c.peak_pressure, c.normal_force, c.tangential_force,
               hertz.contact_radius_at_force(c.normal_force),
               hertz.peak_pressure_at_force(c.normal_force), double(c.n_active), double(c.n_stick),
               double(c.n_slip),
               mu > 0 ? std::abs(c.tangential_force) / (mu * c.normal_force) : 0.0,
               prestress_force});
    };
    for (unsigned k = 0; k < n_contacts; ++k)
      contact_row(double(k), 0.5 * (chain.bead_centre(k) + chain.bead_centre(k + 1)),
                  air.contacts[k], pair, pre.contacts[k].normal_force);
    // the walls: contact -1 at the -x end (on bead 0), N - 1 at the +x end, x = the wall plane
    for (unsigned w = 0; w < air.wall_contacts.size(); ++w) {
      const double x = w == 0 ? chain.bead_centre(0) - (s.radius - 0.5 * s.overlap)
                              : chain.bead_centre(s.n_beads - 1) + (s.radius - 0.5 * s.overlap);
      contact_row(w == 0 ? -1.0 : double(n_contacts), x, air.wall_contacts[w], wall_pair,
                  pre.wall_contacts[w].normal_force);
    }
    // every bead centre: displacement after the prestress and under the air load, rotation
    {
      SeriesCsv bc(dir_->file("beads_3d.csv"),
                   {"bead", "x [m]", "prestress u_x [m]", "prestress u_y [m]", "u_x [m]", "u_y [m]",
                    "rotation about z [rad]"});
      for (unsigned k = 0; k < s.n_beads; ++k)
        bc.row({double(k + 1), chain.bead_centre(k), pre.centre_displacement[k][0],
                pre.centre_displacement[k][1], air.centre_displacement[k][0],
                air.centre_displacement[k][1], air.centre_rotation[k]});
    }
    // the flow's traction on the 3D chain, per bead: the flow's force (consistent reaction), the
    // surface integral of its traction samples, that of the interpolated traction on the chain
    // before the uniform correction, and the correction
    if (!air.air_traction_correction.empty()) {
      SeriesCsv tc(dir_->file("air_traction_3d.csv"),
                   {"bead", "x [m]", "flow F_x [N]", "flow F_y [N]",
                    "flow surface integral F_y [N]", "interpolated integral F_y [N]",
                    "traction samples", "uniform correction / |F|"});
      for (unsigned k = 0; k < s.n_beads; ++k) {
        const auto& b = s.bead_air_traction[k];
        double surface_y = 0;
        for (std::size_t i = 0; i < b.traction.size(); ++i)
          surface_y += b.traction[i][1] * traction_area[k][i];
        tc.row({double(k + 1), chain.bead_centre(k), b.force[0], b.force[1], surface_y,
                air.air_traction_integral[k][1], double(b.direction.size()),
                air.air_traction_correction[k]});
      }
    }
    const unsigned mid = (s.n_beads - 2) / 2;
    write_stress_pictures_3d(chain, int(s.n_beads), s.radius, air.contacts[mid].peak_pressure,
                             air.contacts[mid].contact_radius, int(mid), dir_->file(""));
  }
  // the chain's worst contact against Hertz and against the friction limit
  double worst_a = 0, worst_p = 0, worst_ratio = 0;
  unsigned slipping = 0;
  for (const auto& c : pre.contacts) {
    worst_a = std::max(
        worst_a, std::abs(c.contact_radius / pair.contact_radius_at_force(c.normal_force) - 1));
    worst_p = std::max(worst_p,
                       std::abs(c.peak_pressure / pair.peak_pressure_at_force(c.normal_force) - 1));
  }
  for (const auto* list : {&air.contacts, &air.wall_contacts})
    for (const auto& c : *list) {
      if (mu > 0)
        worst_ratio = std::max(worst_ratio, std::abs(c.tangential_force) / (mu * c.normal_force));
      slipping += c.n_slip;
    }
  figure("3d_dofs", pre.n_dofs);
  figure("3d_mpi_ranks", pre.mpi_ranks);
  figure("3d_cells", pre.n_cells);
  figure("3d_contact_cell_size_m", pre.contact_cell_size);
  figure("3d_prestress_wall_seconds", pre.wall_seconds);
  figure("3d_air_load_wall_seconds", loaded ? air.wall_seconds : 0.0);
  figure("3d_contact_force_N", pre.contacts[0].normal_force);
  figure("3d_contact_radius_m", pre.contacts[0].contact_radius);
  figure("3d_peak_pressure_Pa", pre.contacts[0].peak_pressure);
  figure("3d_worst_hertz_error_contact_radius_at_force", worst_a);
  figure("3d_worst_hertz_error_peak_pressure_at_force", worst_p);
  figure("3d_air_load_max_tangential_over_mu_normal", worst_ratio);
  figure("3d_air_load_slipping_pairs", slipping);
  figure("3d_air_force_N", air.air_force);
  if (!air.air_traction_correction.empty())
    figure(
        "3d_air_traction_largest_correction",
        *std::max_element(air.air_traction_correction.begin(), air.air_traction_correction.end()));
  if (walls) {
    const Contact3dResult& w = pre.wall_contacts[0];
    figure("3d_wall_normal_force_N", w.normal_force);
    figure("3d_wall_hertz_error_contact_radius_at_force",
           w.contact_radius / wall_pair.contact_radius_at_force(w.normal_force) - 1);
    figure("3d_wall_hertz_error_peak_pressure_at_force",
           w.peak_pressure / wall_pair.peak_pressure_at_force(w.normal_force) - 1);
    figure("3d_wall_tangential_force_N", air.wall_contacts[0].tangential_force);
    figure("3d_wall_tangential_force_end_N", air.wall_contacts[1].tangential_force);
    figure("3d_walls_hold", air.held ? 1.0 : 0.0);
    figure("3d_walls_unbalanced_force_N", air.unbalanced_force);
    figure("3d_walls_sliding_acceleration_m_per_s2", air.sliding_acceleration);
  }

  if (p_.lifetime_3d)
    if (const int code = run_lifetime_3d(chain, s, pre, air)) return code;

  // Fine against coarse: two beads at this resolution, full stick for k_t.
  Chain3dSettings two = s;
  two.supports = EndSupport3d::clamped;
  two.n_beads = 2;
  two.air_pressure = 0;
  two.bead_air_force.clear();
  two.bead_air_traction.clear();
  two.friction = 1e3;
  double k_n = 0, k_n_centres = 0, k_t = 0, a_two = 0, wall_two = 0;
  double k_r = 0, k_r_secant = 0, rolling_current = 0, rolling_linearity = 0, liftoff_theta = -1,
         f_two = 0;
  {
    auto sc = timers_.scope(t_fc);
    double f[2], alpha[2];
    for (int side = 0; side < 2; ++side) {
      Chain3dSettings t = two;
      t.overlap = s.overlap * (side == 0 ? 0.95 : 1.05);
      Chain3dModel m(t);
      const Chain3dResult& r = m.solve_normal();
      f[side] = r.contacts[0].normal_force;
      alpha[side] = t.overlap - (r.centre_displacement[1][0] - r.centre_displacement[0][0]);
    }
    // central differences over +-5 % of the overlap: against the overlap (the DEM's delta) and
    // against the approach of the bead centres
    k_n = (f[1] - f[0]) / (0.1 * s.overlap);
    k_n_centres = (f[1] - f[0]) / (alpha[1] - alpha[0]);
    Chain3dModel m(two);
    const Chain3dResult& r0 = m.solve_normal();
    const Contact3dResult c0 = r0.contacts[0]; // a copy: the next solves overwrite r0
    a_two = c0.contact_radius;
    wall_two = r0.wall_seconds;
    const Chain3dResult& r1 = m.solve_shift(1e-5 * s.radius);
    k_t = std::abs(r1.contacts[0].tangential_force) /
          (r1.centre_displacement[1][1] - r1.centre_displacement[0][1]);
    wall_two += r1.wall_seconds;
    // Rolling: opposite rotations -/+ theta_rel/2 of the clamped hemispheres, which carry the
    // contact material along by s = theta_rel R / 2; s / a = 0.05 ... 0.4.
    SeriesCsv csv(dir_->file("rolling_3d.csv"),
                  {"theta_rel [rad]", "material shift / a", "rolling moment [N m]",
                   "rolling moment, deformed configuration [N m]", "force centre / a",
                   "force centre, deformed / a", "trailing edge / a", "leading edge / a",
                   "pairs in contact", "normal force [N]", "wall seconds"});
    const double a0 = c0.contact_radius;
    csv.row({0.0, 0.0, 0.0, 0.0, 0.0, 0.0, c0.active_y_min / a0, c0.active_y_max / a0,
             double(c0.n_active), c0.normal_force, 0.0});
    for (const double shift : {0.05, 0.1, 0.2, 0.4}) {
      const double th = 2 * shift * a0 / s.radius;
      const Chain3dResult& rr = m.solve_rotation(th);
      const Contact3dResult& c = rr.contacts[0];
      if (!rr.converged) {
        std::cerr << "airgrain-chain: the 3D rolling active set did not settle\n";
        return exit_numerical_instability;
      }
      csv.row({th, shift, c.rolling_moment, c.rolling_moment_current, c.force_centre_y / a0,
               c.force_centre_y_current / a0, c.active_y_min / a0, c.active_y_max / a0,
               double(c.n_active), c.normal_force, rr.wall_seconds});
      // k_r from the 0.2 a shift (the smallest shifts move the nodal pressure in node steps), at
      // the prestress load: the linearised gap g0 - theta y closes the overlap by a further s^2/R,
      // a second-order rise of F_n by 0.75 (s/a)^2 that the moment F_n s carries along, so
      //   k_r = (M_r / theta_rel) F_n(0) / F_n(theta_rel);
      // linearity: the same at 0.4 a over 0.2 a
      const double k_here = c.rolling_moment / th * (c0.normal_force / c.normal_force);
      if (shift == 0.2) {
        k_r = k_here;
        k_r_secant = c.rolling_moment / th;
        rolling_current = c.rolling_moment_current / c.rolling_moment;
      }
      if (shift == 0.4) rolling_linearity = k_here / k_r;
      if (liftoff_theta < 0 && c.active_y_min > c0.active_y_min) liftoff_theta = th;
      wall_two += rr.wall_seconds;
    }
    f_two = c0.normal_force;
  }
  const double k_hertz = pair.normal_stiffness(s.overlap);
  const double kt_granular = 8.0 *
                             effective_shear_modulus(p_.dynamics.material, p_.dynamics.material) *
                             std::sqrt(pair.r_eff * s.overlap);
  const double kt_mindlin = mindlin_tangential_stiffness(a_two, s.youngs_modulus, s.poisson_ratio);
  figure("3d_fe_normal_stiffness_N_per_m", k_n);
  figure("3d_fe_normal_stiffness_centres_N_per_m", k_n_centres);
  figure("3d_hertz_normal_stiffness_N_per_m", k_hertz);
  figure("3d_fe_tangential_stiffness_N_per_m", k_t);
  figure("3d_granular_tangential_stiffness_N_per_m", kt_granular);
  figure("3d_mindlin_tangential_stiffness_fe_radius_N_per_m", kt_mindlin);
  figure("3d_two_bead_wall_seconds", wall_two);
  figure("3d_fe_rolling_stiffness_N_m_per_rad", k_r);
  figure("3d_fe_rolling_moment_over_theta_at_0p2a_N_m_per_rad", k_r_secant);
  figure("3d_flat_punch_rolling_stiffness_N_m_per_rad", pair.rolling_stiffness(s.overlap));
  figure("3d_fe_rolling_stiffness_over_flat_punch", k_r / pair.rolling_stiffness(s.overlap));
  figure("3d_fe_rolling_stiffness_over_force_r_eff", k_r / (f_two * pair.r_eff));
  figure("3d_fe_rolling_stiffness_at_0p4a_over_0p2a", rolling_linearity);
  figure("3d_rolling_moment_deformed_over_reference", rolling_current);
  figure("3d_rolling_first_trailing_liftoff_theta_rad", liftoff_theta);
  figure("3d_flat_punch_liftoff_moment_N_m", pair.flat_punch_liftoff_moment(s.overlap));
  if (!cl_.quiet)
    std::cerr << "3d: F = " << pre.contacts[0].normal_force << " N, worst a err " << 100 * worst_a
              << " %, worst p0 err " << 100 * worst_p << " %; air load: max |T|/(mu F) "
              << worst_ratio << ", " << slipping << " slipping pairs; k_n FE/Hertz "
              << k_n / k_hertz << " (centres " << k_n_centres / k_hertz << "), k_t FE/granular "
              << k_t / kt_granular << ", k_r FE/flat punch "
              << k_r / pair.rolling_stiffness(s.overlap) << " (deformed-configuration moment "
              << rolling_current << " of it)\n";
  return exit_done;
}

// Accuracy against cost in 3D: two beads at the scene's overlap for each degree:cells pair.
int ChainRun::run_accuracy_study_3d() {
  const int t_fe = timers_.add("prestress 3d", TimerTable::Kind::effect, "two beads in 3D");
  SeriesCsv csv(dir_->file("accuracy_3d.csv"),
                {"degree", "cells per contact radius", "dofs", "cells", "h/a", "error a(F)",
                 "error p0(F)", "error F(delta)", "active-set iterations", "CG iterations",
                 "wall seconds"});
  const HertzContactPair pair = HertzContactPair::equal_spheres(
      p_.chain3d.radius, p_.chain3d.youngs_modulus, p_.chain3d.poisson_ratio);
  std::map<unsigned, analysis::PlotSeries> series;
  for (const Resolution3d& res : p_.study_3d) {
    Chain3dSettings s = p_.chain3d;
    s.supports = EndSupport3d::clamped;
    s.n_beads = 2;
    s.air_pressure = 0;
    s.friction = 0;
    s.degree = res.degree;
    s.cells_per_contact_radius = res.cells_per_contact_radius;
    Chain3dResult r;
    {
      auto sc = timers_.scope(t_fe);
      Chain3dModel m(s);
      r = m.solve_normal();
    }
    const Contact3dResult& c = r.contacts[0];
    const double ea = c.contact_radius / pair.contact_radius_at_force(c.normal_force) - 1;
    const double ep = c.peak_pressure / pair.peak_pressure_at_force(c.normal_force) - 1;
    const double ef = c.normal_force / pair.force(s.overlap) - 1;
    csv.row({double(res.degree), res.cells_per_contact_radius, double(r.n_dofs), double(r.n_cells),
             r.contact_cell_size / c.contact_radius, ea, ep, ef, double(r.active_set_iterations),
             double(r.cg_iterations), r.wall_seconds});
    auto& sr = series[res.degree];
    sr.label = "Q" + std::to_string(res.degree) + " (3D)";
    sr.color = analysis::plot_color(int(res.degree) - 1);
    sr.markers = true;
    sr.x.push_back(r.wall_seconds);
    sr.y.push_back(std::max(std::abs(ea), std::abs(ep)));
    if (!cl_.quiet)
      std::cerr << "3d Q" << res.degree << ", " << res.cells_per_contact_radius
                << " cells/a: " << r.n_dofs << " dofs, a err " << 100 * ea << " %, p0 err "
                << 100 * ep << " %, F(delta) err " << 100 * ef << " %, " << r.wall_seconds
                << " s\n";
  }
  analysis::Plot plot("3D TWO BEADS: HERTZ ERROR AGAINST WALL TIME", "WALL TIME PER SOLVE (S)",
                      "MAX(|A ERR|, |P0 ERR|)");
  plot.log_x().log_y();
  for (auto& [d, sr] : series) plot.add(sr);
  plot.write_png(dir_->file("accuracy_3d.png"));
  return exit_done;
}

int ChainRun::run_lifetime_sweep() {
  const int t_dyn = timers_.add("breakage", TimerTable::Kind::effect, "chain breakage runs");
  auto sweep = [&](const std::string& stem, const std::vector<double>& values, bool pressure) {
    SeriesCsv csv(dir_->file(stem + ".csv"),
                  {pressure ? "pressure difference [Pa]" : "overlap / sigma", "chain lifetime [s]",
                   "yield time [s]", "breach contact", "steps", "wall seconds",
                   "rolling limit time [s]"});
    std::vector<double> x, y;
    for (const double v : values) {
      ChainDynamicsSettings d = p_.dynamics;
      if (pressure)
        d.pressure_difference = v;
      else
        d.overlap = v * d.diameter;
      d.stop_at_breach = true;
      d.after_breach = 0;
      check_time_step(p_, d);
      ChainDynamicsResult r;
      {
        auto sc = timers_.scope(t_dyn);
        r = run_chain_dynamics(d);
      }
      csv.row({v, r.breached ? r.chain_lifetime : -1.0, r.yielded ? r.yield_time : -1.0,
               double(r.breach_contact), double(r.steps), r.wall_seconds, r.rolling_limit_time});
      if (r.breached) {
        x.push_back(v);
        y.push_back(1e3 * r.chain_lifetime);
      }
      if (!cl_.quiet)
        std::cerr << stem << " " << v << ": "
                  << (r.breached ? "t_chain " + num(r.chain_lifetime) + " s" : "no breach") << "\n";
    }
    analysis::Plot plot(pressure ? "CHAIN LIFETIME AGAINST DELTA P"
                                 : "CHAIN LIFETIME AGAINST OVERLAP",
                        pressure ? "DELTA P (PA)" : "OVERLAP / SIGMA", "T_CHAIN (MS)");
    plot.log_x().log_y();
    plot.add_points(x, y, "T_CHAIN", 0);
    plot.write_png(dir_->file(stem + ".png"));
  };
  sweep("lifetime_vs_pressure", p_.sweep_pressures, true);
  sweep("lifetime_vs_overlap", p_.sweep_overlaps, false);
  return exit_done;
}

void ChainRun::read_restart(const std::string& dir) {
  if (!(p_.mode == ChainMode::chain && p_.prestress == PrestressModel::three_d && p_.lifetime_3d))
    throw InputError("command line", "--restart", dir,
                     "the run directory of a 3D lifetime march (Prestress/model = 3d, "
                     "Prestress/3D/Lifetime/march = true)");
  resume_file_ = latest_checkpoint(dir + "/checkpoints");
  if (resume_file_.empty())
    throw InputError("command line", "--restart", dir,
                     "a run directory with checkpoints/checkpoint_*.h5 (Prestress/3D/Lifetime/"
                     "checkpoint interval > 0)");
  try {
    resume_ = std::make_unique<Chain3dMarchState>(read_march_checkpoint(resume_file_));
  } catch (const std::exception& e) {
    throw InputError(resume_file_, "checkpoint", e.what(),
                     "a 3D lifetime march checkpoint written by airgrain-chain");
  }
  // the settings it can be checked against before the chain is built (the rest: Chain3dModel)
  const Chain3dMarchSettings& m = p_.march_3d;
  const auto check = [&](const char* entry, double was, double is) {
    if (was != is)
      throw InputError(resume_file_, std::string("checkpoint: Prestress/3D/Lifetime/") + entry,
                       num(was), num(is) + ", as in " + dir + "/parameters.prm");
  };
  check("time step", resume_->time_step, m.time_step);
  check("newmark gamma", resume_->newmark_gamma, m.newmark_gamma);
  check("output interval", resume_->output_interval, m.output_interval);
  check("contacts (0 frozen, 1 active set)", resume_->contacts, int(m.contacts));
  check("contact kinematics (0 linear, 1 finite rotations)", resume_->kinematics,
        int(m.kinematics));
  check("geometric stiffness (0/1)", resume_->geometric_stiffness, m.geometric_stiffness);
}

int ChainRun::execute() {
  started_ = utc_now_iso();
  ChainParameters::declare(prm_);
  if (cl_.print_parameters) {
    print_parameter_documentation(prm_, std::cout);
    return exit_done;
  }
  // --restart DIR (the 3D lifetime march): the parameters of DIR, of which only the march's end
  // time and checkpoint interval may be changed (--set), so that the stages before the march
  // write again what they wrote the first time
  const bool restart = !cl_.restart_dir.empty();
  std::string file = cl_.case_file;
  if (restart) {
    if (!file.empty())
      throw InputError("command line", "CASE.prm", file,
                       "no case file with --restart DIR (the run's parameters are "
                       "DIR/parameters.prm)");
    RunDirectory::check_usable(cl_.restart_dir, RunDirectory::Policy::restart);
    file = cl_.restart_dir + "/parameters.prm";
    for (const std::string& o : cl_.overrides) {
      std::string entry = o.substr(0, o.find('='));
      entry.erase(entry.find_last_not_of(" \t") + 1);
      if (entry != "Prestress/3D/Lifetime/end time" &&
          entry != "Prestress/3D/Lifetime/checkpoint interval")
        throw InputError("command line", "--set", o,
                         "with --restart only Prestress/3D/Lifetime/end time or "
                         "Prestress/3D/Lifetime/checkpoint interval");
    }
  }
  if (file.empty())
    throw InputError("command line", "CASE.prm", "", "a parameter file (.prm or .json)");
  parse_parameters(prm_, file, cl_.overrides);
  p_.parse(prm_, file);
  std::string out = restart ? cl_.restart_dir : cl_.output_dir;
  if (out.empty()) out = "runs/" + std::filesystem::path(file).stem().string();
  auto policy = restart         ? RunDirectory::Policy::restart
                : cl_.overwrite ? RunDirectory::Policy::overwrite
                                : RunDirectory::Policy::fresh;
  // MPI (vms_chain/chain_3d.h): every rank runs the whole study, sharing only the 3D elasticity
  // solves; rank 0 writes the results, the others a private scratch directory removed at the end.
  // Every rank checks the output directory before rank 0 creates it, and all stop (exit 2) if
  // any check fails, so that no rank waits alone in a collective solve.
  const unsigned rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  int failed = 0;
  try {
    RunDirectory::check_usable(out, policy);
    if (p_.mode != ChainMode::accuracy_study) check_time_step(p_, p_.dynamics);
    if (restart) read_restart(out);
  } catch (const InputError&) {
    failed = 1;
    MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    throw;
  }
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (failed)
    throw InputError("command line", "--output", out,
                     "a directory every MPI rank can use (another rank refused it)");
  // removed however the run ends (a later error, exit 3)
  struct Scratch {
    std::filesystem::path path;
    ~Scratch() {
      std::error_code ec;
      if (!path.empty()) std::filesystem::remove_all(path, ec);
    }
  } scratch_dir;
  std::filesystem::path& scratch = scratch_dir.path;
  if (rank > 0) {
    scratch = std::filesystem::temp_directory_path() /
              ("airgrain-chain-rank" + std::to_string(rank) + "-" + std::to_string(::getpid()));
    out = scratch.string(), policy = RunDirectory::Policy::overwrite;
  }
  dir_ = std::make_unique<RunDirectory>(out, policy);
  write_file_atomically(dir_->file("parameters.prm"), parameters_as_prm(prm_));
  int code = exit_done;
  switch (p_.mode) {
  case ChainMode::chain:
    code = p_.prestress == PrestressModel::three_d ? run_chain_3d() : run_chain_study();
    break;
  case ChainMode::accuracy_study:
    code = p_.prestress == PrestressModel::three_d ? run_accuracy_study_3d() : run_accuracy_study();
    break;
  case ChainMode::lifetime_sweep:
    code = run_lifetime_sweep();
    break;
  }
  write_manifest();
  if (!cl_.quiet) std::cerr << timers_.report(wall_.seconds()) << "results in " << out << "\n";
  return code;
}

} // namespace

int run_chain(const CommandLine& cl) {
  ChainRun run(cl);
  return run.execute();
}

} // namespace airgrain::chain
