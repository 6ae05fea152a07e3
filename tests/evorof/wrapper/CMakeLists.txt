project_test(evorof_wrapper_test SOURCES external_wrapper_test.cc parallel_plain_wrapper_test.cc
             LIBS evorof::evorof)
add_test(NAME evorof_cli_external COMMAND ${PROJECT_SOURCE_DIR}/tests/evorof/wrapper/cli_external_test.sh
                                          ${PROJECT_BINARY_DIR}/bin
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_cli_external PROPERTIES LABELS integration TIMEOUT 120)

# an external environment for tests: Markovian double pole with two actions (force 10 (a0 - a1) N)
add_executable(evorof_double_pole_env double_pole_env.cc)
target_link_libraries(evorof_double_pole_env PRIVATE evorof::evorof project_warnings project_includes)
set_target_properties(evorof_double_pole_env PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
