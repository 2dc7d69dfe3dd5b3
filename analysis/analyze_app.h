#pragma once
// airgrain-analyze: one subcommand per analysis of DESIGN.md §3.7, reading run directories
// (snapshots, series.csv, views) or single files (a snapshot, a CSV series, a PNG image), writing
// CSV tables, PNG plots and a summary into an output folder; `report` runs every analysis that
// applies to a run and writes an index page. All input is checked before anything is written:
// bad input is an InputError, exit code 2.
#include <string>

namespace airgrain::analysis {

std::string analyze_usage();

// The whole program: returns the exit code (DESIGN.md §5).
int analyze_main(int argc, const char* const* argv);

} // namespace airgrain::analysis
