// Fine against coarse over several packings (meshfree/fine_coarse_run.h, issue #7 item 6): with
// `packing seed = 1, 2` every packing is solved at every spacing, fine_coarse_summary.csv has one
// row per packing and spacing, and fine_coarse_seed_average.csv holds the mean, sample standard
// deviation, standard error and range of the mesh-free -dp/dx over each closure's, computed from
// exactly those rows; a seed outside the pattern is refused by the parameter file.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <deal.II/base/parameter_handler.h>
#include <gtest/gtest.h>

#include "meshfree/fine_coarse_run.h"
#include "tests/tool_run.h"

namespace fs = std::filesystem;
using namespace airgrain::meshfree;

namespace {
// column name -> values of a CSV written by SeriesCsv
std::map<std::string, std::vector<double>> read_columns(const fs::path& p) {
  std::stringstream in(airgrain::testing::read_text(p));
  std::string line, item;
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> cols;
  std::getline(in, line);
  std::stringstream header(line);
  while (std::getline(header, item, ',')) names.push_back(item);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    for (std::size_t i = 0; std::getline(row, item, ','); ++i)
      cols[names.at(i)].push_back(std::stod(item));
  }
  return cols;
}
} // namespace

TEST(FineCoarseSeeds, TwoPackingsGiveOneRowEachAndTheirAverage) {
  const fs::path dir =
      fs::temp_directory_path() / ("airgrain_fc_seeds_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  dealii::ParameterHandler prm;
  declare_fine_coarse(prm);
  prm.enter_subsection("Fine against coarse");
  prm.set("run", true);
  prm.set("solid fraction", 0.3);
  prm.set("minimum gap", 0.1);
  prm.set("packing seed", "1, 2");
  prm.set("nodes per diameter", "4");
  prm.leave_subsection();
  run_fine_coarse(prm, dir.string(), true);

  const auto summary = read_columns(dir / "fine_coarse_summary.csv");
  ASSERT_EQ(summary.at("packing_seed").size(), 2u);
  EXPECT_EQ(summary.at("packing_seed")[0], 1);
  EXPECT_EQ(summary.at("packing_seed")[1], 2);
  // two different packings: different flows
  EXPECT_NE(summary.at("superficial_velocity")[0], summary.at("superficial_velocity")[1]);
  const auto average = read_columns(dir / "fine_coarse_seed_average.csv");
  ASSERT_EQ(average.at("packings").size(), 1u);
  EXPECT_EQ(average.at("packings")[0], 2);
  for (const char* closure : {"ergun", "beetstra", "wen_yu"}) {
    const double r1 =
        summary.at("dp_dx_meshfree")[0] / summary.at(std::string("dp_dx_") + closure)[0];
    const double r2 =
        summary.at("dp_dx_meshfree")[1] / summary.at(std::string("dp_dx_") + closure)[1];
    const std::string p = std::string("meshfree_over_") + closure + "_";
    // the CSV's 10 significant digits bound the agreement
    EXPECT_NEAR(average.at(p + "mean")[0], (r1 + r2) / 2, 1e-8) << closure;
    EXPECT_NEAR(average.at(p + "std")[0], std::abs(r1 - r2) / std::sqrt(2.0), 1e-8) << closure;
    EXPECT_NEAR(average.at(p + "sem")[0], std::abs(r1 - r2) / 2, 1e-8) << closure;
    EXPECT_NEAR(average.at(p + "min")[0], std::min(r1, r2), 1e-8) << closure;
    EXPECT_NEAR(average.at(p + "max")[0], std::max(r1, r2), 1e-8) << closure;
  }
  EXPECT_TRUE(fs::exists(dir / "fine_coarse_seed_average.png"));
  EXPECT_TRUE(fs::exists(dir / "fine_coarse_drag.png"));
  // the per-grain table: 8 grains per packing
  EXPECT_EQ(read_columns(dir / "fine_coarse.csv").at("grain").size(), 16u);
  fs::remove_all(dir);
}

TEST(FineCoarseSeeds, ASeedOutsideThePatternIsRefused) {
  dealii::ParameterHandler prm;
  declare_fine_coarse(prm);
  prm.enter_subsection("Fine against coarse");
  EXPECT_THROW(prm.set("packing seed", "1, -2"),
               dealii::ParameterHandler::ExcValueDoesNotMatchPattern);
  EXPECT_THROW(prm.set("packing seed", "1, two"),
               dealii::ParameterHandler::ExcValueDoesNotMatchPattern);
  prm.leave_subsection();
}
