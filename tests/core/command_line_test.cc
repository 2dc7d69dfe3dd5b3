// parse_command_line: every option of DESIGN.md §5, and bad command lines become InputError naming
// the option (file "command line") so executables exit 2.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/command_line.h"
#include "core/input_error.h"

using namespace airgrain;

namespace {
CommandLine parse(std::vector<std::string> args) {
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return parse_command_line(int(argv.size()), argv.data());
}

InputError parse_error(std::vector<std::string> args) {
  try {
    parse(std::move(args));
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "", "", "");
}
} // namespace

TEST(CommandLine, DefaultsWithOnlyACaseFile) {
  const CommandLine cl = parse({"airgrain-cell", "case.prm"});
  EXPECT_EQ(cl.program, "airgrain-cell");
  EXPECT_EQ(cl.case_file, "case.prm");
  EXPECT_TRUE(cl.output_dir.empty());
  EXPECT_TRUE(cl.restart_dir.empty());
  EXPECT_TRUE(cl.overrides.empty());
  EXPECT_FALSE(cl.overwrite);
  EXPECT_FALSE(cl.quiet);
  EXPECT_FALSE(cl.print_parameters);
  EXPECT_FALSE(cl.help);
}

TEST(CommandLine, AllLongOptions) {
  const CommandLine cl =
      parse({"airgrain-cell", "--output", "runs/a", "case.prm", "--set", "cell/frequency=30",
             "--set", "cell/gamma=3", "--restart", "runs/b", "--overwrite", "--quiet",
             "--print-parameters", "--help"});
  EXPECT_EQ(cl.case_file, "case.prm");
  EXPECT_EQ(cl.output_dir, "runs/a");
  EXPECT_EQ(cl.restart_dir, "runs/b");
  ASSERT_EQ(cl.overrides.size(), 2u);
  EXPECT_EQ(cl.overrides[0], "cell/frequency=30"); // order kept: later --set wins
  EXPECT_EQ(cl.overrides[1], "cell/gamma=3");
  EXPECT_TRUE(cl.overwrite);
  EXPECT_TRUE(cl.quiet);
  EXPECT_TRUE(cl.print_parameters);
  EXPECT_TRUE(cl.help);
}

TEST(CommandLine, ShortOptions) {
  const CommandLine cl = parse({"x", "-o", "out", "-q", "-h"});
  EXPECT_EQ(cl.output_dir, "out");
  EXPECT_TRUE(cl.quiet);
  EXPECT_TRUE(cl.help);
  EXPECT_TRUE(cl.case_file.empty());
}

TEST(CommandLine, ValueMayLookLikeAnything) {
  // The argument after --output is its value even when it starts with '-'.
  const CommandLine cl = parse({"x", "--output", "-weird", "case.prm"});
  EXPECT_EQ(cl.output_dir, "-weird");
  EXPECT_EQ(cl.case_file, "case.prm");
}

TEST(CommandLine, MissingValuesAreInputErrors) {
  for (const std::string opt : {"--output", "-o", "--set", "--restart"}) {
    const InputError e = parse_error({"x", "case.prm", opt});
    EXPECT_EQ(e.file(), "command line") << opt;
    EXPECT_EQ(e.entry(), opt);
    EXPECT_NE(std::string(e.what()).find(opt), std::string::npos) << e.what();
  }
}

TEST(CommandLine, UnknownOptionIsInputError) {
  const InputError e = parse_error({"x", "case.prm", "--frobnicate"});
  EXPECT_EQ(e.file(), "command line");
  EXPECT_EQ(e.value(), "--frobnicate");
  EXPECT_NE(std::string(e.what()).find("--frobnicate"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("--output"), std::string::npos) << "lists what is allowed";
}

TEST(CommandLine, TwoCaseFilesAreAnError) {
  const InputError e = parse_error({"x", "a.prm", "b.prm"});
  EXPECT_EQ(e.value(), "b.prm");
  EXPECT_NE(std::string(e.what()).find("b.prm"), std::string::npos);
}

TEST(CommandLine, UsageNamesEveryOptionAndTheExitCodes) {
  const std::string u = command_line_usage("airgrain-cell");
  for (const char* s : {"airgrain-cell", "--output", "--set", "--restart", "--overwrite", "--quiet",
                        "--print-parameters", "130"})
    EXPECT_NE(u.find(s), std::string::npos) << s;
}
