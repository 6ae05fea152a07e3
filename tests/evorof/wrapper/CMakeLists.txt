project_test(evorof_wrapper_test SOURCES external_wrapper_test.cc parallel_plain_wrapper_test.cc
             LIBS evorof::evorof)
add_test(NAME evorof_cli_external COMMAND ${PROJECT_SOURCE_DIR}/tests/evorof/wrapper/cli_external_test.sh
                                          ${PROJECT_BINARY_DIR}/bin
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_cli_external PROPERTIES LABELS integration TIMEOUT 120)
