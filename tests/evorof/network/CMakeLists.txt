project_test(evorof_network_test SOURCES rate_network_test.cc LIBS evorof::evorof)
