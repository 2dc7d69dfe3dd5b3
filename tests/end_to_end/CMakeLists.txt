airgrain_add_test(end_to_end_cell_cli_test validation SOURCES cell_cli_test.cc LIBS airgrain_core)
target_compile_definitions(end_to_end_cell_cli_test PRIVATE
  AIRGRAIN_CELL_EXE="$<TARGET_FILE:airgrain-cell>"
  AIRGRAIN_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(end_to_end_cell_cli_test airgrain-cell)
