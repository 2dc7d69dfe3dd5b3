// airgrain-analyze SUBCOMMAND INPUT [options]; see analysis/analyze_app.h and docs/analysis.md.
#include "analysis/analyze_app.h"

int main(int argc, char** argv) {
  return airgrain::analysis::analyze_main(argc, argv);
}
