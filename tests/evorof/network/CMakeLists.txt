project_test(evorof_network_test SOURCES rate_network_test.cc spiking_network_test.cc
             LIBS evorof::evorof)
project_test(evorof_brian2_crosscheck_test SOURCES brian2_crosscheck_test.cc LIBS evorof::evorof
             LABELS integration)
