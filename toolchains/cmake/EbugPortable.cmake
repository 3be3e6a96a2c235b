# Rules for the code that runs on the eBug as well as on the host (common/, protocol/, the
# firmware application): C++14, no exceptions, no RTTI, and on the host no C++ standard library
# headers at all (-nostdinc++), so that a stray <array> fails here before it fails on avr-gcc 5.4.

set(EBUG_HOST_WARNINGS -Wall -Wextra -Werror -Wshadow -Wpedantic)

# ebug_host_warnings(<target>): warnings-as-errors for any host target.
function(ebug_host_warnings target)
  if(NOT EBUG_AVR)
    target_compile_options(${target} PRIVATE ${EBUG_HOST_WARNINGS})
  endif()
endfunction()

# ebug_portable_library(<name> SOURCES <src>... [INCLUDE <dir>] [DEPENDS <lib>...]
#                       [AVR_COMPACT [AVR_FAST <src>...]])
# A static library of portable code. On the host a second object library <name>_cxx20 compiles
# the same sources as C++20 to catch portability mistakes in both directions.
# AVR_COMPACT: on the AVR its sources are compiled with -mcall-prologues (functions save and
# restore registers through shared libgcc routines instead of their own push/pop sequences: several
# per cent less flash, a few cycles more per call of a function that saves registers), except the
# AVR_FAST sources (paths relative to the calling directory): the per-step hot paths whose cycle
# budgets leave no room. The simavr cycle benches build the same objects, so they measure the cost.
function(ebug_portable_library name)
  cmake_parse_arguments(ARG "AVR_COMPACT" "INCLUDE" "SOURCES;DEPENDS;AVR_FAST" ${ARGN})
  if(EBUG_AVR AND ARG_AVR_COMPACT)
    set(compact ${ARG_SOURCES})
    foreach(fast IN LISTS ARG_AVR_FAST)
      get_filename_component(fast ${fast} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
      if(NOT fast IN_LIST compact)
        message(FATAL_ERROR "ebug_portable_library(${name}): AVR_FAST ${fast} is not one of its sources")
      endif()
      list(REMOVE_ITEM compact ${fast})
    endforeach()
    # -fno-jump-tables: a switch as compare-and-branch chains rather than a table in flash with its
    # dispatch code (avr-gcc 5.4: core proof -28 B, no scene slower). -fno-inline-small-functions: a
    # small function called from several places stays one copy (-26 B, no scene slower).
    # -fno-move-loop-invariants: a loop's invariant float operands are reloaded rather than kept in
    # registers the prologue then has to save (-76 B; the per-step scenes faster, the escape search
    # up to 2 % slower: 55,490 of 64,000 cycles at 0.5 degree steps). -fno-strict-aliasing: -38 B and
    # every scene a few cycles faster with avr-gcc 5.4 (measured, not traced to one optimisation).
    set_property(SOURCE ${compact} APPEND PROPERTY COMPILE_OPTIONS -mcall-prologues -fno-jump-tables
      -fno-inline-small-functions -fno-move-loop-invariants -fno-strict-aliasing)
  endif()
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${ARG_INCLUDE})
  target_link_libraries(${name} PUBLIC ${ARG_DEPENDS})
  set_target_properties(${name} PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(${name} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
  if(EBUG_AVR)
    ebug_avr_target(${name})
    # The same code for the simavr cycle-count proxy (an XMEGA object cannot link into it).
    add_library(${name}_${EBUG_AVR_BENCH_MCU} STATIC ${ARG_SOURCES})
    target_include_directories(${name}_${EBUG_AVR_BENCH_MCU} PUBLIC ${ARG_INCLUDE})
    foreach(dep IN LISTS ARG_DEPENDS)
      target_link_libraries(${name}_${EBUG_AVR_BENCH_MCU} PUBLIC ${dep}_${EBUG_AVR_BENCH_MCU})
    endforeach()
    set_target_properties(${name}_${EBUG_AVR_BENCH_MCU} PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS OFF
      EXCLUDE_FROM_ALL ON)
    ebug_avr_target(${name}_${EBUG_AVR_BENCH_MCU} MCU ${EBUG_AVR_BENCH_MCU})
  else()
    ebug_host_warnings(${name})
    target_compile_options(${name} PRIVATE -nostdinc++ -Wdouble-promotion)
    add_library(${name}_cxx20 OBJECT ${ARG_SOURCES})
    target_include_directories(${name}_cxx20 PRIVATE ${ARG_INCLUDE})
    foreach(dep IN LISTS ARG_DEPENDS)
      target_include_directories(${name}_cxx20 PRIVATE $<TARGET_PROPERTY:${dep},INTERFACE_INCLUDE_DIRECTORIES>)
    endforeach()
    set_target_properties(${name}_cxx20 PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
    target_compile_options(${name}_cxx20 PRIVATE ${EBUG_HOST_WARNINGS} -nostdinc++ -fno-exceptions -fno-rtti)
    # Built with `all`, so a C++20-only break fails every host build.
    add_custom_target(${name}_cxx20_check ALL DEPENDS ${name}_cxx20)
  endif()
endfunction()
