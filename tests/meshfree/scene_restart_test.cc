// Checkpoint and restart of the mesh-free chain scene (meshfree/scene_run.cc): a run stopped
// after 2 air steps and continued with --restart to 4 writes the same series and the same grain
// positions, bit for bit, as one run of 4 air steps (the DEM's state with its forces and contact
// histories, the cloud regenerated around the same grains, u, p and the BDF2 history are all
// restored); --restart of a directory without checkpoints exits with 2 and removes nothing.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "analysis/snapshot.h"

namespace fs = std::filesystem;

namespace {

int run(const std::string& args) {
  const int st = std::system(
      (std::string(AIRGRAIN_MESHFREE_EXE) + " " + args + " --quiet > /dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// the newest particle snapshot of a run directory
fs::path last_snapshot(const fs::path& dir) {
  fs::path best;
  for (const auto& e : fs::directory_iterator(dir / "snapshots"))
    if (e.path().filename().string().rfind("particles_", 0) == 0 &&
        (best.empty() || e.path().filename() > best.filename()))
      best = e.path();
  return best;
}

} // namespace

TEST(MeshfreeSceneRestart, ARestartedRunIsBitIdenticalToAnUninterruptedOne) {
  const std::string small_case =
      std::string(AIRGRAIN_SOURCE_DIR) + "/cases/meshfree_chain_scene_small.prm";
  const fs::path tmp = fs::temp_directory_path() / ("airgrain_mf_rs_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  const std::string common = " --set Assembly/grains=24 --set 'Assembly/grains per row=8'"
                             " --set 'Run/snapshot interval=2' --set 'Run/checkpoint interval=2'";
  ASSERT_EQ(run(small_case + common + " --set 'Run/max air steps=4' --output " +
                (tmp / "whole").string()),
            0);
  ASSERT_EQ(run(small_case + common + " --set 'Run/max air steps=2' --output " +
                (tmp / "split").string()),
            0);
  ASSERT_TRUE(fs::exists(tmp / "split/checkpoints/checkpoint_000000002.h5"));
  // no case file: the parameters come from the run directory; the budget is raised by --set
  ASSERT_EQ(run("--restart " + (tmp / "split").string() + " --set 'Run/max air steps=4'"), 0);
  const std::string whole = read(tmp / "whole/series.csv"), split = read(tmp / "split/series.csv");
  EXPECT_EQ(std::count(whole.begin(), whole.end(), '\n'), 5); // header and 4 air steps
  EXPECT_EQ(whole, split) << "the series of the restarted run differs";
  const auto a = airgrain::analysis::read_snapshot(last_snapshot(tmp / "whole").string());
  const auto b = airgrain::analysis::read_snapshot(last_snapshot(tmp / "split").string());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.time, b.time);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position[i].x, b.position[i].x) << i; // bit-identical, not merely close
    EXPECT_EQ(a.position[i].z, b.position[i].z) << i;
    EXPECT_EQ(a.velocity[i].z, b.velocity[i].z) << i;
  }
  EXPECT_NE(read(tmp / "split/run.json").find("\"restarted_from\""), std::string::npos);

  // bad input: a directory without checkpoints (exit 2, nothing removed), the study mode
  fs::remove_all(tmp / "split/checkpoints");
  const auto files_before = std::distance(fs::directory_iterator(tmp / "split/snapshots"), {});
  EXPECT_EQ(run("--restart " + (tmp / "split").string()), 2);
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp / "split/snapshots"), {}), files_before);
  EXPECT_TRUE(fs::exists(tmp / "split/run.json"));
  EXPECT_EQ(run(std::string(AIRGRAIN_SOURCE_DIR) + "/cases/meshfree_periodic_array.prm --restart " +
                (tmp / "whole").string()),
            2);
  fs::remove_all(tmp);
}
