# Tests of ebug_vision (marker codes, detection on rendered frames, arena geometry, frame sources).
ebug_gtest(test_vision_bch SOURCES bch_code_test.cpp reference_png_test.cpp LIBS ebug_vision)
target_compile_definitions(test_vision_bch PRIVATE EBUG_VISION_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

add_library(ebug_vision_test_fixtures STATIC sim_fixtures.cpp)
target_link_libraries(ebug_vision_test_fixtures PUBLIC ebug_vision)
ebug_host_warnings(ebug_vision_test_fixtures)

ebug_gtest(test_vision_detection SOURCES detection_test.cpp window_detection_test.cpp LIBS ebug_vision_test_fixtures)
ebug_gtest(test_vision_pose SOURCES pose_test.cpp LIBS ebug_vision_test_fixtures)

# Benchmark, not a test: detection + pose of 20 markers per 1280x720 frame (docs/performance.md).
find_package(benchmark REQUIRED)
add_executable(bench_vision_detect detect_bench.cpp)
target_link_libraries(bench_vision_detect PRIVATE ebug_vision_test_fixtures benchmark::benchmark)
ebug_host_warnings(bench_vision_detect)
ebug_gtest(test_vision_sources SOURCES camera_model_test.cpp frame_source_test.cpp LIBS ebug_vision_test_fixtures)
ebug_gtest(test_vision_markers SOURCES marker_image_test.cpp calibration_test.cpp LIBS ebug_vision_test_fixtures)

find_package(nlohmann_json CONFIG REQUIRED)
ebug_gtest(test_vision_cli SOURCES cli_test.cpp tools_bad_input_test.cpp
  LIBS ebug_vision_test_fixtures ebug_tool_test_support ebug_tools_common nlohmann_json::nlohmann_json)
target_compile_definitions(test_vision_cli PRIVATE EBUG_TRACK_EXE="$<TARGET_FILE:ebug-track>"
  EBUG_MARKERS_EXE="$<TARGET_FILE:ebug-markers>")
add_dependencies(test_vision_cli ebug-track ebug-markers)
