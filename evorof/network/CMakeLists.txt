target_sources(evorof PRIVATE activation.cc rate_network.cc spiking_network.cc)
