# robot3d against MuJoCo on the same URDF, time step and travelling sine (one core)
add_executable(robot3d_mujoco_benchmark mujoco_peer_benchmark.cc)
target_link_libraries(robot3d_mujoco_benchmark PRIVATE robot3d::robot3d mujoco::mujoco tinyxml2::tinyxml2
                                                       project_warnings)
