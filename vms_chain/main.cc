// airgrain-chain: the fine-scale Galerkin study of a bead chain (DESIGN.md §3.6, paper Fig. 4).
#include <deal.II/base/mpi.h>

#include <cstdio>
#include <iostream>

#include "core/command_line.h"
#include "core/exit_codes.h"
#include "core/input_error.h"
#include "vms_chain/chain_run.h"

int main(int argc, char** argv) {
  using namespace airgrain;
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  // MPI: the ranks above 0 repeat rank 0's work (vms_chain/chain_3d.h) and stay silent
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) > 0) {
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr))
      return exit_failure;
  }
  try {
    const CommandLine cl = parse_command_line(argc, argv);
    if (cl.help) {
      std::cout << command_line_usage("airgrain-chain");
      return exit_done;
    }
    // --restart DIR continues the 3D lifetime march of DIR from its newest checkpoint; every
    // other stage runs in minutes and is run again (vms_chain/chain_run.cc)
    return chain::run_chain(cl);
  } catch (const InputError& e) {
    std::cerr << "airgrain-chain: " << e.what() << "\n" << command_line_usage("airgrain-chain");
    return exit_bad_input;
  }
}
