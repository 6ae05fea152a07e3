# every fenced shell command of README.md and docs/ runs (shortened where the test says so) or
# is marked there as not run
add_test(NAME docs_commands
         COMMAND ${SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/docs/docs_commands_test.py
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} --mpi ${EVOROF_MPI})
set_tests_properties(docs_commands PROPERTIES LABELS integration TIMEOUT 600)
