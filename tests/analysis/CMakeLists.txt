# Tests of the analysis library and of airgrain-analyze (issue 5).
set(ANALYSIS_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

airgrain_add_test(analysis_fractals validation SOURCES test_fractals.cc LIBS airgrain_analysis)
