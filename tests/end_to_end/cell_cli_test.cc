// airgrain-cell end to end: bad input exits 2 and touches nothing, unsafe time steps are refused
// with the numbers, restarts continue the same trajectory bit for bit, SIGTERM checkpoints and
// exits 143, the watchdog stops an unstable run with exit 3, and Gamma = 11 runs stay finite.
#include <gtest/gtest.h>

#include <cmath>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "core/hdf5_file.h"
#include "tests/measured.h"

namespace fs = std::filesystem;
using airgrain::Hdf5File;

namespace {
const std::string exe = AIRGRAIN_CELL_EXE;
const std::string tiny = std::string(AIRGRAIN_TEST_DIR) + "/tiny_slab.prm";

struct Result {
  int code;
  std::string output;
};

Result run(const std::string& args) {
  const std::string log =
      fs::temp_directory_path() / ("airgrain_cli_" + std::to_string(::getpid()) + ".log");
  const std::string cmd = exe + " " + args + " --quiet > " + log + " 2>&1";
  const int st = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(log);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), ss.str()};
}

std::string scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("airgrain_e2e_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::string write_case(const std::string& name, const std::string& extra) {
  const std::string path = scratch(name + ".prm");
  std::ifstream in(tiny);
  std::stringstream ss;
  ss << in.rdbuf() << "\n" << extra << "\n";
  std::ofstream(path) << ss.str();
  return path;
}

void expect_bad_input(const std::string& args, const std::vector<std::string>& words,
                      const std::string& out) {
  const Result r = run(args + " --output " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  for (const auto& w : words)
    EXPECT_NE(r.output.find(w), std::string::npos) << w << "\n" << r.output;
  EXPECT_FALSE(fs::exists(out)) << "bad input must not create " << out;
}

std::vector<double> final_positions(const std::string& run_dir) {
  std::string best;
  for (const auto& e : fs::directory_iterator(run_dir + "/checkpoints"))
    if (best.empty() || e.path().string() > best) best = e.path().string();
  Hdf5File f(best, Hdf5File::Mode::read);
  std::vector<double> out;
  for (const auto& v : f.read_vec3("/position")) out.insert(out.end(), {v.x, v.y, v.z});
  for (const auto& v : f.read_vec3("/velocity")) out.insert(out.end(), {v.x, v.y, v.z});
  for (const auto& v : f.read_vec3("/angular_velocity")) out.insert(out.end(), {v.x, v.y, v.z});
  return out;
}
// 2N steps in one go into a (checkpoint every N), and N steps, then N more after a restart into
// b: the final grain states must agree to the last bit.
void expect_restart_bit_identical(const std::string& prm, const std::string& a,
                                  const std::string& b) {
  ASSERT_EQ(run(prm + " --set \"Time/end time=0.004\" --output " + a).code, 0);
  ASSERT_EQ(run(prm + " --set \"Time/end time=0.002\" --output " + b).code, 0);
  const Result r = run("--restart " + b + " --set \"Time/end time=0.004\"");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto pa = final_positions(a), pb = final_positions(b);
  ASSERT_EQ(pa.size(), pb.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < pa.size(); ++k) differ += pa[k] != pb[k];
  EXPECT_EQ(differ, 0u) << "restart must continue the same trajectory bit for bit (" << prm << ")";
}
} // namespace

TEST(CellCli, BadInputExitsTwoAndWritesNothing) {
  expect_bad_input(write_case("unknown", "subsection Cell\n  set no such entry = 1\nend"),
                   {"unknown.prm", "no such entry"}, scratch("o1"));
  expect_bad_input(write_case("range", "subsection Cell\n  set solid fraction = 0.9\nend"),
                   {"range.prm", "solid fraction", "0.9"}, scratch("o2"));
  expect_bad_input(scratch("missing.prm"), {"missing.prm"}, scratch("o3"));
  expect_bad_input(write_case("above", "subsection Cell\n  set fill height = 0.1\nend"),
                   {"above.prm", "fill height", "0.1", "outer cylinder height"}, scratch("o4"));
  expect_bad_input(tiny + " --set Cell/geometry=torus", {"geometry", "torus"}, scratch("o5"));
  expect_bad_input(tiny + " --frobnicate", {"--frobnicate"}, scratch("o6"));
  // a value from the command line that fails a consistency check names --set, not the case file
  expect_bad_input(tiny + " --set \"Cell/fill height=0.1\"",
                   {"--set Cell/fill height=0.1", "outer cylinder height"}, scratch("o7"));
  // an existing run directory: refused, its files untouched
  const std::string out = scratch("existing");
  fs::create_directories(out);
  std::ofstream(out + "/precious.txt") << "keep me";
  const Result r = run(tiny + " --output " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--overwrite"), std::string::npos) << r.output;
  std::ifstream in(out + "/precious.txt");
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "keep me");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}), 1);
}

TEST(CellCli, UnsafeTimeStepRefusedWithTheNumbers) {
  // limit for the tiny case: 0.2 t_R = 1.255e-6 s (soft beads, E = 50 MPa)
  const Result over = run(tiny + " --set \"Time/time step=1.3e-6\" --output " + scratch("dt1"));
  EXPECT_EQ(over.code, 2) << over.output;
  EXPECT_NE(over.output.find("Rayleigh"), std::string::npos) << over.output;
  EXPECT_NE(over.output.find("time step"), std::string::npos) << over.output;
  // just under the limit: runs, stays finite (the watchdog would exit 3)
  const Result under = run(tiny + " --set \"Time/time step=1.24e-6\" --output " + scratch("dt2"));
  EXPECT_EQ(under.code, 0) << under.output;
}

TEST(CellCli, RestartIsBitIdentical) {
  const std::string a = scratch("straight"), b = scratch("restarted");
  expect_restart_bit_identical(tiny, a, b);
  // series.csv of the restarted run holds each time once
  std::ifstream in(b + "/series.csv");
  std::string line;
  std::getline(in, line);
  double last = -1;
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    EXPECT_GT(t, last);
    last = t;
  }
}

// The same with the air (issue #4): the checkpoint holds the air's past steps and the grains'
// fluid load; the air steps every 7 DEM steps, so the checkpoint (every 2000 steps) falls inside
// an air interval and the restarted run must resume the interval where it was.
TEST(CellCli, RestartWithAirIsBitIdentical) {
  const std::string air = "subsection Air\n  set cell size = 0.0007\n  set coupling interval = 7\n"
                          "  set smagorinsky constant = 0.17\nend\nsubsection Effects\n  set "
                          "enabled = gravity, vibration, grain contacts, walls, friction, air\nend";
  const std::string prm = write_case("air_restart", air);
  const std::string a = scratch("air_straight"), b = scratch("air_restarted");
  expect_restart_bit_identical(prm, a, b);
  std::size_t differ = 0;
  auto air_state = [](const std::string& dir) {
    Hdf5File f(dir + "/checkpoints/checkpoint_000000004000.h5", Hdf5File::Mode::read);
    std::vector<double> v = f.read_doubles("/air/pressure");
    for (const char* c : {"u0", "u1", "u2"}) {
      const auto u = f.read_doubles(std::string("/air/velocity/") + c);
      v.insert(v.end(), u.begin(), u.end());
    }
    return v;
  };
  const auto aa = air_state(a), ab = air_state(b);
  ASSERT_EQ(aa.size(), ab.size());
  ASSERT_GT(aa.size(), 0u);
  differ = 0;
  for (std::size_t k = 0; k < aa.size(); ++k) differ += aa[k] != ab[k];
  EXPECT_EQ(differ, 0u) << "the air pressure and velocity must continue bit for bit";
  // the air fields written after the checkpoint are replaced, the ParaView index lists each once
  std::ifstream x(b + "/air.xdmf");
  std::stringstream xs;
  xs << x.rdbuf();
  std::size_t n_files = 0;
  for (std::size_t pos = 0; (pos = xs.str().find("air_00000", pos)) != std::string::npos; ++pos)
    ++n_files;
  std::ifstream xa(a + "/air.xdmf");
  std::stringstream xas;
  xas << xa.rdbuf();
  EXPECT_EQ(xs.str(), xas.str()) << "air.xdmf of the restarted run differs (" << n_files << ")";
  // a checkpoint of a dry run cannot be continued with air (exit 2, names the file and /air)
  const std::string dry = scratch("dry_for_air");
  ASSERT_EQ(run(tiny + " --set \"Time/end time=0.002\" --output " + dry).code, 0);
  const Result bad = run("--restart " + dry +
                         " --set \"Effects/enabled=gravity, vibration, "
                         "grain contacts, walls, friction, air\" --set \"Time/end time=0.004\"");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("/air"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("checkpoint_"), std::string::npos) << bad.output;
}

TEST(CellCli, SigtermWritesCheckpointAndRestartFinishes) {
  const std::string out = scratch("signal");
  const std::string cmd =
      "timeout --preserve-status -s TERM 2 " + exe + " " + tiny +
      " --quiet --set \"Time/end time=10\" --set \"Output/checkpoint interval=0\" "
      "--output " +
      out + " > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 143);
  ASSERT_TRUE(fs::exists(out + "/checkpoints"));
  EXPECT_FALSE(fs::is_empty(out + "/checkpoints"));
  std::ifstream j(out + "/run.json");
  std::stringstream js;
  js << j.rdbuf();
  EXPECT_NE(js.str().find("interrupted"), std::string::npos);
  EXPECT_FALSE(final_positions(out).empty());
  const Result r = run("--restart " + out + " --set \"Time/end time=0.005\"");
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST(CellCli, WatchdogStopsAnUnstableRun) {
  // dt 20x the limit, insisted on: the bed blows up, the watchdog names grain and step, exit 3
  const std::string out = scratch("unstable");
  const Result r =
      run(tiny +
          " --set \"Time/time step=2.5e-5\" --set \"Time/accept unsafe time step=true\""
          " --set \"Time/settle time=0\" --set \"Time/end time=0.05\" --output " +
          out);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("grain"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("step"), std::string::npos) << r.output;
}

TEST(CellCli, GammaElevenStaysFiniteAndLosesNoGrain) {
  const std::string out = scratch("gamma11");
  const Result r =
      run(tiny +
          " --set Vibration/Gamma=11 --set \"Time/end time=0.25\""
          " --set \"Output/view interval=0\" --set \"Output/snapshot interval=0\" --output " +
          out);
  // 10 periods at 40.1 Hz; the watchdog checks finiteness, speed, overlap and lost grains
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream j(out + "/run.json");
  std::stringstream js;
  js << j.rdbuf();
  EXPECT_NE(js.str().find("\"status\": \"done\""), std::string::npos);
}

// Gamma in run.json follows a prescribed motion expression: z = 1 mm sin(2 pi 30 t) has
// Gamma = A w^2 / g = 3.6219 (g = 9.81), even when the run ends before the first peak.
TEST(CellCli, GammaOfAMotionExpression) {
  const std::string out = scratch("expression");
  const Result r = run(tiny + " --set \"Vibration/motion expression=0.001*sin(2*pi*30*t)\" --set " +
                       "\"Time/end time=0.001\" --output " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(out + "/run.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string j = ss.str();
  const auto at = j.find("\"Gamma\": ");
  ASSERT_NE(at, std::string::npos);
  const double gamma = std::stod(j.substr(at + 9));
  const double exact = 0.001 * std::pow(2 * M_PI * 30, 2) / 9.81;
  // sampling at 5 us over 0.1 s: peak error (w dt)^2 / 2 = 4e-7; the expression's second
  // derivative is a finite difference of relative accuracy ~1e-6
  airgrain::testing::report_measured("Gamma of a motion expression", gamma, exact, 1e-4 * exact,
                                     "peak |z''|/g sampled over the run");
  EXPECT_NEAR(gamma, exact, 1e-4 * exact);
}

TEST(CellCli, PrintParameters) {
  const Result r = run("--print-parameters");
  EXPECT_EQ(r.code, 0) << r.output;
  for (const char* w : {"solid fraction", "friction law", "Gamma", "accept unsafe time step"})
    EXPECT_NE(r.output.find(w), std::string::npos) << w;
}
