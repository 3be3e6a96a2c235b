# auth/: CMAC and AES against RFC 4493 / FIPS-197 and against nettle, signed messages, replay window.
file(GLOB EBUG_AUTH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
ebug_gtest(auth_test SOURCES ${EBUG_AUTH_TEST_SOURCES} LIBS ebug_auth_host ebug_tool_test_support)
target_include_directories(auth_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
