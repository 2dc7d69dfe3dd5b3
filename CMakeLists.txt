cmake_minimum_required(VERSION 3.18)
project(airgrain VERSION 0.1.0 LANGUAGES CXX C)

# ---- options -------------------------------------------------------------------------------------
option(AIRGRAIN_WITH_OPENMP "Thread the DEM loops with OpenMP" ON)
option(AIRGRAIN_WITH_MPI "Use MPI where deal.II offers it (optional)" OFF)
option(AIRGRAIN_WITH_CUDA "Build CUDA kernels (not yet used)" OFF)
option(AIRGRAIN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(AIRGRAIN_BUILD_BENCH "Build the benchmarks in bench/" ON)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# ---- dependencies (Debian 12 packages) -----------------------------------------------------------
find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II /usr/lib/cmake/deal.II)
# Import deal.II's library target with its full link interface (Trilinos, MPI, HDF5, ...).
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  include(${DEAL_II_TARGET_CONFIG})
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL QUIET)
# HDF5: the build deal.II itself links (Debian: the OpenMPI flavour, headers in
# /usr/include/hdf5/openmpi among DEAL_II_INCLUDE_DIRS), so that one libhdf5 is loaded.
find_library(AIRGRAIN_HDF5_LIBRARY NAMES hdf5 PATHS /usr/lib/x86_64-linux-gnu/hdf5/openmpi
             NO_DEFAULT_PATH)
if(NOT AIRGRAIN_HDF5_LIBRARY)
  find_package(HDF5 REQUIRED COMPONENTS C)
  set(AIRGRAIN_HDF5_LIBRARY ${HDF5_C_LIBRARIES})
endif()
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
if(AIRGRAIN_WITH_OPENMP)
  find_package(OpenMP REQUIRED)
endif()
if(AIRGRAIN_WITH_MPI)
  find_package(MPI REQUIRED)
endif()
if(AIRGRAIN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# Version string from git for run.json, refreshed at every build (not only at configure time).
set(AIRGRAIN_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/core/version.h)
set(AIRGRAIN_VERSION_ARGS -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${AIRGRAIN_VERSION_HEADER}
    -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${AIRGRAIN_VERSION_ARGS})
add_custom_target(airgrain_version ALL COMMAND ${CMAKE_COMMAND} ${AIRGRAIN_VERSION_ARGS}
                  BYPRODUCTS ${AIRGRAIN_VERSION_HEADER} COMMENT "git version")

# Every target includes from the repository root: #include "granular/contact_laws.h".
include_directories(${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)

add_subdirectory(core)
add_subdirectory(granular)
add_subdirectory(analysis)
add_subdirectory(coupled)
add_subdirectory(meshfree)
add_subdirectory(vms_chain)
if(AIRGRAIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AIRGRAIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
