project_test(robot3d_common_test SOURCES common/ode_library_test.cc LIBS robot3d::robot3d)
project_test(robot3d_sim_test SOURCES sim/physics_test.cc sim/locomotion_test.cc LIBS robot3d::robot3d)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
