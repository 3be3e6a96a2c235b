# What every command-line tool shares (host only, C++20): the one checked path for numeric options,
# the one way to read an input file and to write an output file, and the one mapping of a bad
# command line to an exit status.
# Below protocol/ so that ebug-frame, ebug-eeprom, ebug-hil, ebug-track, ebug-markers and the daemon
# can all link it.
find_package(CLI11 CONFIG REQUIRED)

file(GLOB EBUG_TOOLS_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ebug_tools_common STATIC ${EBUG_TOOLS_COMMON_SOURCES})
target_include_directories(ebug_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ebug_tools_common PUBLIC CLI11::CLI11)
ebug_host_warnings(ebug_tools_common)
