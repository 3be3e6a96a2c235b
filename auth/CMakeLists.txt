# auth: authenticated radio messages (AES-128-CMAC, RFC 4493), docs/protocol.md "Signed messages".
# ebug_auth is portable C++14 (no heap, no exceptions, no STL) like protocol/, on which it builds
# (the message layout, CRC-16, program-memory tables): the CMAC over a block-cipher table, a small
# software AES-128, the signed-message trailer and the per-sender replay window.
file(GLOB EBUG_AUTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ebug_portable_library(ebug_auth
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES ${EBUG_AUTH_SOURCES}
  DEPENDS ebug_protocol ebug_core)

if(EBUG_AVR)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/auth/avr ${CMAKE_BINARY_DIR}/tests/auth/avr)
else()
  # Host: AES-128 from Debian's nettle (toolchains/packages.txt: nettle-dev; docs/references.md) and
  # the base station's key file.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
  add_library(ebug_auth_host STATIC ${CMAKE_CURRENT_SOURCE_DIR}/host/src/nettle_cipher.cpp)
  target_include_directories(ebug_auth_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host/include)
  target_link_libraries(ebug_auth_host PUBLIC ebug_auth PkgConfig::NETTLE PRIVATE ebug_tools_common)
  ebug_host_warnings(ebug_auth_host)
endif()
