// Checkpoint and restart of the mesh-free chain scene (meshfree/scene_run.cc): a run stopped
// after 2 air steps and continued with --restart to 4 writes the same series and the same grain
// positions, bit for bit, as one run of 4 air steps (the DEM's state with its forces and contact
// histories, the cloud regenerated around the same grains, u, p, u' and the BDF2 history are all
// restored), with Navier-Stokes and with Stokes air (checked clouds); a checkpoint of another
// cloud, a directory without checkpoints and the study mode exit with 2 and change nothing.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/tool_run.h"

#include "analysis/snapshot.h"
#include "core/hdf5_file.h"

namespace fs = std::filesystem;

namespace {

using airgrain::testing::read_text;
int run(const std::string& a) {
  return airgrain::testing::run_quietly(AIRGRAIN_MESHFREE_EXE, a);
}
std::string read(const fs::path& p) {
  return read_text(p);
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

// the snapshot files of a run directory, by name
std::vector<std::string> snapshot_names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "snapshots"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<double> air_pressure(const fs::path& file) {
  airgrain::Hdf5File f(file.string(), airgrain::Hdf5File::Mode::read);
  return f.read_doubles("/pressure");
}

const std::string small_case =
    std::string(AIRGRAIN_SOURCE_DIR) + "/cases/meshfree_chain_scene_small.prm";
const std::string common = " --set Assembly/grains=24 --set 'Assembly/grains per row=8'"
                           " --set 'Run/snapshot interval=2' --set 'Run/checkpoint interval=2'";

// 4 air steps in one run against 2 + --restart to 4, with the given air model
void expect_bit_identical_restart(const fs::path& tmp, const std::string& model) {
  // Stokes: with the cloud check on (off by default), so that the restart of a checked scene is
  // tested
  const std::string air = " --set 'Air/model=" + model + "'" +
                          (model == "stokes" ? " --set 'Air/cloud check tries=4'" : "");
  ASSERT_EQ(run(small_case + common + air + " --set 'Run/max air steps=4' --output " +
                (tmp / "whole").string()),
            0);
  ASSERT_EQ(run(small_case + common + air + " --set 'Run/max air steps=2' --output " +
                (tmp / "split").string()),
            0);
  ASSERT_TRUE(fs::exists(tmp / "split/checkpoints/checkpoint_000000002.h5"));
  // no case file: the parameters come from the run directory; the budget is raised by --set
  ASSERT_EQ(run("--restart " + (tmp / "split").string() + " --set 'Run/max air steps=4'"), 0);
  const std::string whole = read(tmp / "whole/series.csv"), split = read(tmp / "split/series.csv");
  EXPECT_EQ(std::count(whole.begin(), whole.end(), '\n'), 5); // header and 4 air steps
  EXPECT_EQ(whole, split) << model << ": the series of the restarted run differs";
  // the same snapshot files, and the last ones equal bit for bit
  const auto names = snapshot_names(tmp / "whole");
  EXPECT_EQ(names, snapshot_names(tmp / "split")) << model;
  const auto a = airgrain::analysis::read_snapshot(last_snapshot(tmp / "whole").string());
  const auto b = airgrain::analysis::read_snapshot(last_snapshot(tmp / "split").string());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.time, b.time);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    differ += a.position[i].x != b.position[i].x || a.position[i].z != b.position[i].z ||
              a.velocity[i].x != b.velocity[i].x || a.velocity[i].z != b.velocity[i].z;
  EXPECT_EQ(differ, 0) << model << ": grains whose state is not bit-identical";
  std::string air_file;
  for (const auto& n : names)
    if (n.rfind("air_", 0) == 0) air_file = n;
  const auto pa = air_pressure(tmp / "whole/snapshots" / air_file);
  const auto pb = air_pressure(tmp / "split/snapshots" / air_file);
  ASSERT_EQ(pa.size(), pb.size());
  int p_differ = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) p_differ += pa[i] != pb[i];
  EXPECT_EQ(p_differ, 0) << model << ": air pressures not bit-identical in " << air_file;
  const std::string restarted = read(tmp / "split/run.json");
  EXPECT_NE(restarted.find("\"restarted_from\""), std::string::npos);
  // the wall per air step and the wall left to the end time are the restarted piece's rates:
  // 2 of the 4 air steps are its own
  EXPECT_NE(restarted.find("\"air_steps\": 4,"), std::string::npos);
  EXPECT_NE(restarted.find("\"air_steps_this_run\": 2,"), std::string::npos);
}

} // namespace

TEST(MeshfreeSceneRestart, ARestartedRunIsBitIdenticalToAnUninterruptedOne) {
  // Navier-Stokes (the default): its state includes the fine scales u' (Stokes has a subset);
  // Stokes (the small case's model): its clouds are checked (Air/cloud check tries), and the
  // restart builds the checkpoint's cloud from its seed, unchecked, without a cloud of its own
  for (const std::string model : {"navier stokes", "stokes"}) {
    const fs::path tmp =
        fs::temp_directory_path() / ("airgrain_mf_rs_" + std::to_string(::getpid()));
    fs::remove_all(tmp);
    expect_bit_identical_restart(tmp, model);
    if (model == "navier stokes") {
      // bad input (once): a checkpoint of another cloud (exit 2, parameters.prm and the
      // snapshots kept)
      const std::string before = read(tmp / "split/parameters.prm");
      const auto files_before = snapshot_names(tmp / "split");
      EXPECT_EQ(run("--restart " + (tmp / "split").string() +
                    " --set 'Air/nodes per diameter=8' --set 'Run/max air steps=6'"),
                2);
      EXPECT_EQ(read(tmp / "split/parameters.prm"), before);
      EXPECT_EQ(snapshot_names(tmp / "split"), files_before);
      // a directory without checkpoints, and the study mode
      fs::remove_all(tmp / "split/checkpoints");
      EXPECT_EQ(run("--restart " + (tmp / "split").string()), 2);
      EXPECT_EQ(snapshot_names(tmp / "split"), files_before);
      EXPECT_TRUE(fs::exists(tmp / "split/run.json"));
      EXPECT_EQ(run(std::string(AIRGRAIN_SOURCE_DIR) + "/cases/meshfree_periodic_array.prm" +
                    " --restart " + (tmp / "whole").string()),
                2);
    }
    fs::remove_all(tmp);
  }
}
