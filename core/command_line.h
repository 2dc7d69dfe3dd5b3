#pragma once
// The command line every airgrain executable shares (DESIGN.md §5):
//   airgrain-<tool> CASE.prm [--output DIR] [--set section/entry=value ...] [--restart DIR]
//                   [--overwrite] [--quiet] [--print-parameters]
#include <string>
#include <vector>

namespace airgrain {

struct CommandLine {
  std::string program;
  std::string case_file;
  std::string output_dir;
  std::string restart_dir;
  std::vector<std::string> overrides;
  bool overwrite = false;
  bool quiet = false;
  bool print_parameters = false;
  bool help = false;
};

// Throws InputError (file "command line") on unknown options or missing values.
CommandLine parse_command_line(int argc, const char* const* argv);

std::string command_line_usage(const std::string& program);

} // namespace airgrain
