#pragma once
// Trilinos' Epetra objects need MPI. A program that did not start it (the serial executables,
// the tests) gets it started here once, the first time a Trilinos solver is built, and finalized
// at exit. Header-only so that core/ does not link MPI itself; include it only where MPI is
// (translation units using deal.II's Trilinos wrappers).
#include <mpi.h>

#include <cstdlib>

namespace airgrain {

inline void ensure_mpi_started() {
  int started = 0;
  MPI_Initialized(&started);
  if (started) return;
  MPI_Init(nullptr, nullptr);
  std::atexit([] {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  });
}

} // namespace airgrain
