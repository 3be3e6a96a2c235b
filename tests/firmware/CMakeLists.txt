# The firmware application on the host: driven through HostBoard on a virtual clock.
file(GLOB EBUG_FIRMWARE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
ebug_gtest(firmware_tests SOURCES ${EBUG_FIRMWARE_TEST_SOURCES} LIBS ebug_firmware_host)
