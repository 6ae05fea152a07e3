# robot3d: the ODE simulator of modular robot organisms. No GL here:
# rendering is the separate target robot3d_render (render/).

add_library(robot3d STATIC
  common/ode_library.cc
  model/urdf_loader.cc
  model/mesh_loader.cc
  model/model.cc
  model/descriptors.cc
  sim/arena.cc
  sim/state.cc
  sim/step.cc
  sim/scene.cc
  actuation/wheels.cc
  sensors/sensors.cc
  comm/message_bus.cc)
add_library(robot3d::robot3d ALIAS robot3d)
# ODE is private: no robot3d header includes it (its handles live in sim/ode_world.h, which only
# robot3d's .cc files include), so code above robot3d neither compiles nor links against it
target_link_libraries(robot3d PUBLIC evorof::common Eigen3::Eigen urdfdom::urdfdom_model
                                     tinyxml2::tinyxml2
                              PRIVATE PkgConfig::ODE assimp::assimp $<BUILD_INTERFACE:project_warnings>)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

add_executable(robot3d_cli app/robot3d_main.cc app/commands.cc)
set_target_properties(robot3d_cli PROPERTIES OUTPUT_NAME robot3d)
target_link_libraries(robot3d_cli PRIVATE robot3d robot3d::render CLI11::CLI11 nlohmann_json::nlohmann_json
                                          project_warnings)
