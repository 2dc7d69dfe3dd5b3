#pragma once
// Small helpers of the end-to-end tests that run an airgrain executable through std::system.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace airgrain::testing {

// Runs `command` through the shell; its exit code, or 128 + the signal that ended it (so that a
// crash is never read as exit 0).
inline int run_command(const std::string& command) {
  const int st = std::system(command.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

// Runs the executable `exe` with `args`, --quiet and its output discarded; as run_command.
inline int run_quietly(const std::string& exe, const std::string& args) {
  return run_command(exe + " " + args + " --quiet > /dev/null 2>&1");
}

// The whole text of a file ("" if it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace airgrain::testing
