#include "core/series_csv.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace airgrain {

SeriesCsv::SeriesCsv(const std::string& path, const std::vector<std::string>& columns, bool append,
                     double keep_until_time)
    : n_columns_(columns.size()) {
  std::string kept;
  if (append) {
    // Rows print their time with %.10g (see row()); compare with the checkpoint time rounded the
    // same way, or the row written at the checkpoint itself may print larger and be dropped.
    char keep_text[32];
    std::snprintf(keep_text, sizeof keep_text, "%.10g", keep_until_time);
    const double keep = std::stod(keep_text);
    std::ifstream in(path);
    std::string line;
    bool header = true;
    while (std::getline(in, line)) {
      if (header) {
        header = false;
        continue;
      }
      if (line.empty()) continue;
      if (std::stod(line.substr(0, line.find(','))) <= keep) kept += line + "\n";
    }
  }
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write '" + path + "'");
  for (std::size_t i = 0; i < columns.size(); ++i)
    std::fprintf(file_, "%s%s", i ? "," : "", columns[i].c_str());
  std::fprintf(file_, "\n%s", kept.c_str());
  std::fflush(file_);
}

SeriesCsv::~SeriesCsv() {
  if (file_) std::fclose(file_);
}

void SeriesCsv::row(const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i)
    std::fprintf(file_, "%s%.10g", i ? "," : "", values[i]);
  std::fprintf(file_, "\n");
  std::fflush(file_);
}

} // namespace airgrain
