# Host: GoogleTest suites, one folder per part of the system. AVR: image checks (tests/avr).
if(EBUG_AVR)
  add_subdirectory(avr)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# ebug_gtest(<name> SOURCES <src>... LIBS <lib>...): a GoogleTest executable registered with CTest.
function(ebug_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  ebug_host_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

foreach(part core protocol firmware hil basestation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
