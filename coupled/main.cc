// airgrain-cell: the coarse model of the whole vibrated cell (DESIGN.md §3.2-3.4).
#include <iostream>

#include "core/command_line.h"
#include "core/exit_codes.h"
#include "core/input_error.h"
#include "coupled/cell_run.h"

int main(int argc, char** argv) {
  using namespace airgrain;
  try {
    const CommandLine cl = parse_command_line(argc, argv);
    if (cl.help) {
      std::cout << command_line_usage("airgrain-cell");
      return exit_done;
    }
    return run_cell(cl);
  } catch (const InputError& e) {
    std::cerr << "airgrain-cell: " << e.what() << "\n" << command_line_usage("airgrain-cell");
    return exit_bad_input;
  }
}
