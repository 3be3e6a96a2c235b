# The formation-control core: portable C++14, no heap, no exceptions, no STL.
ebug_portable_library(ebug_core
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/angle.cpp
    src/status.cpp
    src/params.cpp
    src/observation.cpp
    src/peer_message.cpp
)
