# network evaluation: ns per gene per step, rate (ann) and spiking (snn) networks
add_executable(network_benchmark network_benchmark.cc)
target_link_libraries(network_benchmark PRIVATE evorof::evorof benchmark::benchmark project_warnings
                                                project_includes)
