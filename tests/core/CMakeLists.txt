file(GLOB EBUG_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
ebug_gtest(core_tests SOURCES ${EBUG_CORE_TEST_SOURCES} LIBS ebug_core)

# The benchmarks' shared workload (also built for the AVR by tests/avr/core.cmake), its test, and the
# host Google Benchmark of the control step (an executable, never a test).
ebug_gtest(core_bench_scenario_tests SOURCES bench/bench_scenario_test.cpp LIBS ebug_core)
target_include_directories(core_bench_scenario_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench)
find_package(benchmark REQUIRED)
add_executable(core_bench bench/control_step_bench.cpp)
target_include_directories(core_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench)
target_link_libraries(core_bench PRIVATE ebug_core benchmark::benchmark)
ebug_host_warnings(core_bench)
