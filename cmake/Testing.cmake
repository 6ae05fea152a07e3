include(GoogleTest)

# project_test(NAME SOURCES a.cc b.cc LIBS lib1 lib2 [LABELS unit|slow ...])
# One GoogleTest executable; every test in it is registered with ctest and
# labelled (default label: unit). Tests run from the repository root.
function(project_test name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT arg_LABELS)
    set(arg_LABELS unit)
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main GTest::gmock project_warnings
                                        project_includes)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS "${arg_LABELS}" ENVIRONMENT "EVOROF_BIN=${PROJECT_BINARY_DIR}/bin"
                       DISCOVERY_TIMEOUT 60)
endfunction()
