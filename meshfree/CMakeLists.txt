# meshfree: airgrain-meshfree, the mesh-free variational multiscale air-grain solver
# (DESIGN.md §3.5): node clouds, GMLS stencils, VMS Navier-Stokes, grain forces.
add_library(airgrain_meshfree STATIC
  assembly.cc
  assembly_checkpoint.cc
  assembly_bed.cc
  block_preconditioner.cc
  gmls.cc
  grain_forces.cc
  interpolation.cc
  periodic_array.cc periodic_cell.cc random_packing.cc
  kd_tree.cc
  moving_grains.cc
  node_cloud.cc
  trilinos_solver.cc
  vms_flow.cc)
# UMFPACK (SuiteSparse) for the sparse LU: libsuitesparse-dev comes with libdeal.ii-dev.
find_library(AIRGRAIN_UMFPACK_LIBRARY NAMES umfpack REQUIRED)
find_path(AIRGRAIN_UMFPACK_INCLUDE umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
target_include_directories(airgrain_meshfree SYSTEM PUBLIC ${AIRGRAIN_UMFPACK_INCLUDE})
# deal.II (Trilinos wrappers, MPI) comes with airgrain_core's include directories and link interface
target_link_libraries(airgrain_meshfree PUBLIC Eigen3::Eigen ${AIRGRAIN_UMFPACK_LIBRARY} airgrain_core
                      airgrain_granular)

# the study driver uses core/ (parameters, run directory, CSV) and analysis/ (PNG plots, and the
# chains of the vibrated bed's scan)
add_library(airgrain_meshfree_app STATIC study_run.cc fine_coarse_run.cc scene_parameters.cc
                                        scene_run.cc vibrated_bed.cc linear_solver_choice.cc
                                        study_failures.cc)
target_link_libraries(airgrain_meshfree_app PUBLIC airgrain_meshfree airgrain_core airgrain_analysis)

add_executable(airgrain-meshfree main.cc)
target_link_libraries(airgrain-meshfree PRIVATE airgrain_meshfree_app)
