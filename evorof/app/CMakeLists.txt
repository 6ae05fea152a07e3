add_executable(evorof_cli evorof_main.cc commands.cc)
set_target_properties(evorof_cli PROPERTIES OUTPUT_NAME evorof)
# the executable (not the evorof library) binds the organism experiments, which use robot3d
target_link_libraries(evorof_cli PRIVATE evorof experiments::experiments CLI11::CLI11 project_warnings)
