# evorof: the evolutionary framework. No ODE, no GL, no robot3d.

# common: rng, error -- the only part of evorof that robot3d uses too
add_library(evorof_common STATIC common/rng.cc common/error.cc)
add_library(evorof::common ALIAS evorof_common)
target_link_libraries(evorof_common PUBLIC project_includes PRIVATE project_warnings)

add_library(evorof STATIC common/log.cc common/config_section.cc)
add_library(evorof::evorof ALIAS evorof)
target_link_libraries(evorof PUBLIC evorof_common spdlog::spdlog tomlplusplus::tomlplusplus
                                     nlohmann_json::nlohmann_json
                             PRIVATE project_warnings)

add_executable(evorof_cli app/evorof_main.cc)
set_target_properties(evorof_cli PROPERTIES OUTPUT_NAME evorof)
target_link_libraries(evorof_cli PRIVATE evorof CLI11::CLI11 project_warnings)
