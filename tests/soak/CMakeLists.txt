# a 1-hour on-line evolution with resident memory and open files sampled each minute
# (docs/reliability.md); label soak, outside the default run: ctest --test-dir build -L soak
add_test(NAME soak COMMAND ${SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/soak/soak_test.py
                           ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(soak PROPERTIES LABELS soak TIMEOUT 4000)
