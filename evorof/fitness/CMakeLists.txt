target_sources(evorof PRIVATE fitness.cc)
