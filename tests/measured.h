#pragma once
// Tests print each validation figure they measure as one line
//   MEASURED <name> | <value> | <target> | <tolerance> | <source>
// which scripts/validation-table.sh gathers into docs/validation.md.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace airgrain::testing {
inline void report_measured(const std::string& name, double value, double target, double tolerance,
                            const std::string& source = "") {
  std::printf("MEASURED %s | %.6g | %.6g | %.3g | %s\n", name.c_str(), value, target, tolerance,
              source.c_str());
  ::testing::Test::RecordProperty(name, std::to_string(value));
}
} // namespace airgrain::testing
