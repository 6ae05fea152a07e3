# command-line behaviour of build/bin/evorof (run from the repository root)
add_test(NAME evorof_cli_run COMMAND ${PROJECT_SOURCE_DIR}/tests/evorof/app/cli_run_test.sh
                                     ${PROJECT_BINARY_DIR}/bin
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_cli_run PROPERTIES LABELS integration TIMEOUT 120)
