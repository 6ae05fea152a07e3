target_sources(evorof PRIVATE cma_es_selection.cc engine.cc experiment.cc factory_controllers.cc rank_exchange.cc
                              individual.cc island.cc rank_messages.cc row_file.cc run_directory.cc
                              run_recorder.cc run_summary.cc stop_rules.cc
                              selection.cc)

# the ranks of an MPI job (docs/distributed.md); the only sources that see mpi.h
add_library(evorof_distributed STATIC distributed.cc distributed_wrapper.cc)
add_library(evorof::distributed ALIAS evorof_distributed)
target_link_libraries(evorof_distributed PUBLIC evorof PRIVATE project_warnings)
if(EVOROF_MPI)
  target_compile_definitions(evorof_distributed PRIVATE EVOROF_WITH_MPI)
  target_link_libraries(evorof_distributed PRIVATE MPI::MPI_CXX)
endif()
