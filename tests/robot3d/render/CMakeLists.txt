project_test(robot3d_render_test
             SOURCES image_test.cc font_test.cc camera_test.cc
                     frame_schedule_test.cc renderer_test.cc
                     video_writer_test.cc
             LIBS robot3d::render)
