#pragma once
// Reading what the simulators leave in a run directory (DESIGN.md §5) for the analyses:
// RUN_DIR/run.json (its presence marks a run directory), series.csv (a header of column names,
// first column `time`), snapshots/particles_NNNNNN.h5 and views/*.png. Every problem is an
// InputError naming the file, the entry and what is allowed.
#include <string>
#include <vector>

namespace airgrain::analysis {

struct RunInput {
  std::string directory;
  std::vector<std::string> snapshots; // sorted by name (= by time)
  std::string series;                 // empty when the run has no series.csv
  std::vector<std::string> views;     // sorted by name (= by time)
};

// Throws InputError when `path` is not a directory or holds no run.json.
RunInput open_run_directory(const std::string& path);
bool is_directory(const std::string& path);

struct SeriesTable {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values; // [column][row]
  std::size_t rows() const { return values.empty() ? 0 : values[0].size(); }
  // Throws InputError naming the column and the columns there are.
  const std::vector<double>& column(const std::string& name) const;
  bool has(const std::string& name) const;
};

// Throws InputError on a missing file, a missing header, no data rows, a row of the wrong length
// or a cell that is not a number.
SeriesTable read_series_csv(const std::string& path);

// Entries of the effective parameter file RUN_DIR/parameters.prm ("set NAME = VALUE" lines, the
// deal.II format), by entry name; empty when the file is absent.
std::vector<std::pair<std::string, std::string>> read_effective_parameters(const std::string& dir);
// The value of an entry (the last one of that name), or `fallback`.
std::string parameter_value(const std::vector<std::pair<std::string, std::string>>& p,
                            const std::string& name, const std::string& fallback);

// The uniform sample spacing of a time column; throws InputError (naming `path`) unless the time
// increases with steps equal within 1 %.
double uniform_time_step(const std::vector<double>& time, const std::string& path);

} // namespace airgrain::analysis
