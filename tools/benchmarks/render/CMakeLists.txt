# rendering speed: frames at 1280x720 and whole 20 s videos through ffmpeg
add_executable(render_benchmark render_benchmark.cc)
target_link_libraries(render_benchmark PRIVATE robot3d::render benchmark::benchmark project_warnings
                                               project_includes)
