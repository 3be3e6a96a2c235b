# Tests of ebug_vision (marker codes, detection on rendered frames, arena geometry, frame sources).
ebug_gtest(test_vision_bch SOURCES bch_code_test.cpp reference_png_test.cpp LIBS ebug_vision)
target_compile_definitions(test_vision_bch PRIVATE EBUG_VISION_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

add_library(ebug_vision_test_fixtures STATIC sim_fixtures.cpp)
target_link_libraries(ebug_vision_test_fixtures PUBLIC ebug_vision)
ebug_host_warnings(ebug_vision_test_fixtures)

ebug_gtest(test_vision_detection SOURCES detection_test.cpp LIBS ebug_vision_test_fixtures)
