# Host throughput benchmark of the frame parser and encoders (Google Benchmark). An executable,
# not a test: speed is reported in docs/performance.md, never asserted in CTest.
find_package(benchmark REQUIRED)
add_executable(ebug-protocol-bench protocol_bench.cpp)
target_link_libraries(ebug-protocol-bench PRIVATE ebug_protocol benchmark::benchmark)
ebug_host_warnings(ebug-protocol-bench)
