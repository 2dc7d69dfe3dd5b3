#pragma once
// Exit codes shared by every airgrain executable (DESIGN.md §5).
namespace airgrain {
enum ExitCode : int {
  exit_done = 0,
  exit_failure = 1,
  exit_bad_input = 2,
  exit_numerical_instability = 3,
  exit_interrupted_sigint = 130,
  exit_interrupted_sigterm = 143,
};
} // namespace airgrain
