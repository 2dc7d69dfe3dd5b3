// parse_parameters (DESIGN.md §5): .prm and .json files through deal.II's ParameterHandler, then
// --set overrides; every problem is an InputError naming the file (or "--set"), the entry and the
// value, so an executable stops with exit code 2 before the run starts.
#include <gtest/gtest.h>

#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "core/input_error.h"
#include "core/parameters.h"

using namespace airgrain;
using dealii::ParameterHandler;
namespace fs = std::filesystem;
namespace Patterns = dealii::Patterns;

namespace {
class Parameters : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("airgrain_core_parameters_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    declare(prm_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void declare(ParameterHandler& prm) {
    prm.declare_entry("name", "unnamed", Patterns::Anything(), "case name");
    prm.enter_subsection("cell");
    prm.declare_entry("frequency", "30", Patterns::Double(0, 1000), "vibration frequency in Hz");
    prm.declare_entry("particles", "100", Patterns::Integer(1, 100000), "number of grains");
    prm.enter_subsection("wall");
    prm.declare_entry("method", "moving walls", Patterns::Selection("moving walls|cell frame"),
                      "how the vibration is applied");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

  // The InputError parse_parameters throws; fails the test when it throws nothing.
  InputError error(const std::string& file, const std::vector<std::string>& overrides = {}) {
    try {
      parse_parameters(prm_, file, overrides);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError for '" << file << "'";
    return InputError("", "", "", "");
  }

  double frequency() {
    prm_.enter_subsection("cell");
    const double f = prm_.get_double("frequency");
    prm_.leave_subsection();
    return f;
  }

  fs::path dir_;
  ParameterHandler prm_;
};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
} // namespace

TEST_F(Parameters, DeclaredEntriesParse) {
  const std::string f = write("case.prm", "set name = shaker\n"
                                          "subsection cell\n"
                                          "  set frequency = 42.5\n"
                                          "  set particles = 2000\n"
                                          "  subsection wall\n"
                                          "    set method = cell frame\n"
                                          "  end\n"
                                          "end\n");
  parse_parameters(prm_, f, {});
  EXPECT_EQ(prm_.get("name"), "shaker");
  prm_.enter_subsection("cell");
  EXPECT_EQ(prm_.get_double("frequency"), 42.5);
  EXPECT_EQ(prm_.get_integer("particles"), 2000);
  prm_.enter_subsection("wall");
  EXPECT_EQ(prm_.get("method"), "cell frame");
  prm_.leave_subsection();
  prm_.leave_subsection();
}

TEST_F(Parameters, EmptyFileNameMeansDefaults) {
  parse_parameters(prm_, "", {});
  EXPECT_EQ(frequency(), 30.0);
}

TEST_F(Parameters, UnknownEntryNamesFileEntryAndValue) {
  const std::string f = write("case.prm", "subsection cell\n  set frequenzy = 31.5\nend\n");
  const std::string m = error(f).what();
  EXPECT_TRUE(contains(m, f)) << m;
  EXPECT_TRUE(contains(m, "frequenzy")) << m;
  EXPECT_TRUE(contains(m, "31.5")) << m;
}

TEST_F(Parameters, UnknownSubsectionNamesIt) {
  const std::string f = write("case.prm", "subsection celll\n  set frequency = 3\nend\n");
  const std::string m = error(f).what();
  EXPECT_TRUE(contains(m, f)) << m;
  EXPECT_TRUE(contains(m, "celll")) << m;
}

TEST_F(Parameters, ValueOutOfRangeNamesFileEntryValueAndPattern) {
  const std::string f = write("case.prm", "subsection cell\n  set frequency = 2000\nend\n");
  const std::string m = error(f).what();
  EXPECT_TRUE(contains(m, f)) << m;
  EXPECT_TRUE(contains(m, "frequency")) << m;
  EXPECT_TRUE(contains(m, "2000")) << m;
  EXPECT_TRUE(contains(m, "1000")) << "the allowed range: " << m;
}

TEST_F(Parameters, SelectionOutsideItsChoices) {
  const std::string f =
      write("case.prm", "subsection cell\n subsection wall\n  set method = shaking\n end\nend\n");
  const std::string m = error(f).what();
  EXPECT_TRUE(contains(m, "method")) << m;
  EXPECT_TRUE(contains(m, "shaking")) << m;
  EXPECT_TRUE(contains(m, "cell frame")) << m;
}

TEST_F(Parameters, UnbalancedSubsectionIsAnError) {
  const std::string f = write("case.prm", "subsection cell\n  set frequency = 2\n");
  EXPECT_TRUE(contains(error(f).what(), f));
}

TEST_F(Parameters, MissingFile) {
  const std::string f = (dir_ / "nonexistent.prm").string();
  const InputError e = error(f);
  EXPECT_EQ(e.file(), f);
  EXPECT_TRUE(contains(e.what(), f)) << e.what();
}

TEST_F(Parameters, DirectoryIsNotAParameterFile) {
  fs::create_directories(dir_ / "case.prm");
  EXPECT_TRUE(contains(error((dir_ / "case.prm").string()).what(), "case.prm"));
}

TEST_F(Parameters, WrongExtension) {
  const std::string f = write("case.txt", "set name = x\n");
  const InputError e = error(f);
  EXPECT_TRUE(contains(e.what(), f)) << e.what();
  EXPECT_EQ(e.value(), ".txt");
  EXPECT_TRUE(contains(e.what(), ".prm")) << "names what is allowed: " << e.what();
}

TEST_F(Parameters, SetOverridesTheFile) {
  const std::string f = write("case.prm", "subsection cell\n  set frequency = 42\nend\n");
  parse_parameters(prm_, f, {"cell/frequency=55.5", "cell/wall/method=cell frame", "name=a=b"});
  EXPECT_EQ(frequency(), 55.5);
  prm_.enter_subsection("cell");
  prm_.enter_subsection("wall");
  EXPECT_EQ(prm_.get("method"), "cell frame");
  prm_.leave_subsection();
  prm_.leave_subsection();
  EXPECT_EQ(prm_.get("name"), "a=b") << "only the first '=' separates entry and value";
}

TEST_F(Parameters, LaterSetWins) {
  parse_parameters(prm_, "", {"cell/frequency=10", "cell/frequency=20"});
  EXPECT_EQ(frequency(), 20.0);
}

TEST_F(Parameters, MalformedSet) {
  for (const std::string o : {"cell/frequency", "=5"}) {
    const InputError e = error("", {o});
    EXPECT_EQ(e.file(), "--set");
    EXPECT_TRUE(contains(e.what(), "--set")) << e.what();
    EXPECT_TRUE(contains(e.what(), o)) << e.what();
  }
}

TEST_F(Parameters, SetOfUnknownEntry) {
  const InputError e = error("", {"cell/frequenzy=31.5"});
  const std::string m = e.what();
  EXPECT_TRUE(contains(m, "--set")) << m;
  EXPECT_TRUE(contains(m, "cell/frequenzy")) << m;
  EXPECT_TRUE(contains(m, "31.5")) << m;
  EXPECT_EQ(e.entry(), "cell/frequenzy");
  EXPECT_EQ(e.value(), "31.5");
}

TEST_F(Parameters, SetInUnknownSubsection) {
  const std::string m = error("", {"nosuch/frequency=3"}).what();
  EXPECT_TRUE(contains(m, "nosuch/frequency")) << m;
}

TEST_F(Parameters, SetValueNotMatchingThePattern) {
  for (const std::string v : {"abc", "-1", "1e4"}) {
    const InputError e = error("", {"cell/frequency=" + v});
    const std::string m = e.what();
    EXPECT_TRUE(contains(m, "--set")) << m;
    EXPECT_TRUE(contains(m, "cell/frequency")) << m;
    EXPECT_TRUE(contains(m, "'" + v + "'")) << m;
    EXPECT_TRUE(contains(m, "1000")) << "the allowed range: " << m;
  }
  EXPECT_EQ(frequency(), 30.0) << "a rejected value is not stored";
}

TEST_F(Parameters, FailedSetLeavesTheHandlerAtTopLevel) {
  // A failure inside nested subsections must leave them again, or every later get() would look
  // in the wrong subsection.
  error("", {"cell/wall/nope=1"});
  EXPECT_EQ(prm_.get("name"), "unnamed");
  EXPECT_EQ(frequency(), 30.0);
}

TEST_F(Parameters, HandWrittenJsonParses) {
  const std::string f = write(
      "case.json",
      R"({"name": "shaker", "cell": {"frequency": "44", "wall": {"method": "cell frame"}}})");
  parse_parameters(prm_, f, {});
  EXPECT_EQ(prm_.get("name"), "shaker");
  EXPECT_EQ(frequency(), 44.0);
}

TEST_F(Parameters, EffectiveParametersRoundTripAsJsonAndPrm) {
  parse_parameters(prm_, "", {"cell/frequency=12.25", "cell/particles=7", "name=round trip"});
  const std::string json = write("effective.json", parameters_as_json(prm_));
  const std::string prmtext = write("effective.prm", parameters_as_prm(prm_));
  for (const std::string& f : {json, prmtext}) {
    ParameterHandler fresh;
    declare(fresh);
    parse_parameters(fresh, f, {});
    EXPECT_EQ(fresh.get("name"), "round trip") << f;
    fresh.enter_subsection("cell");
    EXPECT_EQ(fresh.get_double("frequency"), 12.25) << f;
    EXPECT_EQ(fresh.get_integer("particles"), 7) << f;
    fresh.leave_subsection();
  }
}

TEST_F(Parameters, JsonValueOutOfRange) {
  const std::string f = write("case.json", R"({"cell": {"frequency": "4400"}})");
  const std::string m = error(f).what();
  EXPECT_TRUE(contains(m, f)) << m;
  EXPECT_TRUE(contains(m, "4400")) << m;
}

TEST_F(Parameters, JsonUnknownEntry) {
  const std::string f = write("case.json", R"({"cell": {"frequenzy": "44"}})");
  const std::string m = error(f).what();
  EXPECT_TRUE(contains(m, f)) << m;
  EXPECT_TRUE(contains(m, "frequenzy")) << m;
}

TEST_F(Parameters, MalformedJson) {
  const std::string f = write("case.json", R"({"cell": {"frequency": )");
  EXPECT_TRUE(contains(error(f).what(), f));
}

TEST_F(Parameters, DocumentationListsEntriesDefaultsRangesAndMeaning) {
  std::ostringstream os;
  print_parameter_documentation(prm_, os);
  const std::string d = os.str();
  // Default 30, range [0, 1000], meaning; "cell frame" is only among the allowed values.
  for (const char* s : {"frequency", "= 30", "1000", "vibration frequency in Hz", "method",
                        "moving walls", "cell frame", "subsection wall"})
    EXPECT_TRUE(contains(d, s)) << s << " missing in\n" << d;
}

TEST(InputErrorMessage, NamesFileEntryValueAndAllowed) {
  try {
    reject_parameter("case.prm", "cell/gamma", "-2", "a positive number");
    FAIL() << "reject_parameter returned";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "case.prm");
    EXPECT_EQ(e.entry(), "cell/gamma");
    EXPECT_EQ(e.value(), "-2");
    EXPECT_EQ(e.allowed(), "a positive number");
    EXPECT_STREQ(e.what(),
                 "bad input in 'case.prm': entry 'cell/gamma' has value '-2'; allowed: a positive "
                 "number");
  }
  const InputError m = InputError::from_message("f.prm", "Line <3>: oops");
  EXPECT_STREQ(m.what(), "bad input in 'f.prm': Line <3>: oops");
  EXPECT_EQ(m.file(), "f.prm");
}
