# robot3d: the ODE simulator of modular robot organisms. No GL here:
# rendering is the separate target robot3d_render (render/).

add_library(robot3d STATIC
  model/urdf_loader.cc
  model/mesh_loader.cc
  model/model.cc
  model/descriptors.cc
  world/arena.cc
  world/terrain.cc
  physics/physics_engine.cc
  physics/mjcf_writer.cc
  physics/ode/ode_library.cc
  physics/ode/ode_engine.cc
  sim/state.cc
  sim/step.cc
  sim/collision_events.cc
  sim/control_loop.cc
  physics/kinematics.cc
  actuation/actuators.cc
  sim/scene.cc
  actuation/wheels.cc
  actuation/sine_gait.cc
  sensors/sensors.cc
  comm/message_bus.cc)
add_library(robot3d::robot3d ALIAS robot3d)
# the physics engines are private: no robot3d header includes ODE or MuJoCo (their handles
# live in the .cc files of physics/ode/ and physics/mujoco/), so code above robot3d neither
# compiles nor links against them
target_link_libraries(robot3d PUBLIC evorof::common Eigen3::Eigen urdfdom::urdfdom_model
                                     tinyxml2::tinyxml2
                              PRIVATE PkgConfig::ODE assimp::assimp PNG::PNG
                                     $<BUILD_INTERFACE:project_warnings>)
if(ROBOT3D_MUJOCO)
  target_sources(robot3d PRIVATE physics/mujoco/mujoco_engine.cc)
  target_compile_definitions(robot3d PRIVATE ROBOT3D_HAS_MUJOCO)
  target_link_libraries(robot3d PRIVATE mujoco::mujoco)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

# the commands of build/bin/robot3d (run, bench, check, export), also called by the Python
# module (robot3d/python/: robot3d.check)
add_library(robot3d_commands STATIC app/commands.cc)
target_link_libraries(robot3d_commands PUBLIC robot3d robot3d::render nlohmann_json::nlohmann_json
                                       PRIVATE project_warnings)
if(ROBOT3D_MUJOCO)
  target_compile_definitions(robot3d_commands PRIVATE ROBOT3D_HAS_MUJOCO)  # export checks with MuJoCo
endif()
add_executable(robot3d_cli app/robot3d_main.cc)
set_target_properties(robot3d_cli PROPERTIES OUTPUT_NAME robot3d)
target_link_libraries(robot3d_cli PRIVATE robot3d_commands CLI11::CLI11 project_warnings)
