project_test(evorof_control_test SOURCES ann_controller_test.cc snn_controller_test.cc
             cpg_controller_test.cc sine_controller_test.cc LIBS evorof::evorof)
