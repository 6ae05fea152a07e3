add_subdirectory(evorof)
add_subdirectory(robot3d)
add_subdirectory(tools)
add_subdirectory(experiments)
