// A study records a solve that fails and goes on (meshfree/study_failures.h, issue #7):
// - StudyFailures itself: a throwing solve is one CSV row (the message quoted as RFC 4180 wants),
//   the run's exit code says whether anything failed, bad input is not swallowed;
// - the accuracy study, end to end: at 6 nodes per diameter on the simple cubic array at
//   c = 0.343, order 3's steady Picard iteration at Re 5 does not converge (docs/meshfree.md §5b)
//   while order 2's does. The study writes both Stokes rows, order 2's Reynolds row and one
//   failure, and exits with 1;
// - fine against coarse with packings that cannot be made (two spheres with a 0.36 d gap do not
//   fit in the periodic cube at c = 0.3): every packing is a failure row, the seed average has
//   packings = 0, the pictures are still written, the exit code is 1.
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <deal.II/base/parameter_handler.h>
#include <gtest/gtest.h>

#include "core/exit_codes.h"
#include "core/input_error.h"
#include "meshfree/fine_coarse_run.h"
#include "meshfree/study_failures.h"
#include "tests/tool_run.h"

namespace fs = std::filesystem;
using namespace airgrain;
using namespace airgrain::meshfree;

namespace {
std::vector<std::string> lines_of(const fs::path& p) {
  std::stringstream in(airgrain::testing::read_text(p));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}
} // namespace

TEST(StudyFailures, AThrowingSolveIsOneRowAndTheStudyGoesOn) {
  const fs::path dir = fresh_directory("airgrain_study_failures");
  fs::create_directories(dir);
  const fs::path csv = dir / "failures.csv";
  {
    StudyFailures failures(csv.string(), {"order", "nodes_per_diameter"}, true);
    EXPECT_EQ(lines_of(csv), std::vector<std::string>{"order,nodes_per_diameter,stage,message"});
    int solved = 0;
    EXPECT_TRUE(failures.attempt({2, 6}, "stokes", [&] { ++solved; }));
    EXPECT_EQ(failures.finish(), exit_done);
    EXPECT_FALSE(failures.attempt({3, 6.5}, "reynolds", [] {
      throw std::runtime_error("did not converge, \"residual\" 1e3\nafter 60 iterations");
    }));
    EXPECT_TRUE(failures.attempt({4, 8}, "stokes", [&] { ++solved; }));
    EXPECT_EQ(solved, 2);
    EXPECT_EQ(failures.attempts(), 3u);
    EXPECT_EQ(failures.failures(), 1u);
    EXPECT_EQ(failures.finish(), exit_failure);
    // the row is on disk before the study ends
    const auto rows = lines_of(csv);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[1],
              "3,6.5,\"reynolds\",\"did not converge, \"\"residual\"\" 1e3 after 60 iterations\"");
    // bad input is the caller's to report (exit code 2), not a failed solve
    EXPECT_THROW(failures.attempt({5, 8}, "stokes",
                                  [] { throw InputError("case.prm", "order", "7", "2..4"); }),
                 InputError);
    EXPECT_EQ(failures.failures(), 1u);
  }
  EXPECT_EQ(lines_of(csv).size(), 2u);
  fs::remove_all(dir);
}

TEST(StudyFailures, TheAccuracyStudyKeepsWhatConvergedAndListsWhatDidNot) {
  const fs::path dir = fresh_directory("airgrain_study_failures_run");
  const std::string args = std::string(AIRGRAIN_SOURCE_DIR) +
                           "/cases/meshfree_finite_re_study.prm --output " + dir.string() +
                           " --set 'Periodic array/nodes per diameter=6'"
                           " --set 'Periodic array/stencil orders=2, 3'";
  EXPECT_EQ(airgrain::testing::run_quietly(AIRGRAIN_MESHFREE_EXE, args), exit_failure);
  // both Stokes solves, order 2's Reynolds solve
  const auto study = lines_of(dir / "study.csv");
  ASSERT_EQ(study.size(), 3u);
  EXPECT_EQ(study[1].substr(0, 12), "0.343,6,2,31");
  EXPECT_EQ(study[2].substr(0, 12), "0.343,6,3,31");
  const auto reynolds = lines_of(dir / "study_reynolds.csv");
  ASSERT_EQ(reynolds.size(), 2u);
  EXPECT_EQ(reynolds[1].substr(0, 10), "0.343,6,2,");
  const auto failed = lines_of(dir / "failures.csv");
  ASSERT_EQ(failed.size(), 2u);
  EXPECT_EQ(failed[1], "3,6,\"reynolds\",\"steady flow: Picard iterations did not converge\"");
  for (const char* png : {"study_error.png", "study_cost.png", "study_reynolds.png"})
    EXPECT_TRUE(fs::exists(dir / png)) << png;
  fs::remove_all(dir);
}

TEST(StudyFailures, FineAgainstCoarseWritesItsTablesWhenNoPackingCanBeMade) {
  const fs::path dir = fresh_directory("airgrain_fc_failures");
  fs::create_directories(dir);
  dealii::ParameterHandler prm;
  declare_fine_coarse(prm);
  prm.enter_subsection("Fine against coarse");
  prm.set("run", true);
  prm.set("grains", "2");
  prm.set("solid fraction", 0.3);
  // the periodic cube's edge is L = 1.52 d: two centres 1.36 d apart do not fit, no two points
  // of it are further than L sqrt(3) / 2 = 1.31 d apart (minimum image)
  prm.set("minimum gap", 0.36);
  prm.set("packing seed", "1, 2");
  prm.set("nodes per diameter", "2, 3");
  prm.leave_subsection();
  EXPECT_EQ(run_fine_coarse(prm, dir.string(), true), exit_failure);
  const auto failed = lines_of(dir / "failures.csv");
  ASSERT_EQ(failed.size(), 5u);
  EXPECT_EQ(failed[0], "packing_seed,nodes_per_diameter,stage,message");
  EXPECT_EQ(failed[1].rfind("1,2,\"stokes\",\"random packing: overlaps left", 0), 0u) << failed[1];
  EXPECT_EQ(failed[4].substr(0, 4), "2,3,");
  EXPECT_EQ(lines_of(dir / "fine_coarse_summary.csv").size(), 1u); // the header
  const auto average = lines_of(dir / "fine_coarse_seed_average.csv");
  ASSERT_EQ(average.size(), 3u);
  EXPECT_EQ(average[1].substr(0, 8), "2,0,nan,");
  EXPECT_EQ(average[2].substr(0, 8), "3,0,nan,");
  EXPECT_TRUE(fs::exists(dir / "fine_coarse_drag.png"));
  EXPECT_TRUE(fs::exists(dir / "fine_coarse_seed_average.png"));
  fs::remove_all(dir);
}
