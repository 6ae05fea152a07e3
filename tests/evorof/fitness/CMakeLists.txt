project_test(evorof_fitness_test SOURCES fitness_test.cc LIBS evorof::evorof)
