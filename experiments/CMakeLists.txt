# experiments: the tasks that bind evorof controllers to robot3d organisms.
# Experiment files (*.toml) sit beside the C++ sources.

add_library(experiments STATIC
  locomotion/organism_world.cc
  locomotion/organism_experiment.cc
  organism_commands.cc)
add_library(experiments::experiments ALIAS experiments)
target_link_libraries(experiments PUBLIC evorof::evorof robot3d::robot3d PRIVATE robot3d::render project_warnings)
