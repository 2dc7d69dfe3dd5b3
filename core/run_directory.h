#pragma once
// The run directory (DESIGN.md §5): run.json, the effective parameters, series.csv, snapshots with
// an XDMF index, rendered views and checkpoints. An existing directory is never overwritten unless
// the user says --overwrite; a restart reuses its own directory.
#include <string>

namespace airgrain {

class RunDirectory {
public:
  enum class Policy { fresh, overwrite, restart };

  // Checks only: throws InputError when `path` exists and policy is fresh, or is missing on
  // restart.
  static void check_usable(const std::string& path, Policy policy);
  // Creates (or for overwrite, empties) the directory; call after all input is validated.
  RunDirectory(const std::string& path, Policy policy);

  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  // Creates a subdirectory and returns its path.
  std::string subdirectory(const std::string& name) const;

private:
  std::string path_;
};

// Writes `content` to `path` atomically: a temporary file beside it, flushed, then renamed.
void write_file_atomically(const std::string& path, const std::string& content);
// Renames `tmp` onto `path` after fsync (for files written by other APIs, e.g. HDF5).
void commit_file_atomically(const std::string& tmp, const std::string& path);

} // namespace airgrain
