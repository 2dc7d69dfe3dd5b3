#include "tests/granular/liggghts_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

namespace airgrain::testing {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const std::string& what) {
  throw std::invalid_argument("LIGGGHTS cross-run: " + what);
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

bool same_material(const Material& a, const Material& b) {
  return a.youngs_modulus == b.youngs_modulus && a.poisson_ratio == b.poisson_ratio;
}

// The density of the grains (LIGGGHTS recomputes m = 4/3 pi r^3 rho from it); all must share it.
// The material's density when the masses agree with it (the usual case: no round-off from
// recovering it), else the one the masses give.
double grain_density(const Particles& p, double material_density) {
  bool material = true;
  for (std::size_t i = 0; i < p.n_local() && material; ++i) {
    const double r = p.radius[i];
    material =
        std::abs(material_density * 4.0 / 3.0 * M_PI * r * r * r - p.mass[i]) <= 1e-14 * p.mass[i];
  }
  if (material) return material_density;
  double rho = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const double r = p.radius[i];
    const double d = p.mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
    if (i == 0)
      rho = d;
    else if (std::abs(d - rho) > 1e-12 * rho)
      refuse("grains of different densities (" + num(rho) + ", " + num(d) +
             " kg/m^3): one atom type per density is not implemented");
  }
  return rho;
}

// "zplane 0.0", "zcylinder R cx cy" for the walls LIGGGHTS's primitive walls express.
std::string primitive_of(const Wall& w) {
  if (w.motion.kind() != TimeFunction::Kind::none)
    refuse("wall '" + w.name + "' moves (" + w.motion.describe() +
           "): primitive walls of fix wall/gran are fixed");
  if (w.shape == WallShape::plane) {
    const Vec3& n = w.normal;
    static const char* names[3] = {"xplane", "yplane", "zplane"};
    for (int d = 0; d < 3; ++d) {
      const double c = n[d];
      const double o1 = n[(d + 1) % 3], o2 = n[(d + 2) % 3];
      if (std::abs(std::abs(c) - 1.0) < 1e-15 && o1 == 0 && o2 == 0)
        return std::string(names[d]) + " " + num(w.point[d]);
    }
    refuse("wall '" + w.name + "' is a plane not normal to x, y or z");
  }
  if (w.z_min > -1e299 || w.z_max < 1e299)
    refuse("wall '" + w.name + "' is a cylinder of finite height: primitive zcylinder is infinite");
  return "zcylinder " + num(w.radius) + " " + num(w.point.x) + " " + num(w.point.y);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tail(const std::string& s, std::size_t n) {
  return s.size() <= n ? s : "..." + s.substr(s.size() - n);
}

} // namespace

std::string find_liggghts(const std::string& executable) {
  auto runnable = [](const std::string& p) { return !p.empty() && ::access(p.c_str(), X_OK) == 0; };
  std::string name = executable;
  if (name.empty()) {
    const char* env = std::getenv("AIRGRAIN_LIGGGHTS");
    name = env && *env ? env : "liggghts";
  }
  if (name.find('/') != std::string::npos) return runnable(name) ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string cand = (dir.empty() ? "." : dir) + "/" + name;
    if (runnable(cand)) return cand;
  }
  return "";
}

std::string liggghts_script(const DemSystem& sys, std::int64_t steps, const std::string& data_file,
                            const std::string& dump_file, const LiggghtsOptions& opt) {
  const DemSettings& s = sys.settings;
  // What LIGGGHTS `pair_style gran model hertz tangential history` + `fix nve/sphere` do, and only
  // that (see docs/liggghts_crosscheck.md for the line-by-line mapping).
  if (s.normal_model != NormalModel::hertz) refuse("normal model is not Hertz");
  if (s.friction_model != FrictionModel::coulomb)
    refuse(
        "friction law is not constant (Coulomb): LIGGGHTS's tangential history caps at mu |F_n|");
  if (s.restitution_mapping != RestitutionMapping::liggghts && s.grain_material.restitution < 1.0)
    refuse("restitution_mapping is 'exact': LIGGGHTS uses beta = ln e / sqrt(ln^2 e + pi^2) "
           "(set RestitutionMapping::liggghts)");
  if (s.tangential_cap != TangentialCap::liggghts)
    refuse(
        "tangential_cap is 'total' (spring + dashpot capped): LIGGGHTS 3.8 caps the spring alone "
        "(set TangentialCap::liggghts)");
  if (s.rolling_resistance) refuse("rolling resistance is on");
  if (!s.grain_contacts) refuse("grain contacts are off");
  if (s.frame_motion.kind() != TimeFunction::Kind::none)
    refuse("the cell frame vibrates (g_eff(t)): fix gravity is constant here");
  const Particles& p = sys.particles;
  if (p.n_local() == 0) refuse("no grains");
  for (std::size_t i = 0; i < p.n_local(); ++i)
    if (p.inv_inertia[i] == 0) refuse("grain " + std::to_string(p.id[i]) + " has locked rotation");
  if (sys.periodic.rotational) refuse("rotational (sector) periodicity");

  const bool two_types = !sys.walls.empty() && !same_material(s.grain_material, s.wall_material);
  const Material& g = s.grain_material;
  const Material& w = two_types ? s.wall_material : s.grain_material;
  const double e = std::min(g.restitution, 1.0); // airgrain: one beta from the grains' e
  const double mu = s.coulomb.mu;
  const std::string on_off_limit = s.limit_normal_force ? "on" : "off";
  const std::string on_off_damp = s.tangential_damping ? "on" : "off";
  double skin = opt.skin;
  if (!(skin > 0))
    skin = sys.neighbors.skin > 0 ? sys.neighbors.skin
           : s.skin > 0           ? s.skin
                                  : 0.3 * 2 * sys.min_radius();
  const std::int64_t every = opt.dump_every > 0 ? opt.dump_every : std::max<std::int64_t>(steps, 1);
  const bool hard = std::max(g.youngs_modulus, w.youngs_modulus) > 1e9;

  std::ostringstream o;
  o << "# airgrain -> LIGGGHTS 3.8 cross-run (tests/granular/liggghts_runner.cc)\n"
    << "units si\n"
    << "atom_style granular\n"
    << "atom_modify map array\n"
    << "boundary " << (sys.periodic.periodic[0] ? "p" : "m") << " "
    << (sys.periodic.periodic[1] ? "p" : "m") << " " << (sys.periodic.periodic[2] ? "p" : "m")
    << "\n"
    << "newton off\n"
    << "communicate single vel yes\n"
    << (hard ? "hard_particles yes\n" : "") << "read_data " << data_file << "\n"
    << "neighbor " << num(skin) << " bin\n"
    << "neigh_modify delay 0 every 1 check yes\n";
  if (two_types) {
    o << "fix m1 all property/global youngsModulus peratomtype " << num(g.youngs_modulus) << " "
      << num(w.youngs_modulus) << "\n"
      << "fix m2 all property/global poissonsRatio peratomtype " << num(g.poisson_ratio) << " "
      << num(w.poisson_ratio) << "\n"
      << "fix m3 all property/global coefficientRestitution peratomtypepair 2 " << num(e) << " "
      << num(e) << " " << num(e) << " " << num(e) << "\n"
      << "fix m4 all property/global coefficientFriction peratomtypepair 2 " << num(mu) << " "
      << num(mu) << " " << num(mu) << " " << num(mu) << "\n";
  } else {
    o << "fix m1 all property/global youngsModulus peratomtype " << num(g.youngs_modulus) << "\n"
      << "fix m2 all property/global poissonsRatio peratomtype " << num(g.poisson_ratio) << "\n"
      << "fix m3 all property/global coefficientRestitution peratomtypepair 1 " << num(e) << "\n"
      << "fix m4 all property/global coefficientFriction peratomtypepair 1 " << num(mu) << "\n";
  }
  o << "pair_style gran model hertz tangential history limitForce " << on_off_limit
    << " tangential_damping " << on_off_damp << "\n"
    << "pair_coeff * *\n"
    << "timestep " << num(s.dt) << "\n";
  // Fix order = force summation order: airgrain adds pairs, walls, then gravity.
  for (std::size_t k = 0; k < sys.walls.size(); ++k)
    o << "fix wall" << k << " all wall/gran model hertz tangential history primitive type "
      << (two_types ? 2 : 1) << " " << primitive_of(sys.walls[k]) << " limitForce " << on_off_limit
      << " tangential_damping " << on_off_damp << "\n";
  if (s.gravity_on && norm(s.gravity) > 0) {
    const double gm = norm(s.gravity);
    o << "fix gravi all gravity " << num(gm) << " vector " << num(s.gravity.x / gm) << " "
      << num(s.gravity.y / gm) << " " << num(s.gravity.z / gm) << "\n";
  }
  o << "fix integr all nve/sphere\n"
    << "thermo_style custom step atoms ke\n"
    << "thermo " << std::max<std::int64_t>(steps, 1) << "\n"
    << "dump d1 all custom " << every << " " << dump_file
    << " id type x y z vx vy vz omegax omegay omegaz radius\n"
    << "dump_modify d1 sort id format \"%d %d";
  for (int k = 0; k < 10; ++k) o << " %.17g";
  o << "\"\n";
  if (!opt.extra_commands.empty()) o << opt.extra_commands << "\n";
  o << "run " << steps << "\n";
  return o.str();
}

LiggghtsResult run_liggghts(const DemSystem& sys, std::int64_t steps, const LiggghtsOptions& opt) {
  const std::string exe = find_liggghts(opt.executable);
  if (exe.empty()) throw std::runtime_error("liggghts not found (PATH or $AIRGRAIN_LIGGGHTS)");
  const Particles& p = sys.particles;
  const std::string script = liggghts_script(sys, steps, "packing.data", "dump.liggghts", opt);

  // Box: periodic directions exactly airgrain's; the others the grains' extent, padded (a minimum
  // for LIGGGHTS's shrink-wrapping), and reaching every plane wall so that it lies inside.
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p.x[i][d] - p.radius[i]);
      hi[d] = std::max(hi[d], p.x[i][d] + p.radius[i]);
    }
  const double pad = opt.box_padding_diameters * 2 * sys.max_radius();
  for (int d = 0; d < 3; ++d) {
    if (sys.periodic.periodic[d]) {
      lo[d] = sys.periodic.lo[d];
      hi[d] = sys.periodic.hi[d];
      continue;
    }
    for (const Wall& w : sys.walls)
      if (w.shape == WallShape::plane && std::abs(w.normal[d]) == 1.0) {
        lo[d] = std::min(lo[d], w.point[d]);
        hi[d] = std::max(hi[d], w.point[d]);
      }
    lo[d] -= pad;
    hi[d] += pad;
  }

  const char* tmpenv = std::getenv("TMPDIR");
  std::string parent = !opt.temp_parent.empty() ? opt.temp_parent
                       : tmpenv && *tmpenv      ? std::string(tmpenv)
                                                : std::string("/tmp");
  std::string templ = parent + "/airgrain-liggghts-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw std::runtime_error("cannot create a directory in " + parent);
  LiggghtsResult r;
  r.dir = buf.data();
  r.script = script;
  const fs::path dir(r.dir);
  struct Cleanup {
    const fs::path& d;
    bool keep;
    ~Cleanup() {
      std::error_code ec;
      if (!keep) fs::remove_all(d, ec);
    }
  } cleanup{dir, opt.keep_directory};

  const fs::path data = dir / "packing.data";
  write_lammps_data(data.string(), p, lo, hi,
                    grain_density(p, sys.settings.grain_material.density));
  if (script.find("peratomtypepair 2") != std::string::npos) {
    // The walls are atom type 2 (their own material): the box must declare two types.
    std::string text = read_text(data);
    const std::string one = "\n1 atom types\n";
    const std::size_t at = text.find(one);
    if (at == std::string::npos)
      throw std::runtime_error("unexpected data file layout in " + r.dir);
    text.replace(at, one.size(), "\n2 atom types\n");
    std::ofstream(data) << text;
  }
  {
    std::ofstream f(dir / "in.liggghts");
    f << script;
  }
  // One process, no MPI launcher: the Debian binary runs serially when started directly.
  const std::string cmd = "cd '" + r.dir + "' && '" + exe +
                          "' -in in.liggghts -log log.liggghts -echo none -screen none "
                          "> screen.txt 2>&1";
  const int status = std::system(cmd.c_str());
  r.exit_code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.log = read_text(dir / "log.liggghts");
  if (r.exit_code != 0 || r.log.find("ERROR") != std::string::npos) {
    const std::string screen = read_text(dir / "screen.txt");
    throw std::runtime_error("liggghts failed (exit " + std::to_string(r.exit_code) + ") in " +
                             r.dir + ":\n" + tail(r.log + screen, 3000));
  }
  std::smatch m;
  static const std::regex loop(R"(Loop time of ([0-9.eE+-]+) on)");
  if (std::regex_search(r.log, m, loop)) r.loop_seconds = std::stod(m[1]);

  // Split the dump into frames (read_dump reads one frame of a file).
  const std::string dump = read_text(dir / "dump.liggghts");
  std::size_t pos = 0;
  int k = 0;
  while ((pos = dump.find("ITEM: TIMESTEP", pos)) != std::string::npos) {
    const std::size_t next = dump.find("ITEM: TIMESTEP", pos + 1);
    const fs::path fp = dir / ("frame" + std::to_string(k++) + ".txt");
    {
      std::ofstream f(fp);
      f << dump.substr(pos, next == std::string::npos ? std::string::npos : next - pos);
    }
    DumpFrame fr = read_dump(fp.string());
    std::sort(fr.grains.begin(), fr.grains.end(),
              [](const DumpGrain& a, const DumpGrain& b) { return a.id < b.id; });
    r.frames.push_back(std::move(fr));
    pos = next == std::string::npos ? dump.size() : next;
  }
  if (r.frames.empty()) throw std::runtime_error("liggghts wrote no dump in " + r.dir);
  return r;
}

} // namespace airgrain::testing
