// series.csv: a header of named columns, one row per output; on restart the rows after the
// checkpoint time are dropped and the rows up to it (that one included) are kept.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "core/series_csv.h"

using namespace airgrain;
namespace fs = std::filesystem;

namespace {
class Series : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("airgrain_core_series_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "series.csv").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> lines() const {
    std::ifstream in(path_);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  }
  fs::path dir_;
  std::string path_;
};
double first_column(const std::string& line) { return std::strtod(line.c_str(), nullptr); }
} // namespace

TEST_F(Series, HeaderAndRows) {
  {
    SeriesCsv s(path_, {"time", "energy"});
    s.row({0.0, 1.5});
    s.row({1e-3, -2.25e-7});
  }
  const auto l = lines();
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0], "time,energy");
  EXPECT_EQ(l[1], "0,1.5");
  EXPECT_EQ(l[2], "0.001,-2.25e-07");
}

TEST_F(Series, RowsAreOnDiskBeforeTheWriterCloses) {
  // A run killed between outputs must leave every row written so far.
  SeriesCsv s(path_, {"time"});
  s.row({0.5});
  EXPECT_EQ(lines().size(), 2u);
}

TEST_F(Series, RestartKeepsRowsUpToTheCheckpointAndDropsLaterOnes) {
  {
    SeriesCsv s(path_, {"time", "x"});
    for (int k = 0; k <= 10; ++k) s.row({0.1 * k, double(k)});
  }
  {
    SeriesCsv s(path_, {"time", "x"}, /*append=*/true, /*keep_until_time=*/0.1 * 4);
    s.row({0.5, 50.0});
  }
  const auto l = lines();
  ASSERT_EQ(l.size(), 1u + 5u + 1u);
  EXPECT_EQ(l[0], "time,x");
  for (int k = 0; k <= 4; ++k) {
    char expected[64];
    std::snprintf(expected, sizeof expected, "%.10g,%d", 0.1 * k, k);
    EXPECT_EQ(l[1 + k], expected);
  }
  EXPECT_EQ(l[6], "0.5,50");
}

TEST_F(Series, RestartKeepsTheCheckpointRowWhenItsPrintedTimeRoundsUp) {
  // Times are printed with 10 significant digits, so the printed time of the row written at the
  // checkpoint can exceed the checkpoint time by up to 5e-10 relative (2/30 prints as
  // 0.06666666667). That row must stay: the continued run does not write it again.
  const double dt = 1.0 / 30.0;
  {
    SeriesCsv s(path_, {"time"});
    for (int k = 0; k <= 6; ++k) s.row({k * dt});
  }
  for (int keep = 0; keep <= 6; ++keep) {
    std::vector<std::string> before = lines();
    { SeriesCsv s(path_, {"time"}, true, keep * dt); }
    const auto l = lines();
    ASSERT_EQ(l.size(), std::size_t(keep) + 2) << "keep_until_time = " << keep * dt;
    for (int k = 0; k <= keep; ++k) EXPECT_EQ(l[1 + k], before[1 + k]);
    { // restore all rows for the next case
      SeriesCsv s(path_, {"time"});
      for (int k = 0; k <= 6; ++k) s.row({k * dt});
    }
  }
}

TEST_F(Series, RestartDropsARowOnlySlightlyLaterThanTheCheckpoint) {
  // The next output row is one output interval later; even an interval of 1e-6 relative to the
  // time must be dropped (the tolerance for printing is 5e-10 relative).
  {
    SeriesCsv s(path_, {"time"});
    s.row({1.0});
    s.row({1.0 + 1e-6});
  }
  { SeriesCsv s(path_, {"time"}, true, 1.0); }
  const auto l = lines();
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(first_column(l[1]), 1.0);
}

TEST_F(Series, AppendToAMissingFileStartsWithTheHeader) {
  { SeriesCsv s(path_, {"time", "y"}, true, 3.0); }
  const auto l = lines();
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0], "time,y");
}

TEST_F(Series, WithoutAppendAnOldFileIsReplaced) {
  {
    SeriesCsv s(path_, {"time"});
    s.row({1.0});
  }
  { SeriesCsv s(path_, {"time"}); }
  EXPECT_EQ(lines().size(), 1u);
}

TEST_F(Series, UnwritablePathThrows) {
  EXPECT_THROW(SeriesCsv((dir_ / "missing" / "series.csv").string(), {"time"}),
               std::runtime_error);
}
