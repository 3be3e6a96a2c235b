# eBug firmware: the portable application (src/, compiled for the robot and the host), the
# ATxmega128A1 layer and image (xmega/, AVR only) and the host board (host/, host only).
file(GLOB EBUG_FIRMWARE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ebug_portable_library(ebug_firmware_app
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES ${EBUG_FIRMWARE_APP_SOURCES}
  DEPENDS ebug_auth ebug_protocol ebug_core)

if(EBUG_AVR)
  include(${CMAKE_CURRENT_SOURCE_DIR}/xmega/image.cmake)
  include(${CMAKE_SOURCE_DIR}/tests/firmware/avr/firmware_bench.cmake)
elseif(NOT EBUG_AVR)
  file(GLOB EBUG_FIRMWARE_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/src/*.cpp)
  add_library(ebug_firmware_host STATIC ${EBUG_FIRMWARE_HOST_SOURCES})
  target_include_directories(ebug_firmware_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host/include)
  target_link_libraries(ebug_firmware_host PUBLIC ebug_firmware_app ebug_auth_host PRIVATE ebug_tools_common)
  ebug_host_warnings(ebug_firmware_host)

  find_package(CLI11 CONFIG REQUIRED)
  add_executable(ebug-eeprom ${CMAKE_CURRENT_SOURCE_DIR}/tools/ebug_eeprom_main.cpp)
  target_link_libraries(ebug-eeprom PRIVATE ebug_firmware_host ebug_tools_common)
  ebug_host_warnings(ebug-eeprom)
  # `cmake --install BUILD_DIR [--prefix DIR]` copies the tool to <prefix>/bin (docs/user-guide.md).
  install(TARGETS ebug-eeprom)
endif()
