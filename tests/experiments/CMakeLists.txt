# organism locomotion: the cpg controller, the organism world, on-board and off-board runs
project_test(cpg_controller_test SOURCES cpg_controller_test.cc LIBS experiments::experiments)
project_test(organism_test SOURCES organism_test.cc LIBS experiments::experiments)

# the entry points behind a small command line (the evorof executable's organism subcommands)
add_executable(organism_cli organism_cli.cc)
target_link_libraries(organism_cli PRIVATE experiments::experiments CLI11::CLI11 project_warnings)
set_target_properties(organism_cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
project_test(organism_cli_test SOURCES organism_cli_test.cc LIBS nlohmann_json::nlohmann_json
             LABELS integration)
add_dependencies(organism_cli_test organism_cli)
# experiment checks of the shipped caterpillar file (tens of seconds): not in tools/test
project_test(locomotion_slow_test SOURCES locomotion_slow_test.cc LIBS experiments::experiments
             LABELS slow)
