# command-line behaviour of the executables
add_test(NAME cli_version COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/cli_version_test.sh
                                  ${PROJECT_BINARY_DIR}/bin ${PROJECT_VERSION})
set_tests_properties(cli_version PROPERTIES LABELS unit)
add_test(NAME dependency_check COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/dependency_check_test.sh
                                       ${PROJECT_SOURCE_DIR})
set_tests_properties(dependency_check PROPERTIES LABELS integration)
add_test(NAME robot3d_video COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/robot3d_video_test.sh
                                    ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(robot3d_video PROPERTIES LABELS integration WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME published_robots COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/published_robots_test.sh
                                       ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(published_robots PROPERTIES LABELS integration WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# tools/build_morphology --random: deterministic, valid, non-overlapping organisms; its errors
add_test(NAME random_morphologies COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/random_morphology_test.sh
                                          ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(random_morphologies PROPERTIES LABELS integration WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# include layering (docs/architecture.md) on the real tree, and the check catching planted includes
add_test(NAME layering COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/layering_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layering_self_check COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/layering_test.sh --self-check)
set_tests_properties(layering layering_self_check PROPERTIES LABELS unit)

# a program linked with the evorof library alone runs and loads no ODE, GL/OSMesa or assimp;
# --no-as-needed keeps every library of its link line a dependency that ldd reports
add_executable(evorof_alone evorof_alone.cc)
target_link_libraries(evorof_alone PRIVATE evorof::evorof project_warnings)
target_link_options(evorof_alone PRIVATE LINKER:--no-as-needed)
set_target_properties(evorof_alone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_test(NAME evorof_alone COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/evorof_alone_test.sh
                                   $<TARGET_FILE:evorof_alone> $<TARGET_FILE:robot3d_cli>)
set_tests_properties(evorof_alone PROPERTIES LABELS unit)

# tools/*: bad input is one line on stderr and exit code 2, never a traceback
add_test(NAME tools_bad_input COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/tools_bad_input_test.sh)
set_tests_properties(tools_bad_input PROPERTIES LABELS integration)

# tools/plot_fitness draws generations.csv's population mean and labels every line
add_test(NAME plot_fitness COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/plot_fitness_test.py)
set_tests_properties(plot_fitness PROPERTIES LABELS unit)

# tools/figure_file.py through the plot tools: --dpi, --title, PNG/PDF/SVG by the extension,
# default titles from the run directory's config.toml
add_test(NAME figure_file COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/figure_file_test.py)
set_tests_properties(figure_file PROPERTIES LABELS integration)

# tools/plot_sweep: the smallest reachable p against the exact combinatorial value and its
# warning, runs as points over the boxes, descriptor panels only for varying descriptors, formats
add_test(NAME plot_sweep COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/plot_sweep_test.py)
set_tests_properties(plot_sweep PROPERTIES LABELS integration)

# tools/mpirun (docs/distributed.md): --oversubscribe and the allow-root variables only when needed
add_test(NAME mpirun_wrapper COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/mpirun_test.sh)
set_tests_properties(mpirun_wrapper PROPERTIES LABELS unit)
