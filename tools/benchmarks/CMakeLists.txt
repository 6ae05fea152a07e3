# micro-benchmarks (Google Benchmark) and simulator peer benchmarks; not run by ctest
