#include "meshfree/study_failures.h"

#include <stdexcept>

#include "core/exit_codes.h"

namespace airgrain::meshfree {

namespace {
// a CSV field: quoted, inner quotes doubled, line breaks as spaces (RFC 4180)
std::string csv_field(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"')
      q += "\"\"";
    else if (c == '\n' || c == '\r')
      q += ' ';
    else
      q += c;
  }
  return q + "\"";
}
} // namespace

StudyFailures::StudyFailures(const std::string& path, std::vector<std::string> coordinates,
                             bool quiet)
    : path_(path), coordinates_(std::move(coordinates)), quiet_(quiet) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write '" + path + "'");
  for (const auto& c : coordinates_) std::fprintf(file_, "%s,", c.c_str());
  std::fprintf(file_, "stage,message\n");
  std::fflush(file_);
}

StudyFailures::~StudyFailures() {
  if (file_) std::fclose(file_);
}

void StudyFailures::record(const std::vector<double>& at, const std::string& stage,
                           const std::string& message) {
  ++failures_;
  std::string where;
  for (std::size_t i = 0; i < coordinates_.size(); ++i) {
    const double v = i < at.size() ? at[i] : 0.0;
    std::fprintf(file_, "%.10g,", v);
    char text[64];
    std::snprintf(text, sizeof text, "%s%s %g", i ? ", " : "", coordinates_[i].c_str(), v);
    where += text;
  }
  std::fprintf(file_, "%s,%s\n", csv_field(stage).c_str(), csv_field(message).c_str());
  std::fflush(file_);
  if (!quiet_)
    std::fprintf(stderr, "warning: the %s solve at %s failed: %s; the study goes on (%s)\n",
                 stage.c_str(), where.c_str(), message.c_str(), path_.c_str());
}

int StudyFailures::finish() const {
  if (failures_ == 0) return exit_done;
  std::fprintf(stderr, "%u of %u solves failed; the others are written (the failures: %s)\n",
               failures_, attempts_, path_.c_str());
  return exit_failure;
}

} // namespace airgrain::meshfree
