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

# Style: every source matches .clang-format (clang-format is required: toolchains/packages.txt);
# `cmake --build --preset host --target tidy` runs clang-tidy (toolchains/run-tidy, as CI does).
find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME format_check COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -DROOT=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/style/format_check.cmake)
set_tests_properties(format_check PROPERTIES LABELS style)
add_custom_target(tidy COMMAND ${PROJECT_SOURCE_DIR}/toolchains/run-tidy ${CMAKE_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} USES_TERMINAL)

add_subdirectory(support)
add_subdirectory(tools_common)
foreach(part core protocol auth firmware hil basestation)
  add_subdirectory(${part})
endforeach()
