target_sources(evorof PRIVATE environment.cc external_wrapper.cc parallel_plain_wrapper.cc)
