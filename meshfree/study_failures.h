#pragma once
// A study's failed solves (issue #7). The accuracy study on the sphere array and the
// fine-against-coarse packings are sweeps of independent solves (spacings, stencil orders,
// packings). A solve that throws (a Krylov or Picard iteration that does not converge, a singular
// or too large matrix, a packing that does not separate) is recorded and the sweep goes on:
// - failures.csv in the run directory has one row per failed solve: where it was in the sweep
//   (the study's coordinates), the stage (e.g. "stokes", "reynolds"), the solver's message;
//   its header is written at the start, so an empty table says that nothing failed;
// - the study's tables, averages and plots hold the solves that succeeded;
// - the run ends with a summary on stderr and exit code 1 when anything failed (as `make -k`:
//   everything that could be done is written, and a script still learns that something was not).
// Bad input (InputError) is not a failed solve: it propagates (exit code 2).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "core/input_error.h"

namespace airgrain::meshfree {

class StudyFailures {
public:
  // path: the CSV; coordinates: the names of the sweep's coordinates (CSV columns before "stage"
  // and "message"); quiet: no warning on stderr as a solve fails (the summary is still printed)
  StudyFailures(const std::string& path, std::vector<std::string> coordinates, bool quiet);
  ~StudyFailures();
  StudyFailures(const StudyFailures&) = delete;
  StudyFailures& operator=(const StudyFailures&) = delete;

  // Runs solve(); true if it returned. If it throws a std::exception other than InputError, the
  // failure is recorded at `at` (one value per coordinate) and attempt returns false.
  template <class Solve>
  bool attempt(const std::vector<double>& at, const std::string& stage, Solve&& solve) {
    ++attempts_;
    try {
      solve();
      return true;
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      record(at, stage, e.what());
      return false;
    }
  }

  unsigned attempts() const { return attempts_; }
  unsigned failures() const { return failures_; }
  // Prints "k of n solves failed (failures.csv)" to stderr when k > 0, and returns the run's exit
  // code: exit_done when nothing failed, else exit_failure.
  int finish() const;

private:
  void record(const std::vector<double>& at, const std::string& stage, const std::string& message);

  std::string path_;
  std::vector<std::string> coordinates_;
  bool quiet_;
  std::FILE* file_ = nullptr;
  unsigned attempts_ = 0, failures_ = 0;
};

} // namespace airgrain::meshfree
