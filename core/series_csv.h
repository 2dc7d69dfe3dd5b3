#pragma once
// series.csv: one row per output interval, a header of named columns with units.
#include <cstdio>
#include <string>
#include <vector>

namespace airgrain {

class SeriesCsv {
public:
  // On restart, rows whose first column (time) exceeds `keep_until_time` are dropped, so that the
  // continued run appends exactly where the checkpoint was taken.
  SeriesCsv(const std::string& path, const std::vector<std::string>& columns, bool append = false,
            double keep_until_time = 0.0);
  ~SeriesCsv();
  SeriesCsv(const SeriesCsv&) = delete;
  SeriesCsv& operator=(const SeriesCsv&) = delete;
  void row(const std::vector<double>& values);

private:
  FILE* file_ = nullptr;
  std::size_t n_columns_;
};

} // namespace airgrain
