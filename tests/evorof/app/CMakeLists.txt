# command-line behaviour of build/bin/evorof (run from the repository root)
add_test(NAME evorof_cli_run COMMAND ${PROJECT_SOURCE_DIR}/tests/evorof/app/cli_run_test.sh
                                     ${PROJECT_BINARY_DIR}/bin
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_cli_run PROPERTIES LABELS integration TIMEOUT 120)

# a reduced neuroevolution benchmark (3 seeds per task) against the required medians;
# label slow: not part of tools/test, run with ctest -L slow
add_test(NAME neuroevolution_benchmark
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/benchmark_neuroevolution --seeds 3
                 --jobs 2 --evorof ${PROJECT_BINARY_DIR}/bin/evorof
                 --out ${PROJECT_BINARY_DIR}/runs/benchmark-reduced --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(neuroevolution_benchmark PROPERTIES LABELS slow TIMEOUT 1800)

# evorof run --resume against uninterrupted runs (xor, a pole task, a killed organism run)
add_test(NAME evorof_cli_resume COMMAND ${PROJECT_SOURCE_DIR}/tests/evorof/app/cli_resume_test.sh
                                        ${PROJECT_BINARY_DIR}/bin
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_cli_resume PROPERTIES LABELS integration TIMEOUT 300)

# the input CSV of evorof replay
project_test(evorof_number_csv_test SOURCES number_csv_test.cc LIBS evorof::commands)

# evorof run under mpirun: 1, 2 and 3 ranks against one process, migrations, a killed rank
# resumed, bad input (skipped with a message without MPI or mpirun; docs/distributed.md)
add_test(NAME evorof_cli_mpi COMMAND ${PROJECT_SOURCE_DIR}/tests/evorof/app/cli_mpi_test.sh
                                     ${PROJECT_BINARY_DIR}/bin ${EVOROF_MPI}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_cli_mpi PROPERTIES LABELS "integration;mpi" TIMEOUT 180
                                               SKIP_RETURN_CODE 77)

# one writer per run directory and per sweep directory: a second writer refused, naming the
# holder's pid; the lock freed by kill -9; a killed sweep's runs die with it
add_test(NAME evorof_cli_one_writer
         COMMAND ${PROJECT_SOURCE_DIR}/tests/evorof/app/cli_one_writer_test.sh ${PROJECT_BINARY_DIR}/bin
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_cli_one_writer PROPERTIES LABELS integration TIMEOUT 120)

# no output of an evorof command is one of its inputs (path, link, hard link) or another output
add_test(NAME evorof_cli_outputs
         COMMAND ${PROJECT_SOURCE_DIR}/tests/evorof/app/cli_outputs_test.sh ${PROJECT_BINARY_DIR}/bin
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_cli_outputs PROPERTIES LABELS integration TIMEOUT 120)

# durations, counts and seeds of the command line range-checked (no wrapping, no saturating)
add_test(NAME evorof_cli_numbers
         COMMAND ${PROJECT_SOURCE_DIR}/tests/evorof/app/cli_numbers_test.sh ${PROJECT_BINARY_DIR}/bin
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evorof_cli_numbers PROPERTIES LABELS integration TIMEOUT 120)
