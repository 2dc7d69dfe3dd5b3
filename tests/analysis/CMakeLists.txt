# Tests of the analysis library and of airgrain-analyze (issue 5).
set(ANALYSIS_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

airgrain_add_test(analysis_fractals validation SOURCES test_fractals.cc LIBS airgrain_analysis)
airgrain_add_test(analysis_chains unit SOURCES test_chains.cc LIBS airgrain_analysis)
airgrain_add_test(analysis_statistics validation SOURCES test_statistics.cc LIBS airgrain_analysis)
airgrain_add_test(analysis_stress_viscosity validation SOURCES test_stress_viscosity.cc
                  LIBS airgrain_analysis)
airgrain_add_test(analysis_signals validation SOURCES test_signals.cc LIBS airgrain_analysis)
target_compile_definitions(analysis_signals PRIVATE
                           AIRGRAIN_ANALYSIS_TEST_DATA="${ANALYSIS_TEST_DATA}")
airgrain_add_test(analysis_images validation SOURCES test_images.cc LIBS airgrain_analysis)
airgrain_add_test(analysis_cli unit SOURCES test_analyze_cli.cc LIBS airgrain_analysis)
add_dependencies(analysis_cli airgrain-analyze)
target_compile_definitions(analysis_cli PRIVATE
                           AIRGRAIN_ANALYZE_EXE="$<TARGET_FILE:airgrain-analyze>")
