# robot3d against MuJoCo on the same URDF, time step and travelling sine (one core)
add_executable(robot3d_mujoco_benchmark mujoco_peer_benchmark.cc)
target_link_libraries(robot3d_mujoco_benchmark PRIVATE robot3d::robot3d mujoco::mujoco tinyxml2::tinyxml2
                                                       project_warnings)
# the requirement as a check: robot3d >= 1.0x MuJoCo on the caterpillar and the 7-box chain
# (label slow: a benchmark, run by hand with ctest -L slow, never in tools/test)
add_test(NAME robot3d_faster_than_mujoco
         COMMAND robot3d_mujoco_benchmark --repeat 5 --duration 10 --min-ratio 1.0
                 morphologies/caterpillar.urdf tests/robot3d/data/chain7.urdf
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(robot3d_faster_than_mujoco PROPERTIES LABELS slow)

# robot3d's framework overhead: its stepping loop against a bare ODE loop built from the same URDF
add_executable(robot3d_bare_ode_benchmark bare_ode_benchmark.cc)
target_link_libraries(robot3d_bare_ode_benchmark PRIVATE robot3d::robot3d PkgConfig::ODE project_warnings)

# the C++ loop the Python module's world.step is measured against (tools/benchmark_python)
add_executable(robot3d_step_loop_benchmark step_loop_benchmark.cc)
target_link_libraries(robot3d_step_loop_benchmark PRIVATE robot3d::robot3d project_warnings
                                                          project_includes)
