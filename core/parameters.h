#pragma once
// Parameter files through deal.II's ParameterHandler (DESIGN.md §5): every entry declared with its
// default, its pattern (the allowed range) and its documentation. Parsing errors, unknown entries
// and
// --set overrides that do not match become InputError naming the file, the entry, the value and the
// pattern, so executables stop with exit code 2 before the run starts.
#include <iosfwd>
#include <string>
#include <vector>

namespace dealii {
class ParameterHandler;
}

namespace airgrain {

// Reads `file` (.prm or .json, by extension) into `prm`, then applies each override of the form
// "section/subsection/entry=value". Throws InputError on any problem.
void parse_parameters(dealii::ParameterHandler& prm, const std::string& file,
                      const std::vector<std::string>& overrides);

// Every entry with its default, allowed values and documentation (for --print-parameters).
void print_parameter_documentation(const dealii::ParameterHandler& prm, std::ostream& out);

// The effective parameters, as a .prm text and as a JSON text (for the run directory).
std::string parameters_as_prm(const dealii::ParameterHandler& prm);
std::string parameters_as_json(const dealii::ParameterHandler& prm);

// Helpers used by parameter structs for consistency checks: throw InputError(file, entry, ...).
[[noreturn]] void reject_parameter(const std::string& file, const std::string& entry,
                                   const std::string& value, const std::string& allowed);

} // namespace airgrain
