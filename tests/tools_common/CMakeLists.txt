# tools_common: the number option checks, the input reader and the output file writer, without a tool
# around them.
file(GLOB EBUG_TOOLS_COMMON_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
ebug_gtest(tools_common_tests SOURCES ${EBUG_TOOLS_COMMON_TEST_SOURCES}
  LIBS ebug_tools_common ebug_tool_test_support)
