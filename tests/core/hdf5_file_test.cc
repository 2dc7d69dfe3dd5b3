// Hdf5File: what is written is read back bit for bit (doubles, 64- and 32-bit integers, N x 3
// vectors, in nested groups, and scalar attributes); missing or mis-shaped data throws.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <unistd.h>

#include "core/hdf5_file.h"

using namespace airgrain;
namespace fs = std::filesystem;

namespace {
class Hdf5 : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("airgrain_core_hdf5_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "state.h5").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string path_;
};
} // namespace

TEST_F(Hdf5, DatasetsAndAttributesRoundTrip) {
  const std::vector<double> d{0.0, -1.5, 1e-300, 6.02214076e23,
                              std::numeric_limits<double>::denorm_min(), 1.0 / 3.0};
  const std::vector<std::int64_t> i64{0, -1, std::numeric_limits<std::int64_t>::max(),
                                      std::numeric_limits<std::int64_t>::min(), 1LL << 40};
  const std::vector<std::int32_t> i32{7, -7, std::numeric_limits<std::int32_t>::max(),
                                      std::numeric_limits<std::int32_t>::min()};
  const std::vector<Vec3> v{{1, 2, 3}, {-0.25, 1e-9, 4e9}, {0, 0, -0.0}};
  {
    Hdf5File f(path_, Hdf5File::Mode::create);
    EXPECT_EQ(f.path(), path_);
    f.write("/radius", d);
    f.write("/id", i64);
    f.write("/a/b/flags", i32); // groups /a and /a/b are created on the way
    f.write("/a/b/position", v);
    f.write("/a/c", d);
    f.write("top_level_without_slash", i32);
    f.write_attribute("time", 0.123456789012345678);
    f.write_attribute("step", std::int64_t(-9007199254740993LL)); // not representable as double
    f.write_attribute("version", std::string("airgrain 1.0 \"quoted\""));
    f.write_attribute("empty", std::string());
    f.write_attribute("time", 2.5); // rewriting an attribute replaces it
    f.flush();
  }
  Hdf5File f(path_, Hdf5File::Mode::read);
  EXPECT_TRUE(f.has("/radius"));
  EXPECT_TRUE(f.has("/a"));
  EXPECT_TRUE(f.has("/a/b/position"));
  EXPECT_FALSE(f.has("/a/b/velocity"));
  EXPECT_FALSE(f.has("/nothing"));

  const auto rd = f.read_doubles("/radius");
  ASSERT_EQ(rd.size(), d.size());
  for (std::size_t k = 0; k < d.size(); ++k) EXPECT_EQ(rd[k], d[k]) << k; // exact: same type
  EXPECT_EQ(f.read_doubles("/a/c"), d);
  EXPECT_EQ(f.read_int64("/id"), i64);
  EXPECT_EQ(f.read_int32("/a/b/flags"), i32);
  EXPECT_EQ(f.read_int32("top_level_without_slash"), i32);
  const auto rv = f.read_vec3("/a/b/position");
  ASSERT_EQ(rv.size(), v.size());
  for (std::size_t k = 0; k < v.size(); ++k)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(rv[k][c], v[k][c]) << k << " " << c;
  EXPECT_TRUE(std::signbit(rv[2].z)) << "-0.0 survives";

  EXPECT_EQ(f.read_attribute_double("time"), 2.5);
  EXPECT_EQ(f.read_attribute_int64("step"), -9007199254740993LL);
  EXPECT_EQ(f.read_attribute_string("version"), "airgrain 1.0 \"quoted\"");
  EXPECT_EQ(f.read_attribute_string("empty"), "");
}

TEST_F(Hdf5, IntegersConvertOnRead) {
  {
    Hdf5File f(path_, Hdf5File::Mode::create);
    f.write("/n", std::vector<std::int32_t>{-3, 5});
  }
  Hdf5File f(path_, Hdf5File::Mode::read);
  EXPECT_EQ(f.read_int64("/n"), (std::vector<std::int64_t>{-3, 5}));
}

TEST_F(Hdf5, EmptyDatasetsRoundTrip) {
  // A checkpoint of a bed without contacts writes empty history arrays.
  {
    Hdf5File f(path_, Hdf5File::Mode::create);
    f.write("/history/numbers", std::vector<double>{});
    f.write("/history/ids", std::vector<std::int64_t>{});
    f.write("/position", std::vector<Vec3>{});
  }
  Hdf5File f(path_, Hdf5File::Mode::read);
  EXPECT_TRUE(f.has("/history/numbers"));
  EXPECT_TRUE(f.read_doubles("/history/numbers").empty());
  EXPECT_TRUE(f.read_int64("/history/ids").empty());
  EXPECT_TRUE(f.read_vec3("/position").empty());
}

TEST_F(Hdf5, MissingDataThrows) {
  {
    Hdf5File f(path_, Hdf5File::Mode::create);
    f.write("/radius", std::vector<double>{1.0});
  }
  Hdf5File f(path_, Hdf5File::Mode::read);
  EXPECT_THROW(f.read_doubles("/mass"), std::runtime_error);
  EXPECT_THROW(f.read_int64("/a/b"), std::runtime_error);
  EXPECT_THROW(f.read_vec3("/position"), std::runtime_error);
  EXPECT_THROW(f.read_attribute_double("time"), std::runtime_error);
  EXPECT_THROW(f.read_attribute_int64("step"), std::runtime_error);
  EXPECT_THROW(f.read_attribute_string("version"), std::runtime_error);
}

TEST_F(Hdf5, ReadingWithTheWrongShapeThrows) {
  // An N x 3 dataset read as a list (or a list read as N x 3) is bad input, not a buffer overrun
  // or a silently wrong array: files from other runs or tools reach these readers.
  {
    Hdf5File f(path_, Hdf5File::Mode::create);
    f.write("/position", std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}});
    f.write("/radius", std::vector<double>{1, 2, 3, 4, 5, 6});
  }
  Hdf5File f(path_, Hdf5File::Mode::read);
  EXPECT_THROW(f.read_doubles("/position"), std::runtime_error);
  EXPECT_THROW(f.read_int64("/position"), std::runtime_error);
  EXPECT_THROW(f.read_vec3("/radius"), std::runtime_error);
  EXPECT_EQ(f.read_vec3("/position").size(), 2u);
}

TEST_F(Hdf5, WritingTheSameDatasetTwiceThrows) {
  Hdf5File f(path_, Hdf5File::Mode::create);
  f.write("/radius", std::vector<double>{1.0});
  EXPECT_THROW(f.write("/radius", std::vector<double>{2.0}), std::runtime_error);
}

TEST_F(Hdf5, OpeningAMissingOrForeignFileThrows) {
  EXPECT_THROW(Hdf5File((dir_ / "missing.h5").string(), Hdf5File::Mode::read), std::runtime_error);
  const std::string text = (dir_ / "text.h5").string();
  { std::FILE* f = std::fopen(text.c_str(), "w"); std::fputs("not hdf5", f); std::fclose(f); }
  EXPECT_THROW(Hdf5File(text, Hdf5File::Mode::read), std::runtime_error);
  EXPECT_THROW(Hdf5File((dir_ / "no" / "dir.h5").string(), Hdf5File::Mode::create),
               std::runtime_error);
}

TEST_F(Hdf5, CreateTruncatesAnExistingFile) {
  {
    Hdf5File f(path_, Hdf5File::Mode::create);
    f.write("/old", std::vector<double>{1.0});
  }
  { Hdf5File f(path_, Hdf5File::Mode::create); }
  Hdf5File f(path_, Hdf5File::Mode::read);
  EXPECT_FALSE(f.has("/old"));
}
