#include "meshfree/scene_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <deal.II/base/parameter_handler.h>

#include "analysis/box_counting.h"
#include "analysis/chains.h"
#include "analysis/plot.h"
#include "analysis/schulz_fit.h"
#include "analysis/snapshot.h"
#include "core/checkpoint_files.h"
#include "core/exit_codes.h"
#include "core/hdf5_file.h"
#include "core/image.h"
#include "core/input_error.h"
#include "core/json_writer.h"
#include "core/parameters.h"
#include "core/progress.h"
#include "core/run_directory.h"
#include "core/run_manifest.h"
#include "core/series_csv.h"
#include "core/signals.h"
#include "core/timers.h"
#include "core/xdmf.h"
#include "granular/dem_state_io.h"
#include "granular/time_step.h"
#include "meshfree/assembly_checkpoint.h"
#include "meshfree/scene_parameters.h"

namespace airgrain::meshfree {

bool is_scene_case(const std::string& case_file) {
  std::ifstream in(case_file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string a, b;
    words >> a >> b;
    if (a == "subsection" && b == "Assembly") return true;
  }
  return false;
}

namespace {

// Chains of one snapshot (paper Fig. 5 b-d) through analysis/.
struct ChainStatistics {
  double time = 0;
  analysis::ChainSizeDistribution distribution;
  std::size_t largest = 0, chains = 0;
  bool schulz_ok = false;
  analysis::SchulzFit schulz;
  bool boxes_ok = false;
  analysis::BoxCount boxes;
  std::vector<std::size_t> chain_of; // by snapshot row
  std::vector<std::size_t> largest_members;
};

ChainStatistics chain_statistics(const std::string& snapshot, const SceneParameters& p) {
  const analysis::Snapshot s = analysis::read_snapshot(snapshot, true);
  analysis::ChainCriteria criteria;
  criteria.touch_tolerance = p.touch_tolerance * p.bed.diameter;
  const analysis::Chains ch = analysis::find_chains(s, criteria);
  ChainStatistics c;
  c.time = s.time;
  c.distribution = analysis::chain_size_distribution(ch);
  c.chains = ch.members.size();
  c.largest = ch.members.empty() ? 0 : ch.members[0].size();
  c.chain_of = ch.chain_of;
  if (!ch.members.empty()) c.largest_members = ch.members[0];
  std::vector<double> small;
  for (std::size_t n : ch.sizes())
    if (n >= 2 && n <= p.schulz_max_size) small.push_back(double(n));
  try {
    c.schulz = analysis::fit_schulz(small);
    c.schulz_ok = true;
  } catch (const std::exception&) {
  }
  if (c.largest >= 16) {
    std::vector<Vec3> pts;
    for (std::size_t row : c.largest_members) pts.push_back(s.position[row]);
    analysis::BoxCountOptions o;
    o.min_size = 0.88 * p.bed.diameter; // the paper's lower bound
    o.grid_offsets = 2;
    try {
      c.boxes = analysis::box_count_points(analysis::project_points(pts, "xz"), 2, o);
      c.boxes_ok = true;
    } catch (const std::exception&) {
    }
  }
  return c;
}

// What the air effect solves, from the scene's settings (the run report names it).
std::string air_effect_detail(const FlowSettings& f) {
  std::string d =
      f.model == FlowModel::stokes ? "BDF2 unsteady Stokes" : "BDF2 Navier-Stokes (Picard)";
  d += " on the node cloud, ";
  d += f.solver == LinearSolver::direct ? "UMFPACK LU" : "block-preconditioned FGMRES (ML AMG)";
  d += f.pressure_stabilization == PressureStabilization::consistent
           ? ", residual-based pressure stabilization"
           : ", Laplacian pressure stabilization next to the surfaces";
  return d;
}

void write_distribution(const ChainStatistics& c, const std::string& path) {
  SeriesCsv csv(path, {"size", "chains", "bead_probability"});
  for (std::size_t k = 0; k < c.distribution.size.size(); ++k)
    csv.row({double(c.distribution.size[k]), double(c.distribution.n_chains[k]),
             c.distribution.bead_probability[k]});
}

void write_vibration_scan(const VibratedBed& v, double frequency, const std::string& path) {
  SeriesCsv csv(path, {"time", "cycle", "floor_height", "floor_velocity", "mean_grain_velocity_z",
                       "contacts", "chains", "largest_chain", "chains_of_2_to_20"});
  for (const VibrationScanRow& r : v.scan)
    csv.row({r.time, r.time * frequency, r.floor_height, r.floor_velocity, r.mean_velocity_z,
             double(r.contacts), double(r.chains), double(r.largest), double(r.small_chains)});
}

// The scan as a picture: the largest chain and the chains of 2..20 (share of the grains) and
// the floor height (share of A) over the cycles, to choose the phase of the take from.
void write_vibration_plot(const VibratedBed& v, double frequency, std::size_t grains,
                          const std::string& path) {
  std::vector<double> cycle, largest, small, floor;
  for (const VibrationScanRow& r : v.scan) {
    cycle.push_back(r.time * frequency);
    largest.push_back(double(r.largest) / double(grains));
    small.push_back(double(r.small_chains) / double(grains));
    floor.push_back(r.floor_height / (2 * v.amplitude));
  }
  analysis::Plot plot("CHAINS OF THE SHAKEN BED", "CYCLES", "SHARE");
  plot.add_line(cycle, largest, "LARGEST CHAIN / GRAINS", 0);
  plot.add_line(cycle, small, "CHAINS OF 2-20 / GRAINS", 1);
  plot.add_line(cycle, floor, "FLOOR HEIGHT / 2A", 2);
  plot.write_png(path);
}

// Front view of the bed, grains of the largest chain red, the others grey-blue.
void write_bed_picture(const DemSystem& dem, const ChainStatistics& c, double width, double height,
                       const std::string& path) {
  const double px = std::min(2400.0 / width, 1200.0 / height);
  Image img(int(std::ceil(width * px)), int(std::ceil(height * px)));
  std::vector<bool> in_largest(dem.particles.n_local(), false);
  // snapshot rows are the DEM's order at writing time (write_snapshot writes the owned grains)
  if (!c.chain_of.empty() && c.chain_of.size() == in_largest.size())
    for (std::size_t i = 0; i < in_largest.size(); ++i) in_largest[i] = c.chain_of[i] == 0;
  for (std::size_t i = 0; i < dem.particles.n_local(); ++i) {
    const Vec3& x = dem.particles.x[i];
    img.draw_sphere(x.x * px, (height - x.z) * px, dem.particles.radius[i] * px,
                    in_largest[i] ? Rgb{200, 60, 50} : Rgb{120, 140, 170});
  }
  img.write_png(path);
}

void write_air_snapshot(const MovingGrainFlow<2>& air, double time, const std::string& path) {
  const auto& cl = air.cloud();
  const auto& fl = air.flow();
  std::vector<Vec3> x(cl.size()), u(cl.size());
  std::vector<double> p(cl.size());
  std::vector<std::int64_t> kind(cl.size());
  for (std::size_t i = 0; i < cl.size(); ++i) {
    x[i] = {cl.x[i][0], 0, cl.x[i][1]};
    u[i] = {fl.u[0][i], 0, fl.u[1][i]};
    p[i] = fl.p[i];
    kind[i] = std::int64_t(cl.kind[i]);
  }
  Hdf5File f(path, Hdf5File::Mode::create);
  f.write_attribute("time", time);
  f.write("/position", x);
  f.write("/velocity", u);
  f.write("/pressure", p);
  f.write("/kind", kind);
}

double dem_time_step(const SceneParameters& p, const Material& m) {
  const double r = 0.5 * (p.bed.diameter - p.bed.spread);
  const double mass = p.bed.density * 4.0 / 3.0 * M_PI * r * r * r;
  const double e_eff = effective_youngs_modulus(m, m);
  // Hertz contact time at 0.5 m/s (15 steps per contact) and 0.2 of the Rayleigh time
  return std::min(0.2 * rayleigh_time(r, m),
                  hertz_contact_time(0.5 * mass, 0.5 * r, e_eff, 0.5) / 15);
}

} // namespace

int run_scene(const CommandLine& cl) {
  dealii::ParameterHandler prm;
  declare_scene_parameters(prm);
  if (cl.print_parameters) {
    print_parameter_documentation(prm, std::cout);
    return exit_done;
  }
  // --restart DIR: the parameters of DIR (unless a case file is given; --set may change e.g. the
  // end time or the budget), its newest checkpoint, and the outputs continued in DIR
  const bool restart = !cl.restart_dir.empty();
  std::string file = cl.case_file;
  if (restart) {
    RunDirectory::check_usable(cl.restart_dir, RunDirectory::Policy::restart);
    if (file.empty()) file = cl.restart_dir + "/parameters.prm";
  }
  parse_parameters(prm, file, cl.overrides);
  const SceneParameters p = read_scene_parameters(prm, file);
  const std::string out =
      restart ? cl.restart_dir : (cl.output_dir.empty() ? "meshfree-scene" : cl.output_dir);
  const auto policy =
      restart ? RunDirectory::Policy::restart
              : (cl.overwrite ? RunDirectory::Policy::overwrite : RunDirectory::Policy::fresh);
  RunDirectory::check_usable(out, policy);
  const std::string checkpoint_file = restart ? latest_checkpoint(out + "/checkpoints") : "";
  if (restart && checkpoint_file.empty())
    throw InputError("command line", "--restart", out,
                     "a mesh-free scene run directory with checkpoints/checkpoint_*.h5");
  RunDirectory dir(out, policy);
  dir.subdirectory("snapshots");
  // a fresh run writes its parameters now; a restart only once its checkpoint has been read and
  // restored (a bad restart keeps the directory as it was)
  if (!restart) write_file_atomically(dir.file("parameters.prm"), parameters_as_prm(prm));
  const Stopwatch wall;
  TimerTable timers;
  const int t_air = timers.add("air (mesh-free VMS)", TimerTable::Kind::effect,
                               air_effect_detail(p.assembly.flow));
  const int t_regen =
      timers.add("node generation", TimerTable::Kind::effect,
                 "nodes, stencils, GMLS operators (first and regenerated), carried fields");
  const int t_loads =
      timers.add("air loads on grains", TimerTable::Kind::effect, "surface traction integrals");
  const int t_dem = timers.add("grains (DEM)", TimerTable::Kind::effect,
                               "Hertz-Mindlin contacts, friction of Eq. (1)");
  const int t_out = timers.add("output and chain analysis", TimerTable::Kind::phase);

  // The DEM and the bed
  DemSettings ds;
  ds.grain_material.youngs_modulus = p.youngs_modulus;
  ds.grain_material.density = p.bed.density;
  ds.wall_material = ds.grain_material;
  ds.dt = dem_time_step(p, ds.grain_material);
  DemSystem dem(ds);
  dem.periodic.periodic[0] = true;
  dem.periodic.lo = {0, -1, -1};
  dem.periodic.hi = {p.bed.width, 1, 1};
  PlaneBed bed;
  VibratedBed shaken;
  // DEM time at the start of the air, height of the air's box, the gauze the bed rests on
  double t0 = 0, height = 0, gauze = p.bed.floor;
  // A checkpoint that does not fit this scene is bad input (exit 2), not a failure
  auto checkpoint_error = [&](const std::exception& e) {
    return InputError(checkpoint_file, "checkpoint", e.what(),
                      "a checkpoint of this scene (same grains, cloud and air parameters)");
  };
  AirCheckpoint air_checkpoint; // a restart's air state, read with the DEM's
  if (restart) {
    try {
      Hdf5File f(checkpoint_file, Hdf5File::Mode::read);
      t0 = f.read_attribute_double("scene_start_time");
      height = f.read_attribute_double("box_height");
      gauze = f.read_attribute_double("gauze_floor");
      AssemblySettings as = p.assembly;
      as.cloud.cloud.box = Point<2>(p.bed.width, height);
      as.floor = gauze;
      add_gauzes(dem, as); // the checkpoint's wall contacts refer to them
      read_checkpoint_state(f, dem);
      air_checkpoint = read_air_checkpoint(f);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw checkpoint_error(e);
    }
    const double omega = 2 * M_PI * p.vibration.frequency;
    shaken.amplitude = p.vibration.gamma * norm(ds.gravity) / (omega * omega);
  } else {
    dem.walls.push_back(Wall::plane("settling floor", {0, 0, p.bed.floor}, {0, 0, 1}));
    const int t_settle = timers.add("settling", TimerTable::Kind::phase, "DEM, air off");
    TimerTable::Scope s(timers, t_settle);
    bed = fill_plane_bed(dem, p.bed, 0.2);
  }
  if (!restart && p.vibration.gamma > 0) {
    const int t_shake = timers.add("shaking", TimerTable::Kind::phase,
                                   "DEM, air off, floor z = A (1 - cos 2 pi f t)");
    TimerTable::Scope s(timers, t_shake);
    shaken = vibrate_bed(dem, 0, p.vibration, norm(ds.gravity));
    write_vibration_scan(shaken, p.vibration.frequency, dir.file("vibration.csv"));
    write_vibration_plot(shaken, p.vibration.frequency, dem.particles.n_local(),
                         dir.file("vibration.png"));
    for (std::size_t i = 0; i < dem.particles.n_local(); ++i)
      bed.top = std::max(bed.top, dem.particles.x[i].z + dem.particles.radius[i]);
    // the shaking stops at the take and the floor stays where it is: the air run's gauze
    gauze = p.bed.floor + shaken.scan.back().floor_height;
  }
  if (!restart) {
    dem.walls.clear();
    height = bed.top + p.headroom * p.bed.diameter;
    t0 = dem.time;
  }
  AssemblySettings as = p.assembly;
  as.cloud.cloud.box = Point<2>(p.bed.width, height);
  as.floor = gauze;
  as.keep_dem_forces = restart;
  // a restart builds the air from the checkpoint only (its cloud and seed, unchecked)
  auto make_assembly = [&]() {
    if (!restart) return AirGrainAssembly(dem, as);
    TimerTable::Scope s(timers, t_out);
    try {
      return AirGrainAssembly(dem, as, air_checkpoint);
    } catch (const std::exception& e) {
      throw checkpoint_error(e);
    }
  };
  AirGrainAssembly assembly = make_assembly();
  if (restart) write_file_atomically(dir.file("parameters.prm"), parameters_as_prm(prm));
  install_interrupt_handlers();
  double weight = 0;
  for (std::size_t i = 0; i < dem.particles.n_local(); ++i) weight += dem.particles.mass[i] * 9.81;

  std::vector<XdmfSnapshot> particle_snaps, air_snaps;
  auto snapshot = [&]() {
    TimerTable::Scope s(timers, t_out);
    char name[64];
    std::snprintf(name, sizeof name, "snapshots/particles_%06zu.h5", particle_snaps.size());
    {
      Hdf5File f(dir.file(name) + ".tmp", Hdf5File::Mode::create);
      ::airgrain::write_snapshot(f, dem);
    }
    commit_file_atomically(dir.file(name) + ".tmp", dir.file(name));
    particle_snaps.push_back({dem.time - t0, name, dem.particles.n_local()});
    char aname[64];
    std::snprintf(aname, sizeof aname, "snapshots/air_%06zu.h5", air_snaps.size());
    write_air_snapshot(assembly.air(), dem.time - t0, dir.file(aname) + ".tmp");
    commit_file_atomically(dir.file(aname) + ".tmp", dir.file(aname));
    air_snaps.push_back({dem.time - t0, aname, assembly.air().cloud().size()});
    write_file_atomically(
        dir.file("particles.xdmf"),
        particle_xdmf(particle_snaps,
                      {{"id", 1, "Int"}, {"radius", 1}, {"velocity", 3}, {"force", 3}}));
    write_file_atomically(
        dir.file("air.xdmf"),
        particle_xdmf(air_snaps, {{"velocity", 3}, {"pressure", 1}, {"kind", 1, "Int"}}));
    return dir.file(name);
  };
  // chains of the snapshot just written: chains_<tag>.csv and bed_<tag>.png
  auto analyse = [&](const std::string& snapshot_file, const std::string& tag) {
    TimerTable::Scope s(timers, t_out);
    ChainStatistics c = chain_statistics(snapshot_file, p);
    write_distribution(c, dir.file("chains_" + tag + ".csv"));
    write_bed_picture(dem, c, p.bed.width, height, dir.file("bed_" + tag + ".png"));
    return c;
  };
  ChainStatistics start;
  if (restart) {
    // the snapshots up to the checkpoint stay (later ones go); the start's chains are those of
    // the first snapshot, whose files (chains_start.csv, bed_start.png) the first run wrote
    TimerTable::Scope s(timers, t_out);
    for (const auto& [t, name] : snapshots_up_to(dir.file("snapshots"), "particles_", dem.time))
      particle_snaps.push_back({t - t0, "snapshots/" + name, dem.particles.n_local()});
    for (const auto& [t, name] : snapshots_up_to(dir.file("snapshots"), "air_", dem.time - t0)) {
      Hdf5File f(dir.file("snapshots/" + name), Hdf5File::Mode::read);
      air_snaps.push_back({t, "snapshots/" + name, f.read_doubles("/pressure").size()});
    }
    if (particle_snaps.empty())
      throw InputError(out, "snapshots/particles_000000.h5", "(missing)",
                       "the first snapshot of the run being restarted");
    start = chain_statistics(dir.file(particle_snaps.front().h5_file), p);
  } else {
    start = analyse(snapshot(), "start");
  }
  // checkpoints/checkpoint_<air step>.h5: the DEM's state, the air's and the scene's; the newest
  // two are kept
  std::int64_t checkpointed_at = restart ? assembly.air_steps() : -1;
  auto write_checkpoint = [&]() {
    if (assembly.air_steps() == checkpointed_at) return; // this state is on disk already
    checkpointed_at = assembly.air_steps();
    TimerTable::Scope s(timers, t_out);
    const std::string cdir = dir.subdirectory("checkpoints");
    char name[64];
    std::snprintf(name, sizeof name, "/checkpoint_%09lld.h5", (long long)assembly.air_steps());
    const std::string path = cdir + name;
    {
      Hdf5File f(path + ".tmp", Hdf5File::Mode::create);
      write_checkpoint_state(f, dem);
      f.write_attribute("scene_start_time", t0);
      f.write_attribute("box_height", height);
      f.write_attribute("gauze_floor", gauze);
      write_air_checkpoint(assembly.checkpoint(), f);
      f.flush();
    }
    commit_file_atomically(path + ".tmp", path);
    keep_latest_checkpoints(cdir, 2);
    // the same neighbour list in a continued and a restarted run (bit-identical restart)
    dem.rebuild_neighbors();
  };
  if (!cl.quiet && restart)
    std::printf("airgrain-meshfree scene: %zu grains, restarted from %s at %.4g s (air step "
                "%lld), %zu air nodes, dt %.3g s (DEM), %.3g s (air)\n",
                dem.particles.n_local(), checkpoint_file.c_str(), dem.time - t0,
                (long long)assembly.air_steps(), assembly.air().cloud().size(), ds.dt,
                assembly.air_dt());
  else if (!cl.quiet)
    std::printf("airgrain-meshfree scene: %zu grains (width %.4g m, bed top %.4g m, settled in "
                "%.3g s), %zu air nodes, dt %.3g s (DEM), %.3g s (air); largest chain %zu\n",
                dem.particles.n_local(), p.bed.width, bed.top, bed.settle_time,
                assembly.air().cloud().size(), ds.dt, assembly.air_dt(), start.largest);

  SeriesCsv series(dir.file("series.csv"),
                   {"time", "air_dt", "dem_steps", "picard", "regenerated", "courant",
                    "grain_shift", "air_force_over_weight", "bed_top", "air_nodes"},
                   restart, dem.time - t0);
  const long long max_steps = p.max_air_steps > 0 ? p.max_air_steps : (1LL << 60);
  const long long steps_estimate =
      std::max<long long>(1, std::llround(p.end_time / assembly.air_dt()));
  ProgressDisplay progress(!cl.quiet && ProgressDisplay::stderr_is_terminal(),
                           std::min(max_steps, steps_estimate));
  std::string stop = "end time reached";
  // air steps taken below the tau floor's stable range (BDF2 unstable there, vms_flow.h)
  long long below_floor_steps = 0;
  // a line on stderr for every generation whose cloud check rejected clouds (the first, then the
  // regenerations): the seed used and where each growing try's mode lived
  int rejected_seen = 0, unresolved_seen = 0;
  auto report_rejections = [&](const std::string& when) {
    const CloudCheckCounts& cc = assembly.air().cloud_checks();
    if (cc.rejected == rejected_seen) return;
    progress.finish();
    std::cerr << "airgrain-meshfree: " << when << " " << cc.rejected - rejected_seen
              << " cloud(s) had a growing mode; using lattice seed " << assembly.air().cloud_seed()
              << (cc.unresolved > unresolved_seen ? " (every try grew: the least growing)" : "");
    for (std::size_t k = 0; k < cc.last_growths.size(); ++k)
      if (cc.last_growths[k] > p.assembly.cloud.check_max_growth)
        std::cerr << (k == 0 ? "; growth x" : ", x") << cc.last_growths[k] << " at ("
                  << cc.last_mode_at[k][0] << ", " << cc.last_mode_at[k][1] << ") m";
    std::cerr << "\n";
    rejected_seen = cc.rejected;
    unresolved_seen = cc.unresolved;
  };
  report_rejections("first cloud:");
  double below_floor_first = -1;
  const double floor_min_dt =
      bdf2_min_step_over_tau_floor * p.assembly.flow.tau_dt_floor; // 0: no floor
  // this run's piece (a restart continues from its checkpoint): the rates below are its own
  const long long steps_at_loop = assembly.air_steps();
  const double time_at_loop = dem.time;
  const Stopwatch loop;
  while (dem.time - t0 < p.end_time * (1 - 1e-12)) {
    if (assembly.air_steps() >= max_steps) {
      stop = "air-step budget reached";
      break;
    }
    if (p.wall_budget > 0 && loop.seconds() > p.wall_budget) {
      stop = "wall-time budget reached";
      break;
    }
    if (pending_interrupt()) {
      stop = "interrupted";
      break;
    }
    AirStepReport r;
    try {
      r = assembly.step();
    } catch (const std::runtime_error& e) {
      progress.finish();
      std::cerr << "airgrain-meshfree: numerical instability: " << e.what() << "\n";
      stop = std::string("numerical instability: ") + e.what();
      break;
    }
    report_rejections("at t = " + std::to_string(dem.time - t0) + " s (air step " +
                      std::to_string(assembly.air_steps()) + ")");
    if (r.below_tau_floor_range && below_floor_steps++ == 0) {
      below_floor_first = dem.time - t0;
      progress.finish();
      std::cerr << "airgrain-meshfree: warning: at t = " << below_floor_first << " s the air step "
                << r.dt_air << " s is below " << floor_min_dt
                << " s = " << bdf2_min_step_over_tau_floor
                << " x Air/tau time step floor, where BDF2 with the tau floor is unstable "
                   "(docs/meshfree.md §7b); run.json counts these steps\n";
    }
    double top = 0;
    for (std::size_t i = 0; i < dem.particles.n_local(); ++i)
      top = std::max(top, dem.particles.x[i].z + dem.particles.radius[i]);
    series.row({dem.time - t0, r.dt_air, double(r.dem_steps), double(r.picard),
                r.regenerated ? 1.0 : 0.0, r.courant, r.grain_shift,
                assembly.total_air_force_z() / weight, top, double(assembly.air().cloud().size())});
    if (assembly.air_steps() % p.snapshot_interval == 0) snapshot();
    if (p.checkpoint_interval > 0 && assembly.air_steps() % p.checkpoint_interval == 0)
      write_checkpoint();
    progress.update(assembly.air_steps(), dem.time - t0, dem.particles.n_local());
  }
  const bool unstable = stop.rfind("numerical instability", 0) == 0;
  // never checkpoint a bad state: after an instability the last periodic checkpoint stays
  if (!unstable && p.checkpoint_interval > 0) write_checkpoint();
  progress.finish();
  timers.add_time(t_air, assembly.air().flow_seconds());
  timers.add_time(t_regen, assembly.air().regeneration_seconds());
  timers.add_time(t_loads, assembly.loads_seconds());
  timers.add_time(t_dem, assembly.dem_seconds());
  // the end's chains: of the snapshot of this state if the interval just wrote one (so that a
  // restarted run writes the same snapshots as an uninterrupted one), else of a new one
  const bool have_end = !particle_snaps.empty() && particle_snaps.back().time >= dem.time - t0;
  const ChainStatistics end =
      analyse(have_end ? dir.file(particle_snaps.back().h5_file) : snapshot(), "end");
  {
    TimerTable::Scope s(timers, t_out);
    analysis::Plot pdf("CHAIN SIZE DISTRIBUTION (START, END)", "CHAIN SIZE I (GRAINS)",
                       "P(I): GRAIN IN A CHAIN OF I");
    pdf.log_x().log_y();
    for (int k = 0; k < 2; ++k) {
      const ChainStatistics& c = k == 0 ? start : end;
      std::vector<double> x, y;
      for (std::size_t m = 0; m < c.distribution.size.size(); ++m) {
        x.push_back(double(c.distribution.size[m]));
        y.push_back(c.distribution.bead_probability[m]);
      }
      pdf.add_points(x, y, k == 0 ? "T = 0" : "END", k);
    }
    pdf.write_png(dir.file("chain_size_pdf.png"));
    if (end.boxes_ok || start.boxes_ok) {
      analysis::Plot boxes("BOX COUNTING OF THE LARGEST CHAIN", "BOX SIZE R (M)", "N(R)");
      boxes.log_x().log_y();
      for (int k = 0; k < 2; ++k) {
        const ChainStatistics& c = k == 0 ? start : end;
        if (c.boxes_ok)
          boxes.add_points(c.boxes.sizes, c.boxes.counts, k == 0 ? "T = 0" : "END", k);
      }
      boxes.write_png(dir.file("largest_chain_boxes.png"));
    }
  }
  // wall per air step and the wall still needed to the end time, at this piece's rate
  const double stage_seconds = loop.seconds(), simulated = dem.time - t0;
  const long long piece_steps = assembly.air_steps() - steps_at_loop;
  const double piece_time = dem.time - time_at_loop;
  const double per_air_step = piece_steps > 0 ? stage_seconds / double(piece_steps) : 0;
  const double to_end =
      piece_time > 0 ? stage_seconds * std::max(0.0, p.end_time - simulated) / piece_time : 0;

  JsonWriter j;
  j.begin_object();
  j.value("program", "airgrain-meshfree (scene)");
  j.value("host", host_name());
  j.value("stop", stop);
  if (restart) j.value("restarted_from", checkpoint_file);
  j.value("grains", (long long)dem.particles.n_local());
  j.value("air_nodes", (long long)assembly.air().cloud().size());
  j.value("width_m", p.bed.width);
  j.value("height_m", height);
  j.value("pressure_difference_Pa", p.assembly.pressure_difference);
  if (p.vibration.gamma > 0) {
    j.begin_object("vibration");
    j.value("Gamma", p.vibration.gamma);
    j.value("frequency_Hz", p.vibration.frequency);
    j.value("cycles", p.vibration.cycles);
    j.value("amplitude_m", shaken.amplitude);
    j.end_object();
  }
  j.value("dem_dt_s", ds.dt);
  j.value("air_steps", (long long)assembly.air_steps());
  j.value("air_steps_this_run", piece_steps); // after a restart: this piece's, the rates' basis
  j.value("regenerations", (long long)assembly.air().regenerations());
  {
    // the cloud checks of this run's generations (moving_grains.h; a restart counts its own)
    const CloudCheckCounts& cc = assembly.air().cloud_checks();
    j.begin_object("cloud_checks");
    j.value("tries_allowed", (long long)p.assembly.cloud.check_tries);
    j.value("clouds_checked", (long long)cc.checked);
    j.value("clouds_rejected", (long long)cc.rejected);
    j.value("generations_unresolved", (long long)cc.unresolved);
    j.value("largest_accepted_growth", cc.largest_accepted_growth);
    j.value("current_cloud_seed", (long long)assembly.air().cloud_seed());
    j.end_object();
  }
  j.value("simulated_time_s", simulated);
  j.value("end_time_s", p.end_time);
  j.value("wall_seconds_per_air_step", per_air_step);
  if (floor_min_dt > 0) {
    // BDF2 with the tau floor is unstable for air steps below floor_min_dt (vms_flow.h)
    j.begin_object("tau_floor_stable_range");
    j.value("min_air_dt_s", floor_min_dt);
    j.value("air_steps_below", below_floor_steps);
    if (below_floor_steps > 0) j.value("first_time_below_s", below_floor_first);
    j.end_object();
  }
  j.value("estimated_wall_seconds_to_end_time", to_end);
  for (int k = 0; k < 2; ++k) {
    const ChainStatistics& c = k == 0 ? start : end;
    j.begin_object(k == 0 ? "chains_start" : "chains_end");
    j.value("time_s", c.time);
    j.value("chains", (long long)c.chains);
    j.value("largest_chain", (long long)c.largest);
    if (c.schulz_ok) {
      j.value("schulz_z", c.schulz.z);
      j.value("schulz_z_error", c.schulz.z_error);
      j.value("schulz_mean_size", c.schulz.mean_size);
      j.value("schulz_chains_fitted", (long long)c.schulz.n);
    }
    if (c.boxes_ok) {
      j.value("largest_chain_box_dimension", c.boxes.dimension);
      j.value("largest_chain_box_dimension_error", c.boxes.dimension_error);
    }
    j.end_object();
  }
  write_time_shares(j, timers, wall.seconds());
  j.end_object();
  write_file_atomically(dir.file("run.json"), j.str() + "\n");
  if (!cl.quiet) {
    std::printf("%s after %lld air steps (%.3g s simulated of %.3g s; %.3g s wall per air step, "
                "about %.3g s more wall to reach the end time)\n",
                stop.c_str(), (long long)assembly.air_steps(), simulated, p.end_time, per_air_step,
                to_end);
    for (int k = 0; k < 2; ++k) {
      const ChainStatistics& c = k == 0 ? start : end;
      std::printf("%s: %zu chains, largest %zu", k == 0 ? "start" : "end", c.chains, c.largest);
      if (c.schulz_ok)
        std::printf(", Schulz z = %.3g +- %.2g (chains of 2..%zu)", c.schulz.z, c.schulz.z_error,
                    p.schulz_max_size);
      if (c.boxes_ok)
        std::printf(", box-counting D = %.3f +- %.3f", c.boxes.dimension, c.boxes.dimension_error);
      std::printf("\n");
    }
    std::cout << timers.report(wall.seconds());
  }
  if (!unstable && stop != "end time reached" && p.checkpoint_interval > 0 && !cl.quiet)
    std::printf("checkpoint written; continue with --restart %s\n", out.c_str());
  if (stop == "interrupted") return exit_code_for_signal(pending_interrupt());
  return unstable ? exit_numerical_instability : exit_done;
}

} // namespace airgrain::meshfree
