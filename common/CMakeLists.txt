# The formation-control core: portable C++14, no heap, no exceptions, no STL.
# Every source in src/ belongs to the core (globbed so that parallel work never edits one list).
file(GLOB EBUG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ebug_portable_library(ebug_core
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES ${EBUG_CORE_SOURCES})
