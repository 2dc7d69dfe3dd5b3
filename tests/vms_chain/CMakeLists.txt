airgrain_add_test(chain_hertz_validation_test validation SOURCES hertz_validation_test.cc mpi_main.cc LIBS airgrain_chain)
airgrain_add_test(chain_breakage_test validation SOURCES chain_breakage_test.cc LIBS airgrain_chain)
airgrain_add_test(chain_parameters_test unit SOURCES chain_parameters_test.cc LIBS airgrain_chain)
target_compile_definitions(chain_parameters_test PRIVATE AIRGRAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
airgrain_add_test(chain_run_test unit SOURCES chain_run_test.cc)
target_compile_definitions(chain_run_test PRIVATE AIRGRAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           AIRGRAIN_CHAIN_EXE="$<TARGET_FILE:airgrain-chain>")
add_dependencies(chain_run_test airgrain-chain)
airgrain_add_test(chain_refinement_study_test slow SOURCES refinement_study_test.cc mpi_main.cc LIBS airgrain_chain)
airgrain_add_test(chain_flow_validation_test validation SOURCES flow_validation_test.cc mpi_main.cc LIBS airgrain_chain)
airgrain_add_test(chain_flow_accuracy_study_test slow SOURCES flow_accuracy_study_test.cc mpi_main.cc LIBS airgrain_chain)
airgrain_add_test(chain_3d_test validation SOURCES chain_3d_test.cc mpi_main.cc LIBS airgrain_chain)
airgrain_add_test(chain_3d_stiffness_study_test slow SOURCES chain_3d_stiffness_study_test.cc mpi_main.cc LIBS airgrain_chain)
airgrain_add_test(chain_3d_rolling_test validation SOURCES chain_3d_rolling_test.cc mpi_main.cc LIBS airgrain_chain)
airgrain_add_test(chain_rolling_breakage_test validation SOURCES chain_rolling_breakage_test.cc LIBS airgrain_chain)
airgrain_add_test(chain_cross_flow_validation_test validation SOURCES cross_flow_validation_test.cc mpi_main.cc LIBS airgrain_chain)
airgrain_add_test(chain_cross_flow_transient_test validation SOURCES cross_flow_transient_test.cc mpi_main.cc LIBS airgrain_chain)
# The 3D chain on two MPI ranks (mpiexec from the MPI that deal.II is built with); as root,
# OpenMPI needs its run-as-root switches, and --oversubscribe lets it run on one core too.
find_program(AIRGRAIN_MPIEXEC NAMES mpiexec mpirun)
if(AIRGRAIN_MPIEXEC)
  add_executable(chain_3d_mpi_test chain_3d_mpi_test.cc mpi_main.cc)
  target_link_libraries(chain_3d_mpi_test PRIVATE airgrain_chain GTest::gtest)
  add_test(NAME chain_3d_mpi_test
           COMMAND ${AIRGRAIN_MPIEXEC} --oversubscribe -np 2 $<TARGET_FILE:chain_3d_mpi_test>)
  set_tests_properties(chain_3d_mpi_test PROPERTIES LABELS validation TIMEOUT 600
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  target_compile_definitions(chain_run_test PRIVATE AIRGRAIN_MPIEXEC="${AIRGRAIN_MPIEXEC}")
endif()
