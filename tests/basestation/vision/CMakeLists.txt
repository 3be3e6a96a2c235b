# Tests of ebug_vision (marker codes, detection on rendered frames, arena geometry, frame sources).
ebug_gtest(test_vision_bch SOURCES bch_code_test.cpp reference_png_test.cpp LIBS ebug_vision)
target_compile_definitions(test_vision_bch PRIVATE EBUG_VISION_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
