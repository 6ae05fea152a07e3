project_test(evorof_engine_test SOURCES engine_test.cc island_test.cc selection_test.cc experiment_test.cc
             xor_ann_test.cc distributed_wrapper_test.cc engine_spread_test.cc
             LIBS evorof::evorof evorof::distributed)

# the engine's defaults: one value per mutation default (struct, reader, docs/controllers.md) and
# one seed of the external double pole solved by a file with only [environment] and [stop]
project_test(evorof_defaults_test SOURCES defaults_test.cc
             LIBS evorof::evorof nlohmann_json::nlohmann_json LABELS integration)
add_dependencies(evorof_defaults_test evorof_cli evorof_double_pole_env)

# the minimal files of tests/evorof/engine/defaults/ (xor, pole_double_markov, the external
# double pole) over 10 seeds each: every run solved, each median at most 10,000 evaluations
add_test(NAME evorof_defaults_slow
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/benchmark_neuroevolution --defaults
                 --seeds 10 --jobs 1 --evorof ${PROJECT_BINARY_DIR}/bin/evorof
                 --env-command ${PROJECT_BINARY_DIR}/tests/evorof_double_pole_env
                 --out ${PROJECT_BINARY_DIR}/runs/defaults --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_defaults_slow PROPERTIES LABELS slow TIMEOUT 3600)
