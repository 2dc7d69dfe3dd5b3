# GoogleTest suites, one folder per library/executable, plus end-to-end runs.
# airgrain_add_test(NAME LABEL SOURCES... LIBS ...): one executable, one ctest entry per test binary
# (gtest_discover_tests would register each TEST separately; one entry per file keeps ctest fast).
include(GoogleTest)
function(airgrain_add_test name label)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${label}" TIMEOUT ${T_TIMEOUT}
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

foreach(sub core granular coupled analysis meshfree vms_chain end_to_end)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
