// airgrain-analyze end to end on a small synthetic run directory that the test writes itself
// (HDF5 snapshots with contacts, series.csv, run.json, rendered views), and its bad-input paths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "analysis/snapshot.h"
#include "core/hdf5_file.h"
#include "core/image.h"

namespace fs = std::filesystem;
using namespace airgrain;
using namespace airgrain::analysis;

namespace {
const std::string root = "analysis_cli_test";

int analyze(const std::string& args, const std::string& log = root + "/log.txt") {
  const std::string cmd = std::string(AIRGRAIN_ANALYZE_EXE) + " " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A packed block of grains (simple cubic, 8 × 4 × 8) with a chain network: contacts along x
// within each row, some rows broken; velocities Gaussian; one snapshot per time.
Snapshot block(double t, std::mt19937_64& rng) {
  const double d = 330e-6;
  std::normal_distribution<double> n(0, 0.05);
  std::uniform_int_distribution<int> cut(0, 7);
  Snapshot s;
  s.time = t;
  auto id = [](int x, int y, int z) { return std::int64_t((z * 4 + y) * 8 + x); };
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 8; ++x) {
        s.id.push_back(id(x, y, z));
        s.position.emplace_back((x + 0.5) * d, (y + 0.5) * d, (z + 0.5) * d);
        s.radius.push_back(0.5 * d);
        s.velocity.emplace_back(n(rng), n(rng), 2 * n(rng));
      }
  s.index_ids();
  s.has_contacts = true;
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 4; ++y) {
      const int gap = cut(rng);
      for (int x = 1; x < 8; ++x) {
        if (x == gap) continue;
        Contact c;
        c.id_i = id(x, y, z);
        c.id_j = id(x - 1, y, z);
        c.normal = {1, 0, 0};
        c.branch = {d, 0, 0};
        c.fn = 1e-4;
        c.age = 1e-3;
        s.contacts.contacts.push_back(c);
      }
      if (z > 0 && y == 0) { // vertical links make some chains large
        Contact c;
        c.id_i = id(0, y, z);
        c.id_j = id(0, y, z - 1);
        c.normal = {0, 0, 1};
        c.branch = {0, 0, d};
        c.fn = 2e-4;
        s.contacts.contacts.push_back(c);
      }
    }
  return s;
}

void write_run(const std::string& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir + "/snapshots");
  fs::create_directories(dir + "/views");
  std::ofstream(dir + "/run.json") << "{\"tool\": \"synthetic\"}\n";
  std::mt19937_64 rng(1);
  for (int k = 0; k < 4; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/snapshots/particles_%06d.h5", k);
    write_snapshot(block(0.01 * k, rng), dir + name);
  }
  // series.csv: floor load with bursts separated by Pareto waiting times.
  std::ofstream csv(dir + "/series.csv");
  csv << "time,cell_z,floor_load\n";
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.02);
  const double dt = 1e-4;
  std::vector<double> load(40000, 1.0);
  for (std::size_t i = 0; i < load.size();) {
    i += std::size_t(20 * std::pow(1 - u(rng), -1 / 1.2)); // waiting ≥ 20 samples
    for (std::size_t k = 0; k < 5 && i < load.size(); ++k, ++i) load[i] += 3;
  }
  for (std::size_t i = 0; i < load.size(); ++i)
    csv << i * dt << "," << 0.0 << "," << load[i] + noise(rng) << "\n";
  // Two rendered views: light grains on a dark background, a void in the bed.
  for (int k = 0; k < 2; ++k) {
    Image img(300, 200, Rgb{18, 18, 24});
    for (int y = 80 + 10 * k; y < 200; y += 6)
      for (int x = 3; x < 300; x += 6)
        if (std::hypot(x - 150, y - 150) > 20) img.draw_sphere(x, y, 2.8, Rgb{205, 215, 230});
    char name[64];
    std::snprintf(name, sizeof name, "/views/front_t%09.5f.png", 0.01 * k);
    img.write_png(dir + name);
  }
}
} // namespace

TEST(AnalyzeCli, EverySubcommandOnASyntheticRun) {
  const std::string run = root + "/run";
  write_run(run);
  EXPECT_EQ(analyze("chains " + run + " --output " + root + "/chains"), 0)
      << read(root + "/log.txt");
  EXPECT_TRUE(fs::exists(root + "/chains/chain_size_pdf.png"));
  EXPECT_NE(read(root + "/chains/summary.txt").find("Schulz fit: z ="), std::string::npos);
  EXPECT_EQ(analyze("chains " + run + " --snapshot all --not-sliding --min-age 1e-4 --output " +
                    root + "/chains_all"),
            0);
  EXPECT_EQ(analyze("fractal " + run + " --projection xz --output " + root + "/fractal"), 0)
      << read(root + "/log.txt");
  EXPECT_TRUE(fs::exists(root + "/fractal/box_counting.csv"));
  EXPECT_EQ(analyze("stress " + run + " --output " + root + "/stress"), 0)
      << read(root + "/log.txt");
  EXPECT_NE(read(root + "/stress/stress.csv").find("sigma_zz"), std::string::npos);
  EXPECT_EQ(analyze("velocities " + run + " --output " + root + "/vel"), 0)
      << read(root + "/log.txt");
  EXPECT_TRUE(fs::exists(root + "/vel/velocity_pdf.png"));
  EXPECT_EQ(analyze("viscosity " + run +
                    "/series.csv --column floor_load --volume 1e-6 "
                    "--temperature 1e-9 --output " +
                    root + "/visc"),
            0)
      << read(root + "/log.txt");
  EXPECT_NE(read(root + "/visc/summary.txt").find("viscosity eta"), std::string::npos);
  EXPECT_EQ(analyze("bursts " + run + " --output " + root + "/bursts"), 0)
      << read(root + "/log.txt");
  EXPECT_NE(read(root + "/bursts/summary.txt").find("alpha ="), std::string::npos)
      << read(root + "/bursts/summary.txt");
  EXPECT_EQ(analyze("bursts " + run +
                    " --wavelet morlet --scales 2e-4,2e-3 --scalogram none "
                    "--output " +
                    root + "/bursts_w"),
            0)
      << read(root + "/log.txt");
  EXPECT_EQ(analyze("image " + run + "/views/front_t000.00000.png --output " + root + "/image"), 0)
      << read(root + "/log.txt");
  EXPECT_NE(read(root + "/image/image_analysis.csv").find("front_t"), std::string::npos);
  EXPECT_EQ(analyze("report " + run), 0) << read(root + "/log.txt");
  const std::string index = read(run + "/analysis/index.md");
  for (const char* fig : {"chain_size_pdf.png", "bead_probability.png", "box_counting.png",
                          "velocity_pdf.png", "stress.png", "bursts_signal.png", "scalogram.png",
                          "waiting_times.png", "image_overlay.png", "image_series.png"}) {
    EXPECT_NE(index.find(fig), std::string::npos) << fig << "\n" << index;
    EXPECT_TRUE(fs::exists(run + "/analysis/" + fig)) << fig;
  }
  EXPECT_TRUE(fs::exists(run + "/analysis/index.html"));
}

TEST(AnalyzeCli, BadInputExitsTwoAndWritesNothing) {
  const std::string run = root + "/bad_run";
  write_run(run);
  const std::string out = root + "/must_not_exist";
  fs::remove_all(out);
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"", "subcommand"},
      {"nonsense " + run, "nonsense"},
      {"chains " + root + "/no_such_run", "missing"},
      {"chains " + root, "run.json"},
      {"chains " + run + " --density -3", "--density"},
      {"chains " + run + " --snapshot 99", "--snapshot"},
      {"chains " + run + " --colour red", "--colour"},
      {"bursts " + run + " --column no_such_column", "floor_load"},
      {"bursts " + run + " --threshold abc", "--threshold"},
      {"image " + root + "/missing.png", "missing.png"},
      {"image " + run + "/run.json", "a PNG image"},
      {"fractal " + run + " --projection xx", "--projection"},
      {"stress " + run + " --box 1,2,3", "--box"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(analyze(c.args + " --output " + out), 2) << c.args;
    EXPECT_NE(read(root + "/log.txt").find(c.expect), std::string::npos)
        << c.args << ": " << read(root + "/log.txt");
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // A snapshot without /velocity, an empty series, an unreadable image.
  {
    Hdf5File f(run + "/snapshots/particles_000009.h5", Hdf5File::Mode::create);
    f.write_attribute("time", 1.0);
    f.write("/id", std::vector<std::int64_t>{1});
    f.write("/position", std::vector<Vec3>{{0, 0, 0}});
    f.write("/radius", std::vector<double>{1e-4});
  }
  EXPECT_EQ(analyze("velocities " + run + " --output " + out), 2);
  EXPECT_NE(read(root + "/log.txt").find("/velocity"), std::string::npos)
      << read(root + "/log.txt");
  std::ofstream(run + "/series.csv") << "time,floor_load\n";
  EXPECT_EQ(analyze("bursts " + run + " --output " + out), 2);
  EXPECT_NE(read(root + "/log.txt").find("rows"), std::string::npos) << read(root + "/log.txt");
  std::ofstream(run + "/views/front_t000.00000.png") << "not a png";
  EXPECT_EQ(analyze("image " + run + "/views/front_t000.00000.png --output " + out), 2);
  EXPECT_NE(read(root + "/log.txt").find("not a readable PNG"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}
