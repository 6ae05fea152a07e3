# robot3d_render: off-screen rendering of scenes with OSMesa (no display, no GPU),
# PNG (libpng), filmstrips, H.264 video through an ffmpeg child process.
# The physics library robot3d stays GL-free; only this target links OSMesa.
find_package(Threads REQUIRED)

add_library(robot3d_render STATIC image.cc font.cc scene.cc camera.cc renderer.cc
                                  frame_schedule.cc video_writer.cc recorder.cc state_scene.cc)
add_library(robot3d::render ALIAS robot3d_render)
# robot3d for the adapter from simulation states (state_scene.h); robot3d itself never links GL
target_link_libraries(robot3d_render PUBLIC robot3d evorof::common Eigen3::Eigen Threads::Threads
                                     PRIVATE PkgConfig::OSMESA PNG::PNG $<BUILD_INTERFACE:project_warnings>)
