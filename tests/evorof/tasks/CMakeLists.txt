project_test(evorof_tasks_test SOURCES tasks_test.cc LIBS evorof::evorof)
