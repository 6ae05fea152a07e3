add_executable(evorof_cli evorof_main.cc commands.cc)
set_target_properties(evorof_cli PROPERTIES OUTPUT_NAME evorof)
target_link_libraries(evorof_cli PRIVATE evorof CLI11::CLI11 project_warnings)
