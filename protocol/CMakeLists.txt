# protocol: XBee API frames and eBug messages, shared by the firmware and the base station.
# Portable C++14 (no heap, no exceptions, no STL); depends only on the core (common/).
file(GLOB EBUG_PROTOCOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ebug_portable_library(ebug_protocol
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES ${EBUG_PROTOCOL_SOURCES}
  DEPENDS ebug_core
  # AVR: compact code (toolchains/cmake/EbugPortable.cmake) but for the parser, which runs per received
  # byte under its cycles-per-byte budget (tests/protocol/avr), and the field codec's per-field walk.
  AVR_COMPACT AVR_FAST src/xbee_parser.cpp src/field_layout.cpp)

# AVR: the proof image and the simavr cycle bench (tests/CMakeLists.txt adds only tests/avr there).
if(EBUG_AVR)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/protocol/avr ${CMAKE_BINARY_DIR}/tests/protocol/avr)
endif()

# Host-only: the ebug-frame tool (C++20, JSON) and the throughput benchmark.
if(NOT EBUG_AVR)
  add_subdirectory(tools)
  add_subdirectory(bench)
endif()
