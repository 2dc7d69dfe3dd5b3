#include "coupled/cell_run.h"

#include "core/checkpoint_files.h"
#include "core/constants.h"
#include "core/exit_codes.h"
#include "core/hdf5_file.h"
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
#include "core/xdmf.h"
#include "coupled/air_checkpoint.h"
#include "coupled/air_coupling.h"
#include "coupled/air_output.h"
#include "coupled/bed_voids.h"
#include "coupled/cell_parameters.h"
#include "coupled/cell_scene.h"
#include "coupled/front_view.h"
#include "granular/dem_state_io.h"
#include "granular/time_step.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace airgrain {

namespace {

// The watchdog (DESIGN.md §5): non-finite state, speed or overlap beyond bounds, grains lost.
struct WatchdogReport {
  bool ok = true;
  std::string message;
};

WatchdogReport watchdog(const CellScene& sc, const CellParameters& p) {
  const DemSystem& sys = *sc.system;
  const Particles& g = sys.particles;
  char buf[512];
  for (std::size_t i = 0; i < g.n_local(); ++i) {
    const Vec3& x = g.x[i];
    const Vec3& v = g.v[i];
    if (!isfinite(x) || !isfinite(v) || !isfinite(g.omega[i])) {
      std::snprintf(buf, sizeof buf,
                    "non-finite state of grain %lld at step %lld (t = %.6e s): x = (%g, %g, %g), "
                    "v = (%g, %g, %g)",
                    (long long)g.id[i], (long long)sys.step_count, sys.time, x.x, x.y, x.z, v.x,
                    v.y, v.z);
      return {false, buf};
    }
    const double speed = norm(v);
    if (speed > p.max_speed) {
      std::snprintf(buf, sizeof buf,
                    "grain %lld moves at %.4g m/s > Watchdog/max speed = %g m/s at step %lld "
                    "(t = %.6e s)",
                    (long long)g.id[i], speed, p.max_speed, (long long)sys.step_count, sys.time);
      return {false, buf};
    }
    const double z = cell_frame_z(sc, x.z, sys.time);
    const double r = sc.radial ? std::hypot(x.x, x.y) : x.y;
    if (z < sc.z_min || z > sc.z_max || r < sc.r_min || r > sc.r_max) {
      std::snprintf(buf, sizeof buf,
                    "grain %lld left the cell at step %lld (t = %.6e s): position (%g, %g, %g)",
                    (long long)g.id[i], (long long)sys.step_count, sys.time, x.x, x.y, x.z);
      return {false, buf};
    }
  }
  if (sys.diagnostics.max_overlap_ratio > p.max_overlap) {
    std::snprintf(buf, sizeof buf,
                  "overlap of grain %lld is %.4g of its diameter > Watchdog/max overlap = %g at "
                  "step %lld (t = %.6e s)",
                  (long long)sys.diagnostics.max_overlap_id, sys.diagnostics.max_overlap_ratio,
                  p.max_overlap, (long long)sys.step_count, sys.time);
    return {false, buf};
  }
  return {};
}

// Gamma of a prescribed motion z(t): the largest |z''| over the run, at least its first 0.1 s (a
// few periods of the paper's 17-40 Hz) and at most its first second, sampled at 20000 points.
double peak_acceleration(const TimeFunction& z, double end_time) {
  const double T = std::min(1.0, std::max(end_time, 0.1));
  double a = 0;
  for (int k = 0; k <= 20000; ++k) a = std::max(a, std::abs(z.second_derivative(T * k / 20000.0)));
  return a;
}

class CellRun {
public:
  CellRun(const CommandLine& cl) : cl_(cl) {}
  int execute();

private:
  void parse_input();
  void write_series_row();
  void write_snapshot();
  void write_view();
  void write_checkpoint();
  void restore_air_snapshots(double t_checkpoint);
  void write_manifest(const std::string& status, const std::string& message);
  double bed_top() const;
  int stop_unstable(const WatchdogReport& r, ProgressDisplay& progress, const Stopwatch& loop);

  CommandLine cl_;
  dealii::ParameterHandler prm_;
  CellParameters p_;
  CellScene scene_;
  std::unique_ptr<RunDirectory> dir_;
  std::unique_ptr<SeriesCsv> series_;
  std::unique_ptr<AirCoupling> air_;
  std::vector<AirSnapshot> air_snapshots_;
  double min_floor_pressure_ = 0;
  std::vector<XdmfSnapshot> snapshots_;
  TimerTable timers_;
  int t_output_ = -1, t_settle_ = -1, t_voids_ = -1;
  Stopwatch wall_;
  double loop_seconds_ = 0;
  std::string started_;
  std::string restarted_from_;
  TimeStepLimits limits_;
  std::int64_t first_step_ = 0;
  // headline figures
  double settled_bed_height_ = 0, settle_seconds_ = 0;
  double sum_com_ = 0, max_com_ = -1e300;
  long n_rows_ = 0, n_airborne_rows_ = 0;
  double max_overlap_seen_ = 0;
  double weight_ = 0;
  double gamma_ = 0;                             // A w^2 / g, or max |z''|/g of a motion expression
  double sum_void_area_ = 0, max_void_area_ = 0; // S* of the series rows
};

void CellRun::parse_input() {
  CellParameters::declare(prm_);
  std::string file = cl_.case_file;
  if (!cl_.restart_dir.empty()) {
    RunDirectory::check_usable(cl_.restart_dir, RunDirectory::Policy::restart);
    if (file.empty()) file = cl_.restart_dir + "/parameters.prm";
  }
  if (file.empty() && !cl_.print_parameters)
    throw InputError("command line", "case file", "(none)", "a parameter file CASE.prm");
  p_.source_file = file;
  p_.overrides = cl_.overrides;
  parse_parameters(prm_, file, cl_.overrides);
  p_.parse(prm_);
}

double CellRun::bed_top() const {
  // 95th percentile of grain tops in the cell frame: the free-surface height, robust to a few
  // grains thrown above it.
  const Particles& g = scene_.system->particles;
  std::vector<double> z(g.n_local());
  for (std::size_t i = 0; i < z.size(); ++i)
    z[i] = cell_frame_z(scene_, g.x[i].z, scene_.system->time) + g.radius[i];
  if (z.empty()) return 0;
  const std::size_t k = std::min(z.size() - 1, std::size_t(0.95 * double(z.size())));
  std::nth_element(z.begin(), z.begin() + k, z.end());
  return z[k];
}

void CellRun::write_series_row() {
  DemSystem& sys = *scene_.system;
  const Particles& g = sys.particles;
  double m = 0, mz = 0;
  for (std::size_t i = 0; i < g.n_local(); ++i) {
    m += g.mass[i];
    mz += g.mass[i] * cell_frame_z(scene_, g.x[i].z, sys.time);
  }
  const double com = mz / m;
  const double floor_load = scene_.floor_wall >= 0 ? -sys.wall_forces()[scene_.floor_wall].z : 0.0;
  const double phase = std::fmod(p_.angular_frequency() * sys.time / (2 * M_PI), 1.0);
  std::vector<double> row{sys.time,
                          scene_.cell_motion.value(sys.time),
                          phase,
                          sys.kinetic_energy(),
                          sys.rotational_energy(),
                          com,
                          bed_top(),
                          double(sys.diagnostics.n_contacts),
                          double(sys.diagnostics.n_wall_contacts),
                          sys.diagnostics.max_overlap_ratio,
                          floor_load};
  if (air_) {
    const double pf = floor_layer_pressure(air_->air());
    min_floor_pressure_ = std::min(min_floor_pressure_, pf);
    double umax = 0;
    for (int c = 0; c < 3; ++c)
      for (double u : air_->air().u.c[c]) umax = std::max(umax, std::abs(u));
    row.push_back(pf);
    row.push_back(umax);
  }
  if (p_.void_pixels_per_diameter > 0) {
    TimerTable::Scope sc(timers_, t_voids_);
    const BedVoids v = measure_bed_voids(scene_, p_, sys.time, p_.void_pixels_per_diameter);
    row.push_back(v.void_area);
    row.push_back(v.normalized_void_area);
    row.push_back(double(v.voids));
    sum_void_area_ += v.normalized_void_area;
    max_void_area_ = std::max(max_void_area_, v.normalized_void_area);
  }
  series_->row(row);
  sum_com_ += com;
  max_com_ = std::max(max_com_, com);
  ++n_rows_;
  if (floor_load < 0.01 * weight_) ++n_airborne_rows_;
  max_overlap_seen_ = std::max(max_overlap_seen_, sys.diagnostics.max_overlap_ratio);
}

void CellRun::write_snapshot() {
  DemSystem& sys = *scene_.system;
  char name[64];
  std::snprintf(name, sizeof name, "snapshots/particles_%06zu.h5", snapshots_.size());
  const std::string path = dir_->file(name);
  {
    Hdf5File f(path + ".tmp", Hdf5File::Mode::create);
    ::airgrain::write_snapshot(f, sys);
  }
  commit_file_atomically(path + ".tmp", path);
  snapshots_.push_back({sys.time, name, sys.particles.n_local()});
  if (air_) {
    char aname[64];
    std::snprintf(aname, sizeof aname, "snapshots/air_%06zu.h5", air_snapshots_.size());
    const std::string apath = dir_->file(aname);
    write_air_field(apath + ".tmp", air_->air(), sys.time);
    commit_file_atomically(apath + ".tmp", apath);
    air_snapshots_.push_back({sys.time, aname});
    write_file_atomically(dir_->file("air.xdmf"), air_xdmf(air_->air().grid(), air_snapshots_));
  }
  write_file_atomically(dir_->file("particles.xdmf"),
                        particle_xdmf(snapshots_, {{"id", 1, "Int"},
                                                   {"radius", 1},
                                                   {"velocity", 3},
                                                   {"angular_velocity", 3},
                                                   {"force", 3}}));
}

int CellRun::stop_unstable(const WatchdogReport& r, ProgressDisplay& progress,
                           const Stopwatch& loop) {
  progress.finish();
  loop_seconds_ = loop.seconds();
  std::cerr << "airgrain-cell: numerical instability: " << r.message
            << "\n  the last good checkpoint is kept in " << dir_->file("checkpoints") << "\n";
  write_manifest("numerical instability", r.message);
  return exit_numerical_instability;
}

void CellRun::write_view() {
  DemSystem& sys = *scene_.system;
  char name[64], label[128];
  std::snprintf(name, sizeof name, "views/front_t%09.5f.png", sys.time);
  std::snprintf(label, sizeof label, "T = %.4f S   GAMMA = %.2f   %.1f HZ", sys.time, gamma_,
                p_.angular_frequency() / (2 * M_PI));
  FrontViewOptions opt;
  opt.width = p_.view_width;
  opt.label = label;
  write_front_view(scene_, p_, sys.time, opt, dir_->file(name));
}

void CellRun::write_checkpoint() {
  DemSystem& sys = *scene_.system;
  const std::string cdir = dir_->subdirectory("checkpoints");
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint_%012lld.h5", (long long)sys.step_count);
  const std::string path = cdir + "/" + name;
  {
    Hdf5File f(path + ".tmp", Hdf5File::Mode::create);
    write_checkpoint_state(f, sys);
    if (air_) write_air_checkpoint(f, *air_);
    f.flush();
  }
  commit_file_atomically(path + ".tmp", path);
  keep_latest_checkpoints(cdir, 2);
  // Same neighbour list in a continued and a restarted run (bit-identical restart).
  sys.rebuild_neighbors();
}

// A restart keeps the air fields written up to the checkpoint and removes later ones.
void CellRun::restore_air_snapshots(double t_ck) {
  for (const auto& [t, name] : snapshots_up_to(dir_->file("snapshots"), "air_", t_ck))
    air_snapshots_.push_back({t, "snapshots/" + name});
}

void CellRun::write_manifest(const std::string& status, const std::string& message) {
  DemSystem& sys = *scene_.system;
  const double wall = wall_.seconds();
  const double steps = double(sys.step_count - first_step_);
  JsonWriter j;
  j.begin_object();
  j.value("program", "airgrain-cell");
  j.value("version", version);
  j.value("git", git_version);
  j.value("case", p_.source_file);
  j.value("host", host_name());
  j.value("started", started_);
  j.value("ended", utc_now_iso());
  j.value("status", status);
  if (!message.empty()) j.value("message", message);
  if (!restarted_from_.empty()) j.value("restarted_from", restarted_from_);
  j.value("wall_seconds", wall);
  j.value("time_loop_seconds", loop_seconds_);
  j.value("settling_seconds", settle_seconds_);
  j.value("simulated_time", sys.time);
  j.value("steps", (long long)(sys.step_count - first_step_));
  j.value("grains", (long long)sys.particles.n_local());
  j.value("dem_threads", (long long)sys.threads());
  j.value("particle_steps_per_second",
          loop_seconds_ > 0 ? steps * double(sys.particles.n_local()) / loop_seconds_ : 0.0);
  j.value("models", sys.describe_models());
  write_time_shares(j, timers_, wall);
  j.begin_object("figures");
  j.value("Gamma", gamma_);
  j.value("frequency_hz", p_.angular_frequency() / (2 * M_PI));
  j.value("time_step", p_.dt);
  j.value("largest_safe_time_step", limits_.max_dt());
  j.value("rayleigh_time", limits_.rayleigh_time);
  j.value("contact_time", limits_.contact_time);
  j.value("fill_solid_fraction", scene_.fill.solid_fraction);
  j.value("settled_bed_height", settled_bed_height_);
  j.value("mean_centre_of_mass_height", n_rows_ ? sum_com_ / n_rows_ : 0.0);
  j.value("max_centre_of_mass_height", n_rows_ ? max_com_ : 0.0);
  j.value("airborne_fraction_of_time", n_rows_ ? double(n_airborne_rows_) / n_rows_ : 0.0);
  j.value("max_overlap_ratio", max_overlap_seen_);
  j.value("neighbour_builds", (long long)sys.neighbors.builds);
  if (air_) j.value("min_gap_pressure", min_floor_pressure_);
  if (p_.void_pixels_per_diameter > 0) {
    j.value("mean_normalized_void_area", n_rows_ ? sum_void_area_ / n_rows_ : 0.0);
    j.value("max_normalized_void_area", max_void_area_);
  }
  j.end_object();
  j.raw("parameters", parameters_as_json(prm_));
  j.end_object();
  write_file_atomically(dir_->file("run.json"), j.str());
}

int CellRun::execute() {
  started_ = utc_now_iso();
  parse_input();
  if (cl_.print_parameters) {
    print_parameter_documentation(prm_, std::cout);
    return exit_done;
  }
  const bool restart = !cl_.restart_dir.empty();
  std::string out = restart ? cl_.restart_dir : cl_.output_dir;
  if (out.empty()) out = "runs/" + fs::path(p_.source_file).stem().string();
  const auto policy =
      restart ? RunDirectory::Policy::restart
              : (cl_.overwrite ? RunDirectory::Policy::overwrite : RunDirectory::Policy::fresh);
  RunDirectory::check_usable(out, policy);
  std::string checkpoint;
  if (restart) {
    checkpoint = latest_checkpoint(out + "/checkpoints");
    if (checkpoint.empty())
      throw InputError("command line", "--restart", out, "a run directory with checkpoints/");
  }

  // Scene and grains, then the time-step check: all before anything is written.
  scene_ = make_cell_scene(p_);
  gamma_ = p_.motion_expression.empty()
               ? p_.gamma_value()
               : peak_acceleration(scene_.cell_motion, p_.end_time) / constants::standard_gravity;
  DemSystem& sys = *scene_.system;
  if (restart) {
    Hdf5File f(checkpoint, Hdf5File::Mode::read);
    read_checkpoint_state(f, sys);
    restarted_from_ = checkpoint;
  } else {
    add_cell_grains(scene_, p_);
  }
  const double w = p_.angular_frequency();
  const double v_impact = p_.impact_speed > 0
                              ? p_.impact_speed
                              : p_.amplitude * w + std::sqrt(2 * 9.81 * p_.sizes.diameter);
  limits_ = time_step_limits(sys, v_impact);
  if (p_.dt > limits_.max_dt() && !p_.accept_unsafe_dt) {
    char dt_text[32], lim_text[32];
    std::snprintf(dt_text, sizeof dt_text, "%g", p_.dt);
    std::snprintf(lim_text, sizeof lim_text, "%.4g", limits_.max_dt());
    throw InputError(p_.origin("Time/time step"), "Time/time step", dt_text,
                     std::string("at most ") + lim_text + " s (" + limits_.explain(p_.dt) +
                         "), or set Time/accept unsafe time step = true");
  }
  for (std::size_t i = 0; i < sys.particles.n_local(); ++i) weight_ += sys.particles.mass[i] * 9.81;

  dir_ = std::make_unique<RunDirectory>(out, policy);
  dir_->subdirectory("snapshots");
  dir_->subdirectory("views");
  write_file_atomically(dir_->file("parameters.prm"), parameters_as_prm(prm_));
  install_interrupt_handlers();
  const bool quiet = cl_.quiet;
  if (!quiet)
    std::cerr << "airgrain-cell " << git_version << ": " << scene_.describe()
              << "; Gamma = " << gamma_ << "; " << sys.describe_models() << "\n  "
              << limits_.explain(p_.dt) << "\n";

  sys.attach_timers(&timers_);
  t_output_ = timers_.add("output", TimerTable::Kind::phase);
  t_settle_ = timers_.add("settling", TimerTable::Kind::phase);
  if (p_.void_pixels_per_diameter > 0)
    t_voids_ = timers_.add("void analysis", TimerTable::Kind::phase,
                           "front view rendered and analysed for voids at every series row "
                           "(part of output)");
  if (restart) {
    sys.setup(/*keep_forces=*/true);
    // snapshots up to the checkpoint stay, later ones go
    const double t_ck = sys.time;
    for (const auto& [t, name] : snapshots_up_to(dir_->file("snapshots"), "particles_", t_ck)) {
      Hdf5File f(dir_->file("snapshots/" + name), Hdf5File::Mode::read);
      snapshots_.push_back({t, "snapshots/" + name, std::size_t(f.read_int64("/id").size())});
    }
  } else {
    // Settling under gravity, vibration held still.
    TimerTable::Scope sc(timers_, t_settle_);
    const TimeFunction frame = sys.settings.frame_motion;
    std::vector<TimeFunction> wall_motion;
    for (auto& wl : sys.walls) {
      wall_motion.push_back(wl.motion);
      wl.motion = TimeFunction::none();
    }
    sys.settings.frame_motion = TimeFunction::none();
    sys.setup();
    Stopwatch sw;
    if (p_.settle_time > 0) {
      ProgressDisplay prog(!quiet, std::int64_t(p_.settle_time / p_.dt));
      const std::int64_t n = std::int64_t(std::llround(p_.settle_time / p_.dt));
      for (std::int64_t k = 0; k < n; ++k) {
        sys.step();
        prog.update(k + 1, sys.time, sys.particles.n_local());
        if ((k + 1) % p_.check_interval == 0 || k + 1 == n) {
          const WatchdogReport r = watchdog(scene_, p_);
          if (!r.ok) {
            prog.finish();
            std::cerr << "airgrain-cell: numerical instability while settling: " << r.message
                      << "\n";
            write_manifest("numerical instability", "settling: " + r.message);
            return exit_numerical_instability;
          }
        }
        if (pending_interrupt()) break;
      }
      prog.finish();
    }
    settle_seconds_ = sw.seconds();
    sys.settings.frame_motion = frame;
    for (std::size_t k = 0; k < sys.walls.size(); ++k) sys.walls[k].motion = wall_motion[k];
    sys.time = 0;
    sys.step_count = 0;
    for (auto& wl : sys.walls) wl.update(0);
    // With moving walls the settled bed must move with the cell at t = 0, as it does at rest in
    // the cell frame: v += z'(0) e_z.
    if (p_.vibration_method == VibrationMethod::moving_walls)
      for (std::size_t i = 0; i < sys.particles.n_local(); ++i)
        sys.particles.v[i].z += scene_.cell_motion.derivative(0.0);
    sys.setup(/*keep_forces=*/true); // effects now include the vibration
    settled_bed_height_ = bed_top();
  }
  first_step_ = sys.step_count;
  if (p_.has_effect("air")) {
    // the bed settles dry; the air starts at rest around it when the vibration starts
    air_ = std::make_unique<AirCoupling>(p_.air.grid(p_, p_.source_file), p_.air.properties,
                                         p_.air.coupling);
    air_->attach_timers(&timers_);
    if (restart) {
      Hdf5File f(checkpoint, Hdf5File::Mode::read);
      read_air_checkpoint(f, checkpoint, sys, *air_);
      restore_air_snapshots(sys.time);
    } else {
      air_->initialize(sys);
    }
    if (!quiet) {
      const AirGrid& g = air_->air().grid();
      std::cerr << "  air: " << g.n[0] << " x " << g.n[1] << " x " << g.n[2]
                << " cells, coupling every " << p_.air.coupling.interval << " DEM steps\n";
    }
  }
  std::vector<std::string> columns{"time",
                                   "cell_z",
                                   "phase",
                                   "kinetic_energy",
                                   "rotational_energy",
                                   "centre_of_mass_z",
                                   "bed_top",
                                   "contacts",
                                   "wall_contacts",
                                   "max_overlap_ratio",
                                   "floor_load"};
  if (air_) {
    columns.push_back("gap_pressure"); // Pa, gauge, mean of the lowest air cell layer
    columns.push_back("max_air_speed");
  }
  if (p_.void_pixels_per_diameter > 0) {
    columns.push_back("void_area");            // m^2, S of the front view (Sec. IV A 2)
    columns.push_back("normalized_void_area"); // S* = S/(H0 C)
    columns.push_back("voids");                // number of voids
  }
  series_ = std::make_unique<SeriesCsv>(dir_->file("series.csv"), columns, restart, sys.time);
  timers_.reset_times();
  wall_.restart();

  auto every = [&](double interval) -> std::int64_t {
    return interval > 0 ? std::max<std::int64_t>(1, std::llround(interval / p_.dt)) : 0;
  };
  // The end step counts from the current state, so a restart may change dt.
  const std::int64_t n_end =
      sys.step_count + std::max<std::int64_t>(0, std::llround((p_.end_time - sys.time) / p_.dt));
  const std::int64_t k_series = every(p_.series_interval), k_snap = every(p_.snapshot_interval),
                     k_view = every(p_.view_interval), k_ck = every(p_.checkpoint_interval);
  if (!restart) {
    TimerTable::Scope sc(timers_, t_output_);
    write_series_row();
    if (k_snap) write_snapshot();
    if (k_view) write_view();
  }
  ProgressDisplay progress(!quiet, n_end, sys.step_count);
  Stopwatch loop;
  const int air_interval = air_ ? p_.air.coupling.interval : 0;
  while (sys.step_count < n_end) {
    // the air steps at fixed step numbers (counted from the start of the vibration), so that a
    // restarted run steps it where the continued one does
    if (air_ && sys.step_count % air_interval == 0) air_->step(sys, air_interval * p_.dt);
    sys.step();
    const std::int64_t k = sys.step_count;
    progress.update(k, sys.time, sys.particles.n_local());
    if (k % p_.check_interval == 0 || k == n_end) {
      const WatchdogReport r = watchdog(scene_, p_);
      if (!r.ok) return stop_unstable(r, progress, loop);
    }
    {
      TimerTable::Scope sc(timers_, t_output_);
      if (k_series && k % k_series == 0) write_series_row();
      if (k_snap && k % k_snap == 0) write_snapshot();
      if (k_view && k % k_view == 0) write_view();
      if (k_ck && k % k_ck == 0 && k != n_end) {
        const WatchdogReport r = watchdog(scene_, p_); // never checkpoint a bad state
        if (!r.ok) return stop_unstable(r, progress, loop);
        write_checkpoint();
      }
    }
    if (const int sig = pending_interrupt()) {
      const WatchdogReport r = watchdog(scene_, p_);
      if (!r.ok) return stop_unstable(r, progress, loop);
      progress.finish();
      loop_seconds_ = loop.seconds();
      write_checkpoint();
      write_manifest("interrupted", "signal " + std::to_string(sig) + "; checkpoint written");
      std::cerr << "airgrain-cell: interrupted at t = " << sys.time
                << " s; checkpoint written; continue with --restart " << out << "\n";
      return exit_code_for_signal(sig);
    }
  }
  progress.finish();
  loop_seconds_ = loop.seconds();
  if (const WatchdogReport r = watchdog(scene_, p_); !r.ok) return stop_unstable(r, progress, loop);
  {
    TimerTable::Scope sc(timers_, t_output_);
    write_checkpoint();
    if (k_snap && (snapshots_.empty() || snapshots_.back().time < sys.time)) write_snapshot();
    if (k_view && n_end % k_view != 0) write_view();
  }
  write_manifest("done", "");
  if (!quiet) {
    const double wall = wall_.seconds();
    std::fprintf(
        stderr, "airgrain-cell: done, %lld steps of %zu grains in %.2f s (%.3g particle-steps/s)\n",
        (long long)(sys.step_count - first_step_), sys.particles.n_local(), wall,
        loop_seconds_ > 0
            ? double(sys.step_count - first_step_) * double(sys.particles.n_local()) / loop_seconds_
            : 0.0);
    std::cerr << timers_.report(wall) << "results in " << out << "\n";
  }
  return exit_done;
}

} // namespace

int run_cell(const CommandLine& cl) {
  try {
    CellRun run(cl);
    return run.execute();
  } catch (const InputError& e) {
    std::cerr << "airgrain-cell: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "airgrain-cell: error: " << e.what() << "\n";
    return exit_failure;
  }
}

} // namespace airgrain
