#include "analysis/analyze_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "analysis/box_counting.h"
#include "analysis/bursts.h"
#include "analysis/chains.h"
#include "analysis/green_kubo.h"
#include "analysis/histogram.h"
#include "analysis/image_analysis.h"
#include "analysis/plot.h"
#include "analysis/power_law.h"
#include "analysis/run_input.h"
#include "analysis/schulz_fit.h"
#include "analysis/snapshot.h"
#include "analysis/stress_tensor.h"
#include "analysis/velocity_distribution.h"
#include "analysis/wavelet.h"
#include "core/exit_codes.h"
#include "core/input_error.h"

namespace fs = std::filesystem;

namespace airgrain::analysis {

namespace {

const char* const command_line = "command line";

// ---- options ------------------------------------------------------------------------------------

class Args {
public:
  Args(const std::string& sub, const std::vector<std::string>& words,
       const std::vector<std::string>& valued, const std::vector<std::string>& flags)
      : sub_(sub) {
    std::set<std::string> v(valued.begin(), valued.end()), f(flags.begin(), flags.end());
    v.insert("output");
    std::string allowed;
    for (const auto& o : v) allowed += (allowed.empty() ? "--" : ", --") + o + " VALUE";
    for (const auto& o : f) allowed += ", --" + o;
    for (std::size_t i = 0; i < words.size(); ++i) {
      const std::string& w = words[i];
      if (w.rfind("--", 0) != 0) {
        if (!input.empty())
          throw InputError(command_line, sub + " input", w, "one input path (" + input + ")");
        input = w;
        continue;
      }
      std::string name = w.substr(2), value;
      const std::size_t eq = name.find('=');
      const bool inline_value = eq != std::string::npos;
      if (inline_value) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (f.count(name)) {
        if (inline_value) throw InputError(command_line, "--" + name, value, "no value (a flag)");
        flags_.insert(name);
      } else if (v.count(name)) {
        if (!inline_value) {
          if (i + 1 >= words.size())
            throw InputError(command_line, "--" + name, "(missing)", "a value after --" + name);
          value = words[++i];
        }
        values_[name] = value;
      } else {
        throw InputError(command_line, sub + " option", w, allowed);
      }
    }
    if (input.empty())
      throw InputError(command_line, sub + " input", "(missing)", "a path after '" + sub + "'");
  }

  std::string input;
  bool has(const std::string& n) const { return values_.count(n) > 0; }
  bool flag(const std::string& n) const { return flags_.count(n) > 0; }
  std::string text(const std::string& n, const std::string& def) const {
    const auto it = values_.find(n);
    return it == values_.end() ? def : it->second;
  }
  double number(const std::string& n, double def, double lo, double hi) const {
    const auto it = values_.find(n);
    if (it == values_.end()) return def;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (it->second.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
      throw InputError(command_line, "--" + n, it->second,
                       "a number in [" + format_number(lo) + ", " + format_number(hi) + "]");
    return v;
  }
  int integer(const std::string& n, int def, int lo, int hi) const {
    const auto it = values_.find(n);
    if (it == values_.end()) return def;
    char* end = nullptr;
    const long v = std::strtol(it->second.c_str(), &end, 10);
    if (it->second.empty() || *end != '\0' || v < lo || v > hi)
      throw InputError(command_line, "--" + n, it->second,
                       "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return int(v);
  }
  std::string choice(const std::string& n, const std::string& def,
                     const std::vector<std::string>& allowed) const {
    const std::string v = text(n, def);
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      std::string a;
      for (const auto& s : allowed) a += (a.empty() ? "" : ", ") + s;
      throw InputError(command_line, "--" + n, v, a);
    }
    return v;
  }
  // k comma-separated numbers.
  std::vector<double> numbers(const std::string& n, std::size_t k) const {
    const std::string s = text(n, "");
    std::vector<double> out;
    std::stringstream ss(s);
    std::string c;
    while (std::getline(ss, c, ',')) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (c.empty() || *end != '\0' || !std::isfinite(v)) {
        out.clear();
        break;
      }
      out.push_back(v);
    }
    if (out.size() != k)
      throw InputError(command_line, "--" + n, s, std::to_string(k) + " comma-separated numbers");
    return out;
  }

private:
  std::string sub_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

// ---- output -------------------------------------------------------------------------------------

struct Section {
  std::string title;
  std::vector<std::string> figures; // file names in the output folder
  std::vector<std::string> lines;   // "key: value" facts
  std::string skipped;              // why the analysis does not apply, when it does not
};

class Output {
public:
  explicit Output(std::string dir) : dir_(std::move(dir)) {}
  // Validation before anything is written: the path must be a folder or not exist.
  void check() const {
    std::error_code ec;
    if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
      throw InputError(command_line, "--output", dir_, "a folder (this path is a file)");
  }
  void create() const {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw std::runtime_error("cannot create output folder '" + dir_ + "': " + ec.message());
  }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  const std::string& dir() const { return dir_; }

private:
  std::string dir_;
};

class Csv {
public:
  Csv(const std::string& path, const std::vector<std::string>& header) : out_(path) {
    if (!out_) throw std::runtime_error("cannot write '" + path + "'");
    for (std::size_t i = 0; i < header.size(); ++i) out_ << (i ? "," : "") << header[i];
    out_ << "\n";
  }
  void row(const std::vector<double>& v) {
    char buf[40];
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.10g", v[i]);
      out_ << (i ? "," : "") << buf;
    }
    out_ << "\n";
  }
  void text_row(const std::vector<std::string>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) out_ << (i ? "," : "") << v[i];
    out_ << "\n";
  }

private:
  std::ofstream out_;
};

std::string fmt(double v, const char* f = "%.4g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string pm(double v, double e) {
  return fmt(v) + " ± " + fmt(e, "%.2g");
}

void write_summary(const Output& out, const std::string& name, const Section& s) {
  std::ofstream f(out.file(name));
  f << s.title << "\n";
  if (!s.skipped.empty()) f << "skipped: " << s.skipped << "\n";
  for (const auto& l : s.lines) f << l << "\n";
  for (const auto& fig : s.figures) f << "figure: " << fig << "\n";
}

void print_section(const Section& s) {
  std::cout << "== " << s.title << "\n";
  if (!s.skipped.empty()) std::cout << "   skipped: " << s.skipped << "\n";
  for (const auto& l : s.lines) std::cout << "   " << l << "\n";
}

// ---- inputs -------------------------------------------------------------------------------------

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string default_output(const std::string& input) {
  if (is_directory(input)) return input + "/analysis";
  const fs::path p(input);
  return (p.parent_path() / (p.stem().string() + "_analysis")).string();
}

// Snapshot files named by INPUT (a run directory or one .h5 file) and --snapshot.
std::vector<std::string> snapshot_files(const std::string& input, const std::string& which) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!fs::exists(input, ec))
    throw InputError(input, "", "missing", "a run directory or a snapshot file (.h5)");
  if (is_directory(input)) {
    const RunInput run = open_run_directory(input);
    if (run.snapshots.empty())
      throw InputError(input, "snapshots/", "no particles_NNNNNN.h5 files",
                       "a run directory with particle snapshots");
    files = run.snapshots;
  } else if (ends_with(input, ".h5")) {
    files = {input};
  } else {
    throw InputError(command_line, "input", input, "a run directory or a snapshot file (.h5)");
  }
  if (which == "all") return files;
  if (which == "last") return {files.back()};
  char* end = nullptr;
  const long k = std::strtol(which.c_str(), &end, 10);
  if (which.empty() || *end != '\0' || k < 0 || std::size_t(k) >= files.size())
    throw InputError(command_line, "--snapshot", which,
                     "last, all, or an index 0.." + std::to_string(files.size() - 1));
  return {files[std::size_t(k)]};
}

std::vector<Snapshot> read_snapshots(const std::vector<std::string>& files, bool contacts) {
  std::vector<Snapshot> s;
  for (const auto& f : files) s.push_back(read_snapshot(f, contacts));
  return s;
}

SamplingVolume box_option(const Args& a, const std::vector<Snapshot>& snaps) {
  if (a.has("box")) {
    const std::vector<double> b = a.numbers("box", 6);
    SamplingVolume v{{b[0], b[1], b[2]}, {b[3], b[4], b[5]}};
    if (!(v.volume() > 0))
      throw InputError(command_line, "--box", a.text("box", ""),
                       "x0,y0,z0,x1,y1,z1 with x0 < x1, ...");
    return v;
  }
  // Default: the grains' bounding box (centres ± radius) of the first snapshot.
  SamplingVolume v{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  const Snapshot& s = snaps.front();
  if (s.size() == 0) throw InputError(s.path, "/id", "0 grains", "a snapshot with grains");
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      v.lo[d] = std::min(v.lo[d], s.position[i][d] - s.radius[i]);
      v.hi[d] = std::max(v.hi[d], s.position[i][d] + s.radius[i]);
    }
  return v;
}

// ---- chains -------------------------------------------------------------------------------------

struct ChainsJob {
  std::vector<Snapshot> snapshots;
  ChainCriteria criteria;
  double density = 2500;
  std::size_t min_size = 2;
};

const std::vector<std::string> chains_options{"snapshot", "touch-tolerance", "min-age", "density",
                                              "min-size"};

ChainsJob prepare_chains(const Args& a) {
  ChainsJob j;
  j.criteria.touch_tolerance = a.number("touch-tolerance", 0, 0, 1);
  j.criteria.min_contact_age = a.number("min-age", 0, 0, 1e6);
  j.criteria.not_sliding = a.flag("not-sliding");
  j.density = a.number("density", 2500, 1e-3, 1e5);
  j.min_size = std::size_t(a.integer("min-size", 2, 1, 1000000));
  j.snapshots = read_snapshots(snapshot_files(a.input, a.text("snapshot", "last")), true);
  return j;
}

Section run_chains(const ChainsJob& j, const Output& out, const std::string& prefix) {
  Section s;
  s.title = "Chains (connected components of the contact network) and Schulz fit, Eq. (5)";
  Csv summary(out.file(prefix + "chain_summary.csv"),
              {"time", "grains", "chains", "chains_fitted", "mean_size", "largest", "z", "z_error",
               "mean_size_fit", "mean_size_error", "mass_size_D", "mass_size_D_error"});
  for (std::size_t k = 0; k < j.snapshots.size(); ++k) {
    const Snapshot& snap = j.snapshots[k];
    const Chains ch = find_chains(snap, j.criteria);
    const ChainSizeDistribution d = chain_size_distribution(ch);
    const auto shapes = chain_shapes(ch, snap, j.density);
    std::vector<double> sizes;
    for (std::size_t n : ch.sizes())
      if (n >= j.min_size) sizes.push_back(double(n));
    SchulzFit fit;
    bool fitted = false;
    std::string why;
    try {
      fit = fit_schulz(sizes);
      fitted = true;
    } catch (const std::exception& e) {
      why = e.what();
    }
    LinearFit ms;
    bool ms_ok = false;
    try {
      ms = mass_size_fit(shapes, std::max<std::size_t>(3, j.min_size));
      ms_ok = true;
    } catch (const std::exception&) {
    }
    double mean = 0;
    for (double v : sizes) mean += v;
    if (!sizes.empty()) mean /= double(sizes.size());
    summary.row({snap.time, double(snap.size()), double(ch.members.size()), double(sizes.size()),
                 mean, ch.members.empty() ? 0.0 : double(ch.members[0].size()),
                 fitted ? fit.z : NAN, fitted ? fit.z_error : NAN, fitted ? fit.mean_size : NAN,
                 fitted ? fit.mean_size_error : NAN, ms_ok ? ms.slope : NAN,
                 ms_ok ? ms.slope_error : NAN});
    if (k + 1 != j.snapshots.size()) continue;
    // The last snapshot in detail.
    {
      Csv c(out.file(prefix + "chains.csv"),
            {"chain", "size", "mass", "radius_of_gyration", "centre_x", "centre_y", "centre_z"});
      for (std::size_t m = 0; m < shapes.size(); ++m)
        c.row({double(m), double(shapes[m].size), shapes[m].mass, shapes[m].radius_of_gyration,
               shapes[m].centre.x, shapes[m].centre.y, shapes[m].centre.z});
    }
    std::vector<double> x, pdf, pi, model;
    {
      Csv c(out.file(prefix + "chain_sizes.csv"),
            {"size", "chains", "chain_pdf", "bead_probability", "schulz_pdf"});
      for (std::size_t m = 0; m < d.size.size(); ++m) {
        const double f = double(d.n_chains[m]) / double(std::max<std::size_t>(1, sizes.size()));
        const double sp = fitted ? schulz_pdf(double(d.size[m]), fit.z, fit.mean_size) : NAN;
        c.row({double(d.size[m]), double(d.n_chains[m]), d.size[m] >= j.min_size ? f : NAN,
               d.bead_probability[m], sp});
        x.push_back(double(d.size[m]));
        pdf.push_back(d.size[m] >= j.min_size ? f : NAN);
        pi.push_back(d.bead_probability[m]);
      }
    }
    s.lines.push_back("snapshot: " + snap.path + " (t = " + fmt(snap.time) + " s)");
    s.lines.push_back("grains: " + std::to_string(snap.size()) + ", chains: " +
                      std::to_string(ch.members.size()) + " (" + std::to_string(sizes.size()) +
                      " of ≥ " + std::to_string(j.min_size) + " beads), largest: " +
                      std::to_string(ch.members.empty() ? 0 : ch.members[0].size()));
    s.lines.push_back(std::string("criteria: touch tolerance ") + fmt(j.criteria.touch_tolerance) +
                      " m, not sliding " + (j.criteria.not_sliding ? "yes" : "no") +
                      ", min contact age " + fmt(j.criteria.min_contact_age) + " s");
    if (fitted)
      s.lines.push_back("Schulz fit: z = " + pm(fit.z, fit.z_error) +
                        ", mean size R = " + pm(fit.mean_size, fit.mean_size_error) + " beads");
    else
      s.lines.push_back("Schulz fit: not possible (" + why + ")");
    if (ms_ok)
      s.lines.push_back("mass-size exponent D (m ∝ R_g^D, Eq. 6): " + pm(ms.slope, ms.slope_error));
    Plot p("CHAIN SIZE PDF", "CHAIN SIZE I (BEADS)", "F(I)");
    p.log_x().log_y().add_points(x, pdf, "chains", 0);
    if (fitted) {
      std::vector<double> xf, yf;
      const double top = x.empty() ? 10.0 : x.back();
      for (double r = double(j.min_size); r <= top; r *= 1.05) {
        xf.push_back(r);
        yf.push_back(schulz_pdf(r, fit.z, fit.mean_size));
      }
      p.add_line(xf, yf, "schulz z=" + fmt(fit.z, "%.2f"), 1);
    }
    p.write_png(out.file(prefix + "chain_size_pdf.png"));
    Plot q("P(I): BEAD IN A CHAIN OF SIZE I", "CHAIN SIZE I (BEADS)", "P(I)");
    q.log_x().log_y().add_points(x, pi, "P(I)", 0);
    q.write_png(out.file(prefix + "bead_probability.png"));
    s.figures = {prefix + "chain_size_pdf.png", prefix + "bead_probability.png"};
  }
  if (j.snapshots.size() > 1) s.lines.push_back("per snapshot: " + prefix + "chain_summary.csv");
  return s;
}

// ---- fractal ------------------------------------------------------------------------------------

struct FractalJob {
  bool image = false;
  GrayImage gray;
  BedImageOptions image_options;
  std::string target = "interface"; // image: interface | grains | voids
  Snapshot snapshot;
  ChainCriteria criteria;
  std::string projection = "xz";
  BoxCountOptions box;
  std::string source;
};

FractalJob prepare_fractal(const Args& a) {
  FractalJob j;
  j.box.min_size = a.number("min-size", 0, 0, 1e9);
  j.box.max_size = a.number("max-size", 0, 0, 1e9);
  j.box.ratio = a.number("ratio", 2, 1.01, 100);
  j.box.grid_offsets = a.integer("offsets", 1, 1, 16);
  if (j.box.min_size > 0 && j.box.max_size > 0 && j.box.max_size <= j.box.min_size)
    throw InputError(command_line, "--max-size", a.text("max-size", ""),
                     "a value above --min-size");
  j.source = a.input;
  if (ends_with(a.input, ".png")) {
    j.image = true;
    j.target = a.choice("set", "interface", {"interface", "grains", "voids"});
    j.image_options.grains_bright = a.choice("grains", "bright", {"bright", "dark"}) == "bright";
    j.gray = load_gray_png(a.input);
    return j;
  }
  j.projection = a.choice("projection", "xz", {"xz", "xy", "yz", "3d"});
  j.criteria.touch_tolerance = a.number("touch-tolerance", 0, 0, 1);
  j.snapshot = read_snapshot(snapshot_files(a.input, a.text("snapshot", "last")).front(), true);
  return j;
}

Section run_fractal(const FractalJob& j, const Output& out, const std::string& prefix) {
  Section s;
  s.title = "Box-counting fractal dimension";
  BoxCount b;
  BoxCountOptions opt = j.box;
  std::string what, unit;
  if (j.image) {
    const BedImageAnalysis a = analyze_bed_image(j.gray, j.image_options);
    std::vector<std::uint8_t> mask(a.bed.v.size(), 0);
    const int w = a.width, h = a.height;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = std::size_t(y) * w + x;
        if (j.target == "grains") {
          mask[i] = a.grains.v[i];
        } else if (j.target == "voids") {
          mask[i] = a.voids.v[i];
        } else { // grain–air interface: bed pixels with a non-bed 4-neighbour, or next to a void
          if (!a.bed.v[i] || a.voids.v[i]) continue;
          const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
          for (const auto& d : nb) {
            const int xn = x + d[0], yn = y + d[1];
            if (xn < 0 || yn < 0 || xn >= w || yn >= h) continue;
            const std::size_t q = std::size_t(yn) * w + xn;
            if (!a.bed.v[q] || a.voids.v[q]) mask[i] = 1;
          }
        }
      }
    b = box_count_image(mask, w, h, opt);
    what = "image " + j.source + ", set: " + j.target;
    unit = "px";
  } else {
    const Chains ch = find_chains(j.snapshot, j.criteria);
    if (ch.members.empty() || ch.members[0].size() < 8)
      throw std::invalid_argument("the largest chain has fewer than 8 beads");
    std::vector<Vec3> pts;
    double mean_d = 0;
    for (std::size_t i : ch.members[0]) {
      pts.push_back(j.snapshot.position[i]);
      mean_d += 2 * j.snapshot.radius[i];
    }
    mean_d /= double(pts.size());
    if (!(opt.min_size > 0)) opt.min_size = 0.88 * mean_d; // the paper's lower bound
    if (j.projection == "3d") {
      b = box_count_points(pts, 3, opt);
    } else {
      b = box_count_points(project_points(pts, j.projection.c_str()), 2, opt);
    }
    what = "largest chain (" + std::to_string(pts.size()) + " beads) of " + j.snapshot.path +
           ", projection " + j.projection;
    unit = "m";
  }
  {
    Csv c(out.file(prefix + "box_counting.csv"), {"box_size", "count"});
    for (std::size_t i = 0; i < b.sizes.size(); ++i) c.row({b.sizes[i], b.counts[i]});
  }
  s.lines.push_back("set: " + what);
  s.lines.push_back("D = " + pm(b.dimension, b.dimension_error) + " over box sizes [" +
                    fmt(b.fit_min) + ", " + fmt(b.fit_max) + "] " + unit + " (" +
                    std::to_string(b.n_fit) + " sizes, ratio " + fmt(opt.ratio) + ")");
  Plot p("BOX COUNTING", "BOX SIZE R (" + unit + ")", "N(R)");
  std::vector<double> fit_y;
  for (double r : b.sizes)
    fit_y.push_back(std::exp(b.fit.intercept + b.dimension * std::log(1 / r)));
  p.log_x().log_y().add_points(b.sizes, b.counts, "boxes", 0);
  p.add_line(b.sizes, fit_y, "D=" + fmt(b.dimension, "%.3f"), 1);
  p.write_png(out.file(prefix + "box_counting.png"));
  s.figures = {prefix + "box_counting.png"};
  return s;
}

// ---- stress and viscosity -----------------------------------------------------------------------

struct StressJob {
  std::vector<Snapshot> snapshots;
  SamplingVolume volume;
  double density = 2500;
};

StressJob prepare_stress(const Args& a) {
  StressJob j;
  j.density = a.number("density", 2500, 1e-3, 1e5);
  j.snapshots = read_snapshots(snapshot_files(a.input, a.text("snapshot", "all")), false);
  j.volume = box_option(a, j.snapshots);
  return j;
}

std::vector<StressTensor> stress_series(const StressJob& j) {
  std::vector<StressTensor> t;
  for (const Snapshot& s : j.snapshots) t.push_back(stress_tensor(s, j.volume, j.density));
  return t;
}

Section run_stress(const StressJob& j, const Output& out, const std::string& prefix) {
  Section s;
  s.title = "Stress tensor, Eq. (2), in a sampling volume";
  const std::vector<StressTensor> t = stress_series(j);
  static const char* names[] = {"xx", "xy", "xz", "yx", "yy", "yz", "zx", "zy", "zz"};
  std::vector<std::string> header{"time", "grains", "contacts", "granular_temperature", "pressure"};
  for (const char* n : names) header.push_back(std::string("sigma_") + n);
  header.push_back("kinetic_zz");
  header.push_back("contact_zz");
  Csv c(out.file(prefix + "stress.csv"), header);
  std::vector<double> time, szz, p;
  for (const StressTensor& x : t) {
    std::vector<double> row{x.time, double(x.n_grains), x.n_contacts, x.granular_temperature,
                            x.pressure()};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) row.push_back(x.total[a][b]);
    row.push_back(x.kinetic[2][2]);
    row.push_back(x.contact[2][2]);
    c.row(row);
    time.push_back(x.time);
    szz.push_back(x.total[2][2]);
    p.push_back(x.pressure());
  }
  const SamplingVolume& v = j.volume;
  s.lines.push_back("sampling volume: [" + fmt(v.lo.x) + ", " + fmt(v.hi.x) + "] × [" +
                    fmt(v.lo.y) + ", " + fmt(v.hi.y) + "] × [" + fmt(v.lo.z) + ", " + fmt(v.hi.z) +
                    "] m (" + fmt(v.volume()) + " m³)");
  s.lines.push_back("snapshots: " + std::to_string(t.size()));
  const StressTensor& last = t.back();
  s.lines.push_back("last: sigma_zz = " + fmt(last.total[2][2]) + " Pa (kinetic " +
                    fmt(last.kinetic[2][2]) + ", contact " + fmt(last.contact[2][2]) +
                    "), pressure " + fmt(last.pressure()) +
                    " Pa, T = " + fmt(last.granular_temperature) + " J");
  Plot pl("STRESS IN THE SAMPLING VOLUME", "TIME (S)", "STRESS (PA)");
  pl.add(PlotSeries{time, szz, "sigma_zz", plot_color(0), true, true});
  pl.add(PlotSeries{time, p, "pressure", plot_color(1), true, true});
  pl.write_png(out.file(prefix + "stress.png"));
  s.figures = {prefix + "stress.png"};
  return s;
}

struct ViscosityJob {
  std::vector<double> series;
  double dt = 0, volume = 0, temperature = 0, cutoff = 0;
  std::string what;
};

ViscosityJob prepare_viscosity(const Args& a) {
  ViscosityJob j;
  j.cutoff = a.number("cutoff", 0, 0, 1e9);
  if (ends_with(a.input, ".csv") || (is_directory(a.input) && a.has("column"))) {
    std::string path = a.input;
    if (is_directory(a.input)) {
      const RunInput run = open_run_directory(a.input);
      if (run.series.empty())
        throw InputError(a.input, "series.csv", "missing", "a run directory with series.csv");
      path = run.series;
    }
    const SeriesTable t = read_series_csv(path);
    const std::string col = a.text("column", "");
    if (col.empty())
      throw InputError(command_line, "--column", "(missing)", "the series column of σ_αβ (Pa)");
    j.series = t.column(col);
    j.dt = uniform_time_step(t.column(t.columns[0]), path);
    j.volume = a.number("volume", 0, 0, 1e9);
    j.temperature = a.number("temperature", 0, 0, 1e9);
    j.what = "column " + col + " of " + path;
  } else {
    StressJob sj;
    sj.density = a.number("density", 2500, 1e-3, 1e5);
    sj.snapshots = read_snapshots(snapshot_files(a.input, "all"), false);
    sj.volume = box_option(a, sj.snapshots);
    const auto comp =
        parse_tensor_component(a.choice("component", "xz", {"xy", "xz", "yz", "yx", "zx", "zy"}));
    std::vector<double> time;
    double tsum = 0;
    for (const StressTensor& x : stress_series(sj)) {
      j.series.push_back(x.total[comp.first][comp.second]);
      time.push_back(x.time);
      tsum += x.granular_temperature;
    }
    j.dt = uniform_time_step(time, a.input + "/snapshots");
    j.volume = a.number("volume", sj.volume.volume(), 0, 1e9);
    j.temperature = a.number("temperature", tsum / double(time.size()), 0, 1e9);
    j.what = "sigma_" + a.text("component", "xz") + " from " + std::to_string(time.size()) +
             " snapshots";
  }
  if (j.series.size() < 16)
    throw InputError(a.input, "series", std::to_string(j.series.size()) + " samples",
                     "at least 16 samples of the stress");
  return j;
}

Section run_viscosity(const ViscosityJob& j, const Output& out, const std::string& prefix) {
  Section s;
  s.title = "Shear viscosity by Green-Kubo, Eq. (3)";
  const GreenKubo g = green_kubo(j.series, j.dt, j.cutoff, j.volume, j.temperature);
  Csv c(out.file(prefix + "green_kubo.csv"), {"lag_time", "autocorrelation"});
  std::vector<double> lag;
  for (std::size_t k = 0; k < g.autocorrelation.size(); ++k) {
    lag.push_back(double(k) * j.dt);
    c.row({lag.back(), g.autocorrelation[k]});
  }
  s.lines.push_back("series: " + j.what + ", dt = " + fmt(j.dt) + " s, " +
                    std::to_string(j.series.size()) + " samples");
  s.lines.push_back("integral of <dσ(t) dσ(0)> up to " + fmt(g.cutoff_time) +
                    " s: " + pm(g.integral, g.integral_error) + " Pa² s");
  if (g.viscosity > 0)
    s.lines.push_back("viscosity eta = V/T × integral = " + pm(g.viscosity, g.viscosity_error) +
                      " Pa s (V = " + fmt(j.volume) + " m³, T = " + fmt(j.temperature) + " J)");
  else
    s.lines.push_back("viscosity: give --volume and --temperature to scale the integral");
  Plot p("STRESS AUTOCORRELATION", "LAG (S)", "C (PA2)");
  p.add_line(lag, g.autocorrelation, "", 0);
  p.write_png(out.file(prefix + "green_kubo.png"));
  s.figures = {prefix + "green_kubo.png"};
  return s;
}

// ---- velocities ---------------------------------------------------------------------------------

struct VelocityJob {
  std::vector<Snapshot> snapshots;
  SamplingVolume port;
  int bins = 60;
};

VelocityJob prepare_velocities(const Args& a) {
  VelocityJob j;
  j.bins = a.integer("bins", 60, 4, 10000);
  j.snapshots = read_snapshots(snapshot_files(a.input, a.text("snapshot", "all")), false);
  j.port = box_option(a, j.snapshots);
  return j;
}

Section run_velocities(const VelocityJob& j, const Output& out, const std::string& prefix) {
  Section s;
  s.title = "Velocity distributions at a sampling port";
  // Fluctuations about each snapshot's own port mean, pooled over the snapshots.
  std::vector<Vec3> c;
  for (const Snapshot& snap : j.snapshots) {
    std::vector<Vec3> v;
    for (std::size_t i = 0; i < snap.size(); ++i)
      if (j.port.contains(snap.position[i])) v.push_back(snap.velocity[i]);
    if (v.empty()) continue;
    Vec3 u;
    for (const Vec3& w : v) u += w;
    u = u / double(v.size());
    for (const Vec3& w : v) c.push_back(w - u);
  }
  if (c.size() < 10) {
    s.skipped = "fewer than 10 grain velocities in the port";
    return s;
  }
  const VelocityDistribution d = velocity_distribution(c, false);
  Csv st(out.file(prefix + "velocity_stats.csv"),
         {"component", "n", "mean", "std", "skewness", "kurtosis", "gauss_mean", "gauss_std",
          "t_location", "t_scale", "t_nu", "t_nu_error"});
  const char* comp = "xyz";
  for (int k = 0; k < 3; ++k) {
    const ComponentStatistics& cs = d.component[k];
    st.text_row({std::string(1, comp[k]), std::to_string(cs.n), fmt(cs.mean, "%.8g"),
                 fmt(cs.std, "%.8g"), fmt(cs.skewness, "%.6g"), fmt(cs.kurtosis, "%.6g"),
                 fmt(cs.gaussian.mean, "%.8g"), fmt(cs.gaussian.std, "%.8g"),
                 fmt(cs.student_t.location, "%.8g"), fmt(cs.student_t.scale, "%.8g"),
                 fmt(cs.student_t.nu, "%.6g"), fmt(cs.student_t.nu_error, "%.3g")});
    const bool at_bound = cs.student_t.nu < 0.51 || cs.student_t.nu > 999;
    s.lines.push_back(std::string("C_") + comp[k] + ": std " + fmt(cs.std) + " m/s, kurtosis " +
                      fmt(cs.kurtosis, "%.3f") +
                      ", Student t nu = " + pm(cs.student_t.nu, cs.student_t.nu_error) +
                      (at_bound ? " (at the search bound [0.5, 1000])" : ""));
  }
  s.lines.push_back("samples: " + std::to_string(c.size()) + " from " +
                    std::to_string(j.snapshots.size()) +
                    " snapshot(s); anisotropy s_z/s_xy = " + fmt(d.anisotropy, "%.3f"));
  Plot p("VELOCITY DISTRIBUTIONS", "C / S", "PDF (SCALED)");
  p.log_y();
  Csv hc(out.file(prefix + "velocity_pdf.csv"), {"component", "c", "pdf"});
  for (int k = 0; k < 3; ++k) {
    const ComponentStatistics& cs = d.component[k];
    const Histogram h = linear_histogram(d.fluctuations[k], j.bins);
    std::vector<double> x, y;
    for (std::size_t b = 0; b < h.centres.size(); ++b) {
      hc.row({double(k), h.centres[b], h.density[b]});
      x.push_back(h.centres[b] / cs.std);
      y.push_back(h.density[b] * cs.std);
    }
    p.add_points(x, y, std::string("C_") + comp[k], k);
  }
  // Fits of the vertical component, scaled the same way.
  const ComponentStatistics& z = d.component[2];
  std::vector<double> xg, yg, yt;
  for (double u = -6; u <= 6; u += 0.05) {
    xg.push_back(u);
    yg.push_back(gaussian_pdf(z.mean + u * z.std, z.gaussian) * z.std);
    yt.push_back(student_t_pdf(z.mean + u * z.std, z.student_t) * z.std);
  }
  p.add_line(xg, yg, "gauss z", 5);
  p.add_line(xg, yt, "t z nu=" + fmt(z.student_t.nu, "%.1f"), 4);
  p.y_range(1e-4, 2);
  p.write_png(out.file(prefix + "velocity_pdf.png"));
  s.figures = {prefix + "velocity_pdf.png"};
  return s;
}

// ---- bursts -------------------------------------------------------------------------------------

struct BurstsJob {
  std::vector<double> time, signal;
  std::string what;
  BurstOptions options;
  std::string wavelet = "none"; // filter: none | sym7 | morlet
  std::string scalogram_wavelet = "sym7";
  double a_min = 0, a_max = 0;
  int n_scales = 24;
  double x_min = 0;
};

const std::vector<std::string> bursts_options{"column",    "normalize", "threshold",
                                              "wavelet",   "scales",    "n-scales",
                                              "merge-gap", "xmin",      "scalogram"};

BurstsJob prepare_bursts(const Args& a) {
  BurstsJob j;
  std::string path = a.input;
  if (is_directory(a.input)) {
    const RunInput run = open_run_directory(a.input);
    if (run.series.empty())
      throw InputError(a.input, "series.csv", "missing", "a run directory with series.csv");
    path = run.series;
  } else if (!ends_with(a.input, ".csv")) {
    throw InputError(command_line, "input", a.input, "a run directory or a series file (.csv)");
  }
  const SeriesTable t = read_series_csv(path);
  std::string col = a.text("column", "");
  if (col.empty())
    for (const char* c : {"stress_zz", "sigma_zz", "floor_load"})
      if (t.has(c)) {
        col = c;
        break;
      }
  if (col.empty())
    throw InputError(command_line, "--column", "(missing)",
                     "a column of " + path + " (no stress_zz, sigma_zz or floor_load there)");
  j.signal = t.column(col);
  j.time = t.column(t.columns[0]);
  const double dt = uniform_time_step(j.time, path);
  if (a.choice("normalize", "mean", {"mean", "none"}) == "mean") {
    double m = 0;
    for (double v : j.signal) m += v;
    m /= double(j.signal.size());
    if (m != 0)
      for (double& v : j.signal) v /= m; // σ* = σ/<σ> (the paper normalizes by the mean load)
  }
  j.what = "column " + col + " of " + path;
  j.options.threshold_sigmas = a.number("threshold", 2, 0, 100);
  j.options.merge_gap = a.number("merge-gap", 0, 0, 1e9);
  j.wavelet = a.choice("wavelet", "none", {"none", "sym7", "morlet"});
  j.scalogram_wavelet = a.choice("scalogram", "sym7", {"sym7", "morlet", "none"});
  j.n_scales = a.integer("n-scales", 24, 1, 200);
  j.a_min = 2 * dt;
  j.a_max = std::max(j.a_min, 0.05 * dt * double(j.time.size()));
  if (a.has("scales")) {
    const std::vector<double> sc = a.numbers("scales", 2);
    if (!(sc[0] >= 0.5 * dt) || !(sc[1] >= sc[0]))
      throw InputError(command_line, "--scales", a.text("scales", ""),
                       "a_min,a_max in s with dt/2 ≤ a_min ≤ a_max (dt = " + fmt(dt) + " s)");
    j.a_min = sc[0];
    j.a_max = sc[1];
  }
  j.x_min = a.number("xmin", 0, 0, 1e9);
  return j;
}

Section run_bursts(const BurstsJob& j, const Output& out, const std::string& prefix) {
  Section s;
  s.title = "Bursts, waiting times and their power law";
  const double dt = (j.time.back() - j.time.front()) / double(j.time.size() - 1);
  const std::vector<double> scales = geometric_scales(j.a_min, j.a_max, j.n_scales);
  std::vector<double> indicator = j.signal;
  if (j.wavelet != "none") {
    const Scalogram w =
        continuous_wavelet_transform(j.signal, dt, scales, parse_mother_wavelet(j.wavelet));
    indicator = scale_averaged_power(w, j.a_min, j.a_max);
  }
  const BurstAnalysis b = find_bursts(j.time, indicator, j.options);
  {
    Csv c(out.file(prefix + "bursts.csv"), {"begin", "end", "peak_time", "peak"});
    for (const Burst& x : b.bursts) c.row({x.t_begin, x.t_end, x.t_peak, x.peak});
    Csv w(out.file(prefix + "waiting_times.csv"), {"waiting_time"});
    for (double v : b.waiting_times) w.row({v});
  }
  s.lines.push_back(
      "series: " + j.what + " (" + std::to_string(j.time.size()) + " samples, dt " + fmt(dt) +
      " s)" + (j.wavelet != "none" ? ", filtered by " + j.wavelet + " scale-averaged power" : ""));
  s.lines.push_back("threshold mean + " + fmt(j.options.threshold_sigmas) +
                    " S = " + fmt(b.threshold) + "; bursts: " + std::to_string(b.bursts.size()) +
                    ", waiting times: " + std::to_string(b.waiting_times.size()));
  {
    Plot p("SIGNAL AND BURST THRESHOLD", "TIME (S)", j.wavelet != "none" ? "POWER" : "SIGNAL");
    p.add_line(j.time, indicator, "signal", 0);
    p.add_line({j.time.front(), j.time.back()}, {b.threshold, b.threshold}, "mean+2S", 1);
    std::vector<double> bt, bp;
    for (const Burst& x : b.bursts) {
      bt.push_back(x.t_peak);
      bp.push_back(x.peak);
    }
    p.add_points(bt, bp, "bursts", 3);
    p.write_png(out.file(prefix + "bursts_signal.png"));
    s.figures.push_back(prefix + "bursts_signal.png");
  }
  if (j.scalogram_wavelet != "none") {
    const Scalogram w = continuous_wavelet_transform(j.signal, dt, scales,
                                                     parse_mother_wavelet(j.scalogram_wavelet));
    std::vector<std::vector<double>> mag;
    const std::size_t stride = std::max<std::size_t>(1, j.time.size() / 1500);
    for (const auto& row : w.coefficients) {
      std::vector<double> m;
      for (std::size_t n = 0; n < row.size(); n += stride) m.push_back(std::abs(row[n]));
      mag.push_back(m);
    }
    heat_map(mag, j.time.front(), j.time.back(), scales, true,
             "CWT |W(A,B)| (" + j.scalogram_wavelet + ")", "TIME B (S)", "SCALE A (S)")
        .write_png(out.file(prefix + "scalogram.png"));
    s.figures.push_back(prefix + "scalogram.png");
  }
  if (b.waiting_times.size() < 10) {
    s.lines.push_back("power law: not fitted (fewer than 10 waiting times)");
    return s;
  }
  PowerLawFit f;
  try {
    f = j.x_min > 0 ? fit_power_law(b.waiting_times, j.x_min)
                    : fit_power_law_scan(b.waiting_times,
                                         std::min<std::size_t>(50, b.waiting_times.size() / 2));
  } catch (const std::exception& e) {
    s.lines.push_back(std::string("power law: not fitted (") + e.what() + ")");
    return s;
  }
  s.lines.push_back("waiting-time power law P(tau) ~ tau^-alpha: alpha = " +
                    pm(f.alpha, f.alpha_error) + " over [" + fmt(f.x_min) + ", " + fmt(f.x_max) +
                    "] s (" + std::to_string(f.n_tail) + " of " + std::to_string(f.n_total) +
                    " waiting times, KS distance " + fmt(f.ks_distance, "%.3f") + ")");
  const Histogram h = log_histogram(b.waiting_times, 20);
  std::vector<double> xf, yf;
  const double frac = double(f.n_tail) / double(f.n_total);
  for (double x = f.x_min; x <= f.x_max * 1.0001; x *= 1.1) {
    xf.push_back(x);
    yf.push_back(frac * (f.alpha - 1) / f.x_min * std::pow(x / f.x_min, -f.alpha));
  }
  Plot p("WAITING TIMES", "TAU (S)", "P(TAU)");
  p.log_x().log_y().add_points(h.centres, h.density, "data", 0);
  p.add_line(xf, yf, "alpha=" + fmt(f.alpha, "%.2f"), 1);
  p.write_png(out.file(prefix + "waiting_times.png"));
  s.figures.push_back(prefix + "waiting_times.png");
  return s;
}

// ---- images -------------------------------------------------------------------------------------

struct ImageJob {
  std::vector<std::string> names;
  std::vector<GrayImage> images;
  BedImageOptions options;
  bool auto_crop = false;
  std::vector<int> crop; // x0,y0,x1,y1 or empty
};

const std::vector<std::string> image_options{
    "grains", "background-radius", "closing-radius", "grain-radius", "pixel-size", "R0",   "gap",
    "H0",     "circumference",     "tilt-span",      "min-void",     "crop",       "views"};

// Rendered front views carry a text label at the top and a floor band at the bottom: drop the
// rows down to the label's bottom, and the uniform rows at the bottom.
GrayImage crop_rows(const GrayImage& g, int y0, int y1) {
  GrayImage o;
  o.width = g.width;
  o.height = std::max(0, y1 - y0);
  o.v.assign(g.v.begin() + long(y0) * g.width, g.v.begin() + long(y1) * g.width);
  return o;
}

GrayImage auto_crop_view(const GrayImage& g) {
  const int label = 8 + 7 * std::max(1, g.width / 500) + 4;
  int bottom = g.height;
  while (bottom > label + 3) {
    double mn = 1e9, mx = -1e9;
    for (int x = 0; x < g.width; ++x) {
      mn = std::min<double>(mn, g.at(x, bottom - 1));
      mx = std::max<double>(mx, g.at(x, bottom - 1));
    }
    if (mx - mn > 4) break;
    --bottom;
  }
  return crop_rows(g, std::min(label, g.height - 3), bottom);
}

ImageJob prepare_images(const Args& a) {
  ImageJob j;
  BedImageOptions& o = j.options;
  o.grains_bright = a.choice("grains", "bright", {"bright", "dark"}) == "bright";
  // A grain radius in pixels sets the two structuring elements: the opening must remove a grain
  // (1.3 r + 1), the closing must bridge the interstices between touching grains (0.4 r).
  const double r_px = a.number("grain-radius", 0, 0, 1000);
  o.background_radius =
      a.integer("background-radius", r_px > 0 ? int(std::ceil(1.3 * r_px)) + 1 : 6, 1, 2000);
  o.closing_radius = a.integer("closing-radius",
                               r_px > 0 ? std::max(1, int(std::lround(0.4 * r_px))) : 2, 0, 2000);
  o.tilt_span = a.number("tilt-span", 0, 0, 1e3);
  o.pixel_size = a.number("pixel-size", 0, 0, 1);
  o.inner_radius = a.number("R0", 0.03, 1e-6, 10);
  o.gap = a.number("gap", 0.0021, 0, 10);
  o.fill_height = a.number("H0", 0.042, 1e-6, 10);
  o.circumference = a.number("circumference", 0, 0, 1e3);
  // A void holds at least one grain's area (π r²): smaller holes are interstices.
  o.min_void_pixels = std::size_t(
      a.integer("min-void", r_px > 0 ? int(std::ceil(M_PI * r_px * r_px)) : 20, 0, 100000000));
  o.voids_at_border = a.flag("voids-at-border");
  if (a.has("crop")) {
    const std::vector<double> c = a.numbers("crop", 4);
    for (double v : c) j.crop.push_back(int(v));
  }
  if (is_directory(a.input)) {
    const RunInput run = open_run_directory(a.input);
    if (run.views.empty())
      throw InputError(a.input, "views/", "no PNG views", "a run directory with rendered views");
    j.auto_crop = !a.has("crop");
    const int max_views = a.integer("views", 40, 1, 100000);
    const std::size_t stride = (run.views.size() + max_views - 1) / std::size_t(max_views);
    for (std::size_t k = 0; k < run.views.size(); k += stride) j.names.push_back(run.views[k]);
  } else if (ends_with(a.input, ".png")) {
    j.names = {a.input};
  } else {
    throw InputError(command_line, "input", a.input, "a PNG image or a run directory with views/");
  }
  for (const auto& n : j.names) {
    GrayImage g = load_gray_png(n);
    if (!j.crop.empty()) {
      const int x0 = j.crop[0], y0 = j.crop[1], x1 = j.crop[2], y1 = j.crop[3];
      if (x0 < 0 || y0 < 0 || x1 > g.width || y1 > g.height || x1 - x0 < 3 || y1 - y0 < 3)
        throw InputError(command_line, "--crop", a.text("crop", ""),
                         "x0,y0,x1,y1 inside the " + std::to_string(g.width) + " × " +
                             std::to_string(g.height) + " image, at least 3 px each way");
      GrayImage c;
      c.width = x1 - x0;
      c.height = y1 - y0;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) c.v.push_back(g.at(x, y));
      g = c;
    } else if (j.auto_crop) {
      g = auto_crop_view(g);
    }
    if (g.width < 3 || g.height < 3)
      throw InputError(n, "",
                       "an image of " + std::to_string(g.width) + " × " + std::to_string(g.height) +
                           " px after cropping",
                       "at least 3 × 3 px");
    j.images.push_back(std::move(g));
  }
  return j;
}

void write_overlay(const GrayImage& g, const BedImageAnalysis& a, const std::string& path) {
  Image img(g.width, g.height);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const std::uint8_t v = std::uint8_t(std::clamp(g.at(x, y), 0.0f, 255.0f) * 0.6f);
      Rgb c{v, v, v};
      const std::size_t i = std::size_t(y) * g.width + x;
      if (a.voids.v[i])
        c = Rgb{220, 40, 40};
      else if (!a.bed.v[i])
        c = Rgb{std::uint8_t(v / 2), std::uint8_t(v / 2), std::uint8_t(60 + v / 2)};
      img.at(x, y) = c;
    }
  for (int x = 0; x < g.width; ++x) {
    const double h = a.surface_height[x] / a.pixel_size;
    img.set(x, int(std::lround(g.height - h)), Rgb{255, 230, 0});
  }
  const double yl = g.height - a.height_low / a.pixel_size,
               yh = g.height - a.height_high / a.pixel_size;
  // The fitted surface line (H_h at one edge, H_l at the other).
  const bool left_high = a.surface_height.front() >= a.surface_height.back();
  img.draw_line(0, left_high ? yh : yl, g.width - 1, left_high ? yl : yh, Rgb{0, 255, 120});
  img.write_png(path);
}

Section run_images(const ImageJob& j, const Output& out, const std::string& prefix) {
  Section s;
  s.title = "Image analysis: voids, grain clusters, free surface and tilt";
  Csv c(out.file(prefix + "image_analysis.csv"),
        {"image", "width", "height", "pixel_size", "threshold", "bed_pixels", "void_pixels",
         "void_fraction", "void_area", "S_star", "voids", "grain_clusters", "H_high", "H_low",
         "tilt_deg"});
  std::vector<double> idx, vf, tilt;
  for (std::size_t k = 0; k < j.images.size(); ++k) {
    const BedImageAnalysis a = analyze_bed_image(j.images[k], j.options);
    c.text_row({fs::path(j.names[k]).filename().string(), std::to_string(a.width),
                std::to_string(a.height), fmt(a.pixel_size, "%.6g"), fmt(a.threshold, "%.4g"),
                std::to_string(a.bed_pixels), std::to_string(a.void_pixels),
                fmt(a.void_fraction, "%.6g"), fmt(a.void_area, "%.6g"),
                fmt(a.normalized_void_area, "%.6g"), std::to_string(a.void_areas.size()),
                std::to_string(a.grain_cluster_areas.size()), fmt(a.height_high, "%.6g"),
                fmt(a.height_low, "%.6g"), fmt(a.tilt_angle * 180 / M_PI, "%.4g")});
    idx.push_back(double(k));
    vf.push_back(a.void_fraction);
    tilt.push_back(a.tilt_angle * 180 / M_PI);
    if (k + 1 == j.images.size()) {
      write_overlay(j.images[k], a, out.file(prefix + "image_overlay.png"));
      s.figures.push_back(prefix + "image_overlay.png");
      Csv sp(out.file(prefix + "surface_profile.csv"), {"x", "height"});
      for (int x = 0; x < a.width; ++x) sp.row({(x + 0.5) * a.pixel_size, a.surface_height[x]});
      std::vector<double> sizes = a.void_areas;
      std::sort(sizes.rbegin(), sizes.rend());
      s.lines.push_back("last image: " + j.names[k] + " (" + std::to_string(a.width) + " × " +
                        std::to_string(a.height) + " px, " + fmt(a.pixel_size) + " m/px)");
      s.lines.push_back("void fraction " + fmt(a.void_fraction) + " of the bed, S = " +
                        fmt(a.void_area) + " m², S* = S/(H0 C) = " + fmt(a.normalized_void_area) +
                        ", voids: " + std::to_string(a.void_areas.size()) +
                        (sizes.empty() ? "" : " (largest " + fmt(sizes[0]) + " m²)") +
                        ", grain clusters: " + std::to_string(a.grain_cluster_areas.size()));
      s.lines.push_back(
          "free surface: H_h = " + fmt(a.height_high) + " m, H_l = " + fmt(a.height_low) +
          " m, tilt atan[(H_h - H_l)/2(R0 + t)] = " + fmt(a.tilt_angle * 180 / M_PI) + " deg");
    }
  }
  if (j.images.size() > 1) {
    Plot p("VOID FRACTION AND TILT OVER THE VIEWS", "VIEW", "VALUE");
    std::vector<double> vf100;
    for (double v : vf) vf100.push_back(100 * v);
    p.add(PlotSeries{idx, vf100, "void %", plot_color(0), true, true});
    p.add(PlotSeries{idx, tilt, "tilt deg", plot_color(1), true, true});
    p.write_png(out.file(prefix + "image_series.png"));
    s.figures.push_back(prefix + "image_series.png");
    s.lines.push_back("images analysed: " + std::to_string(j.images.size()) + " (" + prefix +
                      "image_analysis.csv)");
  }
  return s;
}

// ---- report -------------------------------------------------------------------------------------

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

int run_report(const Args& a) {
  const RunInput run = open_run_directory(a.input);
  if (run.snapshots.empty() && run.series.empty() && run.views.empty())
    throw InputError(a.input, "snapshots/, series.csv, views/", "all missing",
                     "a run directory with at least one of them");
  const Output out(a.text("output", run.directory + "/analysis"));
  out.check();
  // Everything is read and checked first; analyses that do not apply are listed with the reason.
  // The analyses write distinct file names, so they share the output folder.
  struct Item {
    std::string name;
    std::function<Section(const Output&)> run;
    std::string skipped;
  };
  std::vector<Item> items;
  auto sub_args = [&](const std::vector<std::string>& words, const std::vector<std::string>& v,
                      const std::vector<std::string>& f) { return Args("report", words, v, f); };
  std::vector<Snapshot> snaps;
  if (!run.snapshots.empty()) snaps = read_snapshots(run.snapshots, false);
  // Chains on the last snapshot that has contacts.
  {
    std::string with_contacts;
    for (auto it = run.snapshots.rbegin(); it != run.snapshots.rend(); ++it)
      if (read_snapshot(*it, false).has_contacts) {
        with_contacts = *it;
        break;
      }
    if (with_contacts.empty()) {
      items.push_back({"chains", nullptr, "no snapshot with a contact network"});
      items.push_back({"fractal", nullptr, "no snapshot with a contact network"});
    } else {
      auto cj = std::make_shared<ChainsJob>(
          prepare_chains(sub_args({with_contacts}, chains_options, {"not-sliding"})));
      items.push_back({"chains", [cj](const Output& o) { return run_chains(*cj, o, ""); }, ""});
      auto fj = std::make_shared<FractalJob>(
          prepare_fractal(sub_args({with_contacts}, {"projection"}, {})));
      items.push_back({"fractal", [fj](const Output& o) { return run_fractal(*fj, o, ""); }, ""});
    }
  }
  if (!snaps.empty()) {
    auto vj = std::make_shared<VelocityJob>();
    vj->snapshots = snaps;
    vj->port = box_option(sub_args({run.directory}, {}, {}), snaps);
    items.push_back(
        {"velocities", [vj](const Output& o) { return run_velocities(*vj, o, ""); }, ""});
    auto sj = std::make_shared<StressJob>();
    sj->snapshots = snaps;
    sj->volume = vj->port;
    items.push_back({"stress", [sj](const Output& o) { return run_stress(*sj, o, ""); }, ""});
  } else {
    items.push_back({"velocities and stress", nullptr, "no snapshots"});
  }
  if (!run.series.empty()) {
    const SeriesTable t = read_series_csv(run.series);
    bool has_signal = false;
    for (const char* c : {"stress_zz", "sigma_zz", "floor_load"}) has_signal |= t.has(c);
    if (has_signal && t.rows() >= 32) {
      auto bj = std::make_shared<BurstsJob>(
          prepare_bursts(sub_args({run.directory}, bursts_options, {})));
      items.push_back({"bursts", [bj](const Output& o) { return run_bursts(*bj, o, ""); }, ""});
    } else {
      items.push_back({"bursts", nullptr,
                       has_signal ? "series.csv has fewer than 32 rows"
                                  : "series.csv has no stress_zz, sigma_zz or floor_load column"});
    }
  } else {
    items.push_back({"bursts", nullptr, "no series.csv"});
  }
  if (!run.views.empty()) {
    // Physical scale of the rendered views from the run's own parameters: a slab view spans the
    // slab length, an annulus view 2(R0 + t); the grain radius in pixels from the snapshots.
    const auto prm = read_effective_parameters(run.directory);
    std::vector<std::string> words{run.directory};
    for (const auto& [entry, option] : std::vector<std::pair<std::string, std::string>>{
             {"inner radius", "--R0"}, {"gap", "--gap"}, {"fill height", "--H0"}}) {
      const std::string v = parameter_value(prm, entry, "");
      if (!v.empty()) words.insert(words.end(), {option, v});
    }
    const GrayImage first = load_gray_png(run.views.front());
    double span = 0;
    const std::string geometry = parameter_value(prm, "geometry", "annulus");
    if (geometry == "slab") {
      span = std::strtod(parameter_value(prm, "slab length", "0").c_str(), nullptr);
      if (span > 0) words.insert(words.end(), {"--tilt-span", fmt(span, "%.10g")});
    } else if (geometry == "annulus") {
      const double r0 = std::strtod(parameter_value(prm, "inner radius", "0.03").c_str(), nullptr);
      const double t = std::strtod(parameter_value(prm, "gap", "0.0021").c_str(), nullptr);
      span = 2 * (r0 + t);
    }
    if (span > 0) {
      const double px = span / first.width;
      words.insert(words.end(), {"--pixel-size", fmt(px, "%.10g")});
      if (!snaps.empty() && snaps.front().size() > 0) {
        double r = 0;
        for (double v : snaps.front().radius) r += v;
        r /= double(snaps.front().size());
        words.insert(words.end(), {"--grain-radius", fmt(r / px, "%.6g")});
      }
    }
    auto ij = std::make_shared<ImageJob>(
        prepare_images(sub_args(words, image_options, {"voids-at-border"})));
    items.push_back({"images", [ij](const Output& o) { return run_images(*ij, o, ""); }, ""});
  } else {
    items.push_back({"images", nullptr, "no rendered views"});
  }
  out.create();
  std::vector<Section> sections;
  for (const Item& it : items) {
    Section s;
    if (!it.run) {
      s.title = it.name;
      s.skipped = it.skipped;
    } else {
      try {
        s = it.run(out);
      } catch (const InputError&) {
        throw;
      } catch (const std::exception& e) {
        s.title = it.name;
        s.skipped = e.what();
      }
    }
    print_section(s);
    sections.push_back(s);
  }
  // The rendered views: the first, middle and last.
  std::vector<std::string> views;
  if (!run.views.empty()) {
    for (std::size_t k : {std::size_t(0), run.views.size() / 2, run.views.size() - 1})
      if (std::find(views.begin(), views.end(), run.views[k]) == views.end())
        views.push_back(run.views[k]);
  }
  std::ofstream md(out.file("index.md")), html(out.file("index.html"));
  md << "# Analysis of " << run.directory << "\n\nWritten by airgrain-analyze report; "
     << "equations and options: docs/analysis.md.\n\n";
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>airgrain analysis</title>"
       << "</head><body>\n<h1>Analysis of " << html_escape(run.directory) << "</h1>\n";
  for (const Section& s : sections) {
    md << "## " << s.title << "\n\n";
    html << "<h2>" << html_escape(s.title) << "</h2>\n";
    if (!s.skipped.empty()) {
      md << "Skipped: " << s.skipped << "\n\n";
      html << "<p><em>Skipped: " << html_escape(s.skipped) << "</em></p>\n";
    }
    for (const auto& l : s.lines) md << "- " << l << "\n";
    if (!s.lines.empty()) md << "\n";
    html << "<ul>\n";
    for (const auto& l : s.lines) html << "<li>" << html_escape(l) << "</li>\n";
    html << "</ul>\n";
    for (const auto& f : s.figures) {
      md << "![" << f << "](" << f << ")\n\n";
      html << "<p><img src=\"" << f << "\" alt=\"" << f << "\"></p>\n";
    }
  }
  if (!views.empty()) {
    md << "## Rendered views\n\n";
    html << "<h2>Rendered views</h2>\n";
    for (const auto& v : views) {
      const std::string rel = fs::relative(v, out.dir()).string();
      md << "![" << rel << "](" << rel << ")\n\n";
      html << "<p><img src=\"" << rel << "\" alt=\"" << rel << "\" width=\"720\"></p>\n";
    }
  }
  html << "</body></html>\n";
  std::cout << "report: " << out.file("index.md") << " and index.html\n";
  return exit_done;
}

// ---- dispatch -----------------------------------------------------------------------------------

template <class Job>
int run_one(const Args& a, Job (*prepare)(const Args&),
            Section (*run)(const Job&, const Output&, const std::string&), const char* summary) {
  const Output out(a.text("output", default_output(a.input)));
  out.check();
  const Job job = prepare(a); // every input error is raised here, before anything is written
  out.create();
  Section s;
  try {
    s = run(job, out, "");
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    s.title = summary;
    s.skipped = e.what();
  }
  write_summary(out, "summary.txt", s);
  print_section(s);
  std::cout << "output: " << out.dir() << "\n";
  return exit_done;
}

} // namespace

std::string analyze_usage() {
  return R"(usage: airgrain-analyze SUBCOMMAND INPUT [options] [--output DIR]

  chains     RUN_DIR|SNAPSHOT.h5  [--snapshot last|all|N] [--touch-tolerance M] [--not-sliding]
                                  [--min-age S] [--min-size N] [--density KG/M3]
  fractal    RUN_DIR|SNAPSHOT.h5|IMAGE.png  [--projection xz|xy|yz|3d] [--set interface|grains|voids]
                                  [--grains bright|dark] [--min-size R] [--max-size R] [--ratio Q]
                                  [--offsets K] [--touch-tolerance M] [--snapshot last|N]
  stress     RUN_DIR|SNAPSHOT.h5  [--box x0,y0,z0,x1,y1,z1] [--snapshot all|last|N] [--density]
  viscosity  RUN_DIR|SERIES.csv   [--column NAME --volume M3 --temperature J] [--component xz]
                                  [--box ...] [--cutoff S] [--density]
  velocities RUN_DIR|SNAPSHOT.h5  [--box x0,y0,z0,x1,y1,z1] [--snapshot all|last|N] [--bins N]
  bursts     RUN_DIR|SERIES.csv   [--column NAME] [--normalize mean|none] [--threshold K]
                                  [--wavelet none|sym7|morlet] [--scales A0,A1] [--n-scales N]
                                  [--merge-gap S] [--xmin S] [--scalogram sym7|morlet|none]
  image      IMAGE.png|RUN_DIR    [--grains bright|dark] [--background-radius PX]
                                  [--closing-radius PX] [--grain-radius PX] [--min-void PX]
                                  [--pixel-size M] [--R0 M] [--gap M] [--H0 M]
                                  [--circumference M] [--tilt-span M] [--voids-at-border]
                                  [--crop x0,y0,x1,y1] [--views N]
  report     RUN_DIR              every analysis that applies, plots and index.md/index.html

Output goes to --output DIR (default RUN_DIR/analysis, or NAME_analysis beside a file).
Exit codes: 0 done, 1 failure, 2 bad input (nothing written).
)";
}

int analyze_main(int argc, const char* const* argv) {
  try {
    if (argc < 2)
      throw InputError(command_line, "subcommand", "(missing)",
                       "chains, fractal, stress, viscosity, velocities, bursts, image, "
                       "report");
    const std::string sub = argv[1];
    if (sub == "--help" || sub == "-h" || sub == "help") {
      std::cout << analyze_usage();
      return exit_done;
    }
    const std::vector<std::string> words(argv + 2, argv + argc);
    if (sub == "chains")
      return run_one(Args(sub, words, chains_options, {"not-sliding"}), prepare_chains, run_chains,
                     "chains");
    if (sub == "fractal")
      return run_one(Args(sub, words,
                          {"projection", "set", "grains", "min-size", "max-size", "ratio",
                           "offsets", "touch-tolerance", "snapshot"},
                          {}),
                     prepare_fractal, run_fractal, "fractal");
    if (sub == "stress")
      return run_one(Args(sub, words, {"box", "snapshot", "density"}, {}), prepare_stress,
                     run_stress, "stress");
    if (sub == "viscosity")
      return run_one(
          Args(sub, words,
               {"column", "volume", "temperature", "component", "box", "cutoff", "density"}, {}),
          prepare_viscosity, run_viscosity, "viscosity");
    if (sub == "velocities")
      return run_one(Args(sub, words, {"box", "snapshot", "bins"}, {}), prepare_velocities,
                     run_velocities, "velocities");
    if (sub == "bursts")
      return run_one(Args(sub, words, bursts_options, {}), prepare_bursts, run_bursts, "bursts");
    if (sub == "image")
      return run_one(Args(sub, words, image_options, {"voids-at-border"}), prepare_images,
                     run_images, "image");
    if (sub == "report") return run_report(Args(sub, words, {}, {}));
    throw InputError(command_line, "subcommand", sub,
                     "chains, fractal, stress, viscosity, velocities, bursts, image, report");
  } catch (const InputError& e) {
    std::cerr << "airgrain-analyze: " << e.what() << "\n";
    if (argc < 2) std::cerr << analyze_usage();
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "airgrain-analyze: failed: " << e.what() << "\n";
    return exit_failure;
  }
}

} // namespace airgrain::analysis
