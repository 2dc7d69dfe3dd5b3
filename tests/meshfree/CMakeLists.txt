airgrain_add_test(meshfree_gmls_test unit SOURCES gmls_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_flow_test validation SOURCES flow_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_drag_test validation SOURCES drag_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_sphere_array_test validation SOURCES sphere_array_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_close_grains_test validation SOURCES close_grains_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_finite_re_test validation SOURCES finite_re_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_packing_refinement_test slow SOURCES packing_refinement_test.cc
                  LIBS airgrain_meshfree)
airgrain_add_test(meshfree_moving_grains_test validation SOURCES moving_grains_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_dense_bed_test validation SOURCES dense_bed_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_small_step_test validation SOURCES small_step_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_throat_test validation SOURCES throat_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_chain_scene_test validation SOURCES chain_scene_test.cc LIBS airgrain_core)
target_compile_definitions(meshfree_chain_scene_test PRIVATE
  AIRGRAIN_MESHFREE_EXE="$<TARGET_FILE:airgrain-meshfree>"
  AIRGRAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(meshfree_chain_scene_test airgrain-meshfree)
airgrain_add_test(meshfree_vibrated_bed_test validation SOURCES vibrated_bed_test.cc LIBS airgrain_meshfree_app)
target_compile_definitions(meshfree_vibrated_bed_test PRIVATE
  AIRGRAIN_MESHFREE_EXE="$<TARGET_FILE:airgrain-meshfree>" AIRGRAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(meshfree_vibrated_bed_test airgrain-meshfree)
airgrain_add_test(meshfree_scene_restart_test validation SOURCES scene_restart_test.cc LIBS airgrain_meshfree_app)
target_compile_definitions(meshfree_scene_restart_test PRIVATE
  AIRGRAIN_MESHFREE_EXE="$<TARGET_FILE:airgrain-meshfree>" AIRGRAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(meshfree_scene_restart_test airgrain-meshfree)
airgrain_add_test(meshfree_block_solver_test validation SOURCES block_solver_test.cc LIBS airgrain_meshfree)
airgrain_add_test(meshfree_linear_solver_choice_test unit SOURCES linear_solver_choice_test.cc
                  LIBS airgrain_meshfree_app)
airgrain_add_test(meshfree_fine_coarse_seeds_test validation SOURCES fine_coarse_seeds_test.cc
                  LIBS airgrain_meshfree_app)
airgrain_add_test(meshfree_study_failures_test validation SOURCES study_failures_test.cc
                  LIBS airgrain_meshfree_app)
target_compile_definitions(meshfree_study_failures_test PRIVATE
  AIRGRAIN_MESHFREE_EXE="$<TARGET_FILE:airgrain-meshfree>" AIRGRAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(meshfree_study_failures_test airgrain-meshfree)
