target_sources(evorof PRIVATE genome.cc text_format.cc mutation.cc crossover.cc initialization.cc)
