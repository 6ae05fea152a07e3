project_test(evorof_genome_test SOURCES genome_test.cc text_format_test.cc mutation_test.cc
             crossover_test.cc property_test.cc LIBS evorof::evorof)
