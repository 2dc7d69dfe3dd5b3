#include "analysis/run_input.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/input_error.h"

namespace fs = std::filesystem;

namespace airgrain::analysis {

bool is_directory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

namespace {
std::vector<std::string> files_in(const std::string& dir, const std::string& prefix,
                                  const std::string& suffix) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file()) continue;
    if (name.size() < prefix.size() + suffix.size()) continue;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}
} // namespace

RunInput open_run_directory(const std::string& path) {
  if (!is_directory(path))
    throw InputError(path, "", "not a directory",
                     "a run directory written by an airgrain simulator");
  RunInput r;
  r.directory = path;
  const std::string manifest = path + "/run.json";
  std::ifstream in(manifest);
  std::string first;
  if (!in || !(in >> first) || first.empty() || first[0] != '{')
    throw InputError(path, "run.json", in ? "not a JSON object" : "missing",
                     "a run directory with its run.json manifest (DESIGN.md §5)");
  r.snapshots = files_in(path + "/snapshots", "particles_", ".h5");
  r.views = files_in(path + "/views", "", ".png");
  if (fs::exists(path + "/series.csv")) r.series = path + "/series.csv";
  return r;
}

const std::vector<double>& SeriesTable::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return values[c];
  std::string allowed;
  for (const auto& c : columns) allowed += (allowed.empty() ? "" : ", ") + c;
  throw InputError(path, "column", name, allowed);
}

bool SeriesTable::has(const std::string& name) const {
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

SeriesTable read_series_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "missing or unreadable", "a series.csv file");
  SeriesTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line) || line.empty())
    throw InputError(path, "header", "missing", "a first line of comma-separated column names");
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
      t.columns.push_back(c);
    }
  }
  t.values.assign(t.columns.size(), {});
  std::size_t row = 0;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line == "\r") continue;
    std::stringstream ss(line);
    std::string c;
    std::size_t k = 0;
    while (std::getline(ss, c, ',')) {
      if (k >= t.columns.size())
        throw InputError(path, "row " + std::to_string(row), std::to_string(k + 1) + "+ cells",
                         std::to_string(t.columns.size()) + " cells, one per column");
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      while (end && (*end == ' ' || *end == '\r')) ++end;
      if (c.empty() || !end || *end != '\0')
        throw InputError(path, "row " + std::to_string(row) + ", column " + t.columns[k], c,
                         "a number");
      t.values[k].push_back(v);
      ++k;
    }
    if (k != t.columns.size())
      throw InputError(path, "row " + std::to_string(row), std::to_string(k) + " cells",
                       std::to_string(t.columns.size()) + " cells, one per column");
  }
  if (t.rows() == 0) throw InputError(path, "rows", "none", "at least one data row");
  return t;
}

std::vector<std::pair<std::string, std::string>> read_effective_parameters(const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> out;
  std::ifstream in(dir + "/parameters.prm");
  std::string line;
  auto trim = [](const std::string& s) {
    const std::size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  };
  while (std::getline(in, line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.rfind("set ", 0) != 0) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    out.emplace_back(trim(line.substr(4, eq - 4)), trim(line.substr(eq + 1)));
  }
  return out;
}

std::string parameter_value(const std::vector<std::pair<std::string, std::string>>& p,
                            const std::string& name, const std::string& fallback) {
  std::string v = fallback;
  for (const auto& [k, val] : p)
    if (k == name) v = val;
  return v;
}

double uniform_time_step(const std::vector<double>& time, const std::string& path) {
  if (time.size() < 2)
    throw InputError(path, "time", std::to_string(time.size()) + " rows",
                     "at least two rows of a uniformly sampled series");
  const double dt = (time.back() - time.front()) / double(time.size() - 1);
  for (std::size_t i = 1; i < time.size(); ++i)
    if (!(std::abs(time[i] - time[i - 1] - dt) <= 0.01 * dt) || !(dt > 0))
      throw InputError(path, "time",
                       "step " + std::to_string(time[i] - time[i - 1]) + " at row " +
                           std::to_string(i + 1),
                       "increasing time with a uniform step (within 1 %)");
  return dt;
}

} // namespace airgrain::analysis
