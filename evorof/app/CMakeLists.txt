# the commands of build/bin/evorof that need only the framework (run, replay);
# the executable itself sits above both libraries (experiments/app/)
add_library(evorof_commands STATIC commands.cc)
add_library(evorof::commands ALIAS evorof_commands)
target_link_libraries(evorof_commands PUBLIC evorof evorof::distributed PRIVATE project_warnings)
