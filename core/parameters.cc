#include "core/parameters.h"

#include "core/input_error.h"

#include <deal.II/base/parameter_handler.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace airgrain {

namespace {
std::string exception_text(const dealii::ExceptionBase& e) {
  std::ostringstream os;
  e.print_info(os);
  std::string s = os.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  // deal.II indents its additional information; keep one line.
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s;
}

// deal.II names the line of a bad .prm entry but, for an undeclared one, not its value: quote the
// line itself so the message names the entry and the value.
std::string with_offending_line(const std::string& file, const std::string& message) {
  const auto at = message.find("Line <");
  if (at == std::string::npos) return message;
  const long n = std::strtol(message.c_str() + at + 6, nullptr, 10);
  std::ifstream in(file);
  std::string line;
  for (long k = 1; k <= n && std::getline(in, line); ++k)
    if (k == n) {
      const auto b = line.find_first_not_of(" \t"), e = line.find_last_not_of(" \t\r");
      if (b != std::string::npos)
        return message + " [line " + std::to_string(n) + ": '" + line.substr(b, e - b + 1) + "']";
    }
  return message;
}
} // namespace

void parse_parameters(dealii::ParameterHandler& prm, const std::string& file,
                      const std::vector<std::string>& overrides) {
  if (!file.empty()) {
    if (!std::filesystem::is_regular_file(file))
      throw InputError(file, "parameter file", file, "an existing readable .prm or .json file");
    const std::string ext = std::filesystem::path(file).extension().string();
    if (ext != ".prm" && ext != ".json")
      throw InputError(file, "parameter file extension", ext, ".prm or .json");
    try {
      prm.parse_input(file, "", /*skip_undefined=*/false,
                      /*assert_mandatory_entries_are_found=*/false);
    } catch (const dealii::ExceptionBase& e) {
      throw InputError::from_message(file, with_offending_line(file, exception_text(e)));
    } catch (const std::exception& e) {
      throw InputError::from_message(file, e.what());
    }
  }
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set", "override", o, "section/entry=value");
    const std::string path = o.substr(0, eq);
    const std::string value = o.substr(eq + 1);
    std::vector<std::string> parts;
    std::stringstream ss(path);
    for (std::string part; std::getline(ss, part, '/');) parts.push_back(part);
    int entered = 0;
    try {
      for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
        prm.enter_subsection(parts[k]);
        ++entered;
      }
      prm.set(parts.back(), value);
    } catch (const dealii::ExceptionBase& e) {
      for (int k = 0; k < entered; ++k) prm.leave_subsection();
      throw InputError("--set", path, value, exception_text(e));
    }
    for (int k = 0; k < entered; ++k) prm.leave_subsection();
  }
}

void print_parameter_documentation(const dealii::ParameterHandler& prm, std::ostream& out) {
  // PRM gives each entry's meaning and default; deal.II (9.4) prints the allowed values only in
  // the Description style, so both follow each other.
  prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::PRM);
  out << "\n";
  prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::Description);
}

std::string parameters_as_prm(const dealii::ParameterHandler& prm) {
  std::ostringstream os;
  prm.print_parameters(os, dealii::ParameterHandler::OutputStyle::ShortPRM);
  return os.str();
}

std::string parameters_as_json(const dealii::ParameterHandler& prm) {
  std::ostringstream os;
  prm.print_parameters(os, dealii::ParameterHandler::OutputStyle::ShortJSON);
  return os.str();
}

void reject_parameter(const std::string& file, const std::string& entry, const std::string& value,
                      const std::string& allowed) {
  throw InputError(file, entry, value, allowed);
}

} // namespace airgrain
