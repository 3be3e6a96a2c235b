# Tests of basestation/daemon (label daemon_tests): the simulated arena run end to end.
find_package(nlohmann_json REQUIRED)
file(GLOB EBUG_DAEMON_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
find_package(nlohmann_json REQUIRED)
ebug_gtest(daemon_tests SOURCES ${EBUG_DAEMON_TEST_SOURCES}
  LIBS ebug_daemon ebug_tool_test_support PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json)
target_compile_definitions(daemon_tests PRIVATE
  EBUG_BASESTATION_BIN="$<TARGET_FILE:ebug-basestation>"
  EBUG_HIL_TOOL="$<TARGET_FILE:ebug-hil>"
  EBUG_DAEMON_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/basestation/daemon/examples")
# The fake lab's test plays the serial port and the pose-feed receiver as tests/hil's do (lab_peers.h).
target_include_directories(daemon_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/hil)
add_dependencies(daemon_tests ebug-basestation ebug-hil)

# SIL speed with the firmware in the loop (Google Benchmark, not a test): docs/performance.md.
find_package(benchmark REQUIRED)
add_executable(sil_bench bench/sil_bench.cpp)
target_link_libraries(sil_bench PRIVATE ebug_daemon benchmark::benchmark)
ebug_host_warnings(sil_bench)

# Pose feed latency, datagram -> detection frame on loopback UDP (Google Benchmark): docs/basestation.md.
add_executable(pose_feed_bench bench/pose_feed_bench.cpp)
target_link_libraries(pose_feed_bench PRIVATE ebug_daemon benchmark::benchmark)
ebug_host_warnings(pose_feed_bench)
# What the live view costs the control loop (Google Benchmark, not a test): docs/performance.md.
add_executable(live_view_bench bench/live_view_bench.cpp)
target_link_libraries(live_view_bench PRIVATE ebug_daemon benchmark::benchmark PkgConfig::CPP_HTTPLIB)
ebug_host_warnings(live_view_bench)

# Lab-mode latency, pose datagram -> DRIVE_BATCH on the serial port, against the fake lab in process
# (a plain program printing JSON, not a test): docs/performance.md.
add_executable(lab_latency_bench bench/lab_latency_bench.cpp)
target_link_libraries(lab_latency_bench PRIVATE ebug_daemon)
ebug_host_warnings(lab_latency_bench)

# The serial line to the coordinator: what the link moves through a pty, what 115200 baud carries, against
# the radio budget (a plain program printing JSON, not a test): docs/performance.md.
add_executable(serial_throughput_bench bench/serial_throughput_bench.cpp)
target_link_libraries(serial_throughput_bench PRIVATE ebug_daemon)
ebug_host_warnings(serial_throughput_bench)

# The systemd unit and the daemon, installed by `cmake --install` (needs every installed tool built).
add_test(NAME daemon_install_systemd_unit
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/install-check
  -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
set_tests_properties(daemon_install_systemd_unit PROPERTIES LABELS daemon_tests)
