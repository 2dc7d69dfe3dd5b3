// RunDirectory (DESIGN.md §5): an existing run directory is never overwritten silently; --overwrite
// empties it; --restart needs it; files are written atomically (temporary beside, then rename).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "core/input_error.h"
#include "core/run_directory.h"

using namespace airgrain;
namespace fs = std::filesystem;
using Policy = RunDirectory::Policy;

namespace {
class RunDir : public ::testing::Test {
protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() /
            ("airgrain_core_rundir_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base_);
    fs::create_directories(base_);
    run_ = (base_ / "run").string();
  }
  void TearDown() override { fs::remove_all(base_); }
  fs::path base_;
  std::string run_;
};

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}
void put(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }
} // namespace

TEST_F(RunDir, FreshCreatesTheDirectoryAndItsSubdirectories) {
  RunDirectory d(run_ + "/nested", Policy::fresh);
  EXPECT_TRUE(fs::is_directory(run_ + "/nested"));
  EXPECT_EQ(d.path(), run_ + "/nested");
  EXPECT_EQ(d.file("run.json"), run_ + "/nested/run.json");
  const std::string s = d.subdirectory("checkpoints");
  EXPECT_EQ(s, run_ + "/nested/checkpoints");
  EXPECT_TRUE(fs::is_directory(s));
  EXPECT_EQ(d.subdirectory("checkpoints"), s) << "an existing subdirectory is reused";
}

TEST_F(RunDir, FreshRefusesAnExistingDirectoryAndLeavesItsFiles) {
  fs::create_directories(run_ + "/snapshots");
  put(run_ + "/series.csv", "time\n0\n");
  put(run_ + "/snapshots/a.h5", "data");
  for (int k = 0; k < 2; ++k) {
    try {
      if (k == 0) RunDirectory::check_usable(run_, Policy::fresh);
      else RunDirectory d(run_, Policy::fresh);
      FAIL() << "an existing directory was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.entry(), "--output");
      EXPECT_EQ(e.value(), run_);
      EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(slurp(run_ + "/series.csv"), "time\n0\n");
  EXPECT_EQ(slurp(run_ + "/snapshots/a.h5"), "data");
}

TEST_F(RunDir, FreshRefusesAnExistingFileToo) {
  put(run_, "not a directory");
  EXPECT_THROW(RunDirectory::check_usable(run_, Policy::fresh), InputError);
  EXPECT_EQ(slurp(run_), "not a directory");
}

TEST_F(RunDir, EmptyPathIsRefused) {
  for (Policy p : {Policy::fresh, Policy::overwrite, Policy::restart})
    EXPECT_THROW(RunDirectory::check_usable("", p), InputError);
}

TEST_F(RunDir, OverwriteEmptiesAnExistingDirectory) {
  fs::create_directories(run_ + "/snapshots/deep");
  put(run_ + "/series.csv", "old");
  put(run_ + "/snapshots/deep/a.h5", "old");
  put(base_ / "beside.txt", "keep");
  RunDirectory d(run_, Policy::overwrite);
  EXPECT_TRUE(fs::is_directory(run_));
  EXPECT_TRUE(fs::is_empty(run_));
  EXPECT_EQ(slurp((base_ / "beside.txt").string()), "keep") << "only the run directory is emptied";
}

TEST_F(RunDir, OverwriteCreatesAMissingDirectory) {
  RunDirectory d(run_, Policy::overwrite);
  EXPECT_TRUE(fs::is_directory(run_));
}

TEST_F(RunDir, OverwriteRefusesAFile) {
  put(run_, "a file");
  EXPECT_THROW(RunDirectory(run_, Policy::overwrite), InputError);
  EXPECT_EQ(slurp(run_), "a file");
}

TEST_F(RunDir, RestartRequiresTheDirectoryAndKeepsItsFiles) {
  try {
    RunDirectory::check_usable(run_, Policy::restart);
    FAIL() << "a missing directory was accepted for restart";
  } catch (const InputError& e) {
    EXPECT_EQ(e.entry(), "--restart");
    EXPECT_EQ(e.value(), run_);
  }
  EXPECT_FALSE(fs::exists(run_)) << "the check creates nothing";
  fs::create_directories(run_ + "/checkpoints");
  put(run_ + "/checkpoints/checkpoint_000000000010.h5", "state");
  RunDirectory d(run_, Policy::restart);
  EXPECT_EQ(slurp(run_ + "/checkpoints/checkpoint_000000000010.h5"), "state");
}

TEST_F(RunDir, WriteFileAtomicallyReplacesContentAndLeavesNoTemporary) {
  const std::string p = (base_ / "run.json").string();
  write_file_atomically(p, "first");
  EXPECT_EQ(slurp(p), "first");
  write_file_atomically(p, std::string("second\0binary", 13));
  EXPECT_EQ(slurp(p), std::string("second\0binary", 13));
  write_file_atomically(p, "");
  EXPECT_EQ(slurp(p), "");
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(base_)) {
    (void)e;
    ++n;
  }
  EXPECT_EQ(n, 1u) << "nothing but the file itself";
}

TEST_F(RunDir, WriteFileAtomicallyIntoAMissingDirectoryThrowsAndKeepsNothing) {
  const std::string p = (base_ / "missing" / "run.json").string();
  EXPECT_THROW(write_file_atomically(p, "x"), std::runtime_error);
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(RunDir, CommitFileAtomicallyRenamesOntoTheTarget) {
  const std::string p = (base_ / "checkpoint.h5").string();
  put(p, "old state");
  put(p + ".tmp", "new state");
  commit_file_atomically(p + ".tmp", p);
  EXPECT_EQ(slurp(p), "new state");
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  EXPECT_THROW(commit_file_atomically(p + ".tmp", p), std::runtime_error)
      << "a missing temporary is an error, not a silent no-op";
  EXPECT_EQ(slurp(p), "new state");
}
