project_test(evorof_engine_test SOURCES engine_test.cc island_test.cc selection_test.cc experiment_test.cc
             xor_ann_test.cc
             LIBS evorof::evorof)
