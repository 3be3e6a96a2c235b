# AVR-only helpers: per-target MCU, images (.hex, .map), size report and the symbol audit.

# Code generation of every AVR object (on top of the toolchain file's -Os and sections), set here
# rather than in the toolchain file so that an existing build tree picks a change up:
# -mstrict-X uses the X pointer only the ways the AVR can (indirect, post-increment, pre-decrement),
# not as X+offset emulated by adiw/sbiw pairs: about 1 % less flash and a few cycles less on every
# image and bench (docs/performance.md).
set(EBUG_AVR_CODEGEN_OPTIONS -mstrict-X)

# ebug_avr_target(<target> [MCU <mcu>]): compile and link <target> for <mcu> (default EBUG_AVR_MCU).
function(ebug_avr_target target)
  cmake_parse_arguments(ARG "" "MCU" "" ${ARGN})
  if(NOT ARG_MCU)
    set(ARG_MCU ${EBUG_AVR_MCU})
  endif()
  target_compile_options(${target} PRIVATE -mmcu=${ARG_MCU} ${EBUG_AVR_CODEGEN_OPTIONS})
  target_compile_definitions(${target} PRIVATE F_CPU=${EBUG_F_CPU}UL)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    target_link_options(${target} PRIVATE -mmcu=${ARG_MCU})
  endif()
endfunction()

# ebug_avr_image(<target> [MCU <mcu>]): an executable's .elf plus .hex, .map and an avr-size line
# printed after every build.
function(ebug_avr_image target)
  cmake_parse_arguments(ARG "" "MCU" "" ${ARGN})
  if(NOT ARG_MCU)
    set(ARG_MCU ${EBUG_AVR_MCU})
  endif()
  ebug_avr_target(${target} MCU ${ARG_MCU})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf")
  set(out ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${target})
  target_link_options(${target} PRIVATE -Wl,-Map=${out}.map)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom ${out}.elf ${out}.hex
    COMMAND ${AVR_SIZE} -C --mcu=${ARG_MCU} ${out}.elf
    VERBATIM)
endfunction()

# --- simavr cycle benchmarks -------------------------------------------------------------------
# simavr has no XMEGA core, so cycle counts come from the same code built for an atmega1284p, a
# +-10 % proxy (docs/references.md#simavr-as-an-xmega-proxy). The runner is a host program, built
# here with the host C compiler.
set(EBUG_AVR_BENCH_MCU "atmega1284p" CACHE STRING "MCU of the simavr cycle-count proxy images")
find_program(EBUG_HOST_CC NAMES cc gcc NO_CMAKE_FIND_ROOT_PATH)
# A Generic (bare-metal) toolchain searches no host prefixes, so name them.
find_path(EBUG_SIMAVR_INCLUDE sim_avr.h PATHS /usr/include /usr/local/include PATH_SUFFIXES simavr
  NO_CMAKE_FIND_ROOT_PATH)
set(EBUG_AVR_TESTS_DIR ${CMAKE_SOURCE_DIR}/tests/avr)
set(EBUG_AVR_CYCLES ${CMAKE_BINARY_DIR}/bin/ebug-avr-cycles)

if(EBUG_HOST_CC AND EBUG_SIMAVR_INCLUDE)
  add_custom_command(OUTPUT ${EBUG_AVR_CYCLES}
    COMMAND ${EBUG_HOST_CC} -O2 -Wall -Wextra -Werror -I${EBUG_SIMAVR_INCLUDE}
            ${EBUG_AVR_TESTS_DIR}/runner/ebug_avr_cycles.c -o ${EBUG_AVR_CYCLES} -lsimavr -lelf
    DEPENDS ${EBUG_AVR_TESTS_DIR}/runner/ebug_avr_cycles.c
    COMMENT "Building the simavr cycle runner (host)")
  add_custom_target(ebug-avr-cycles ALL DEPENDS ${EBUG_AVR_CYCLES})
else()
  # The cycle budgets are part of the ebug preset's tests: without simavr they would vanish.
  message(FATAL_ERROR "simavr (sim_avr.h, libsimavr-dev) or a host C compiler is missing, so the AVR "
                      "cycle benchmarks cannot be built; run toolchains/install-deps")
endif()

# ebug_avr_cycle_bench(<name> SOURCES <src>... LIBS <portable lib>... [BUDGET <id:mean>...]
#                      [BUDGET_MAX <id:max>...] [EXPECT_FAILURE <regex>])
# An atmega1284p image that marks segments with tests/avr/include/cycle_mark.h, a CTest
# `avr_cycles_<name>` that runs it in simavr and fails past a cycle budget (simulated cycles are
# deterministic, so this is no timed test), and a target `bench-<name>` that prints the table.
# With EXPECT_FAILURE the CTest is a canary: the run must fail with a message matching <regex>.
function(ebug_avr_cycle_bench name)
  cmake_parse_arguments(ARG "" "EXPECT_FAILURE" "SOURCES;LIBS;BUDGET;BUDGET_MAX" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${EBUG_AVR_TESTS_DIR}/include/bench_mcu.c)
  target_include_directories(${name} PRIVATE ${EBUG_AVR_TESTS_DIR}/include ${EBUG_SIMAVR_INCLUDE}/avr)
  foreach(lib IN LISTS ARG_LIBS)
    target_link_libraries(${name} PRIVATE ${lib}_${EBUG_AVR_BENCH_MCU})
  endforeach()
  set_target_properties(${name} PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS OFF)
  target_link_options(${name} PRIVATE -Wl,--undefined=_mmcu,--section-start=.mmcu=0x910000)
  ebug_avr_image(${name} MCU ${EBUG_AVR_BENCH_MCU})
  set(budget_args)
  foreach(b IN LISTS ARG_BUDGET)
    list(APPEND budget_args --budget ${b})
  endforeach()
  foreach(b IN LISTS ARG_BUDGET_MAX)
    list(APPEND budget_args --budget-max ${b})
  endforeach()
  set(elf ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name}.elf)
  if(ARG_EXPECT_FAILURE)
    ebug_expect_failure(avr_cycles_${name} EXPECT ${ARG_EXPECT_FAILURE}
      COMMAND ${EBUG_AVR_CYCLES} ${elf} ${budget_args})
  else()
    add_test(NAME avr_cycles_${name} COMMAND ${EBUG_AVR_CYCLES} ${elf} ${budget_args})
  endif()
  set_tests_properties(avr_cycles_${name} PROPERTIES LABELS "avr;cycles")
  add_custom_target(bench-${name} COMMAND ${EBUG_AVR_CYCLES} ${elf} ${budget_args}
    DEPENDS ${name} ebug-avr-cycles USES_TERMINAL)
endfunction()

# ebug_avr_image_checks(<target> FLASH_MAX <bytes> RAM_MAX <bytes> [EEPROM_MAX <bytes>])
# CTests on a linked image: no heap or exception symbol, and flash / static RAM (data + bss) /
# EEPROM within budget. Prints the sizes it measured.
function(ebug_avr_image_checks target)
  cmake_parse_arguments(ARG "" "FLASH_MAX;RAM_MAX;EEPROM_MAX" "" ${ARGN})
  if(NOT ARG_EEPROM_MAX)
    set(ARG_EEPROM_MAX 2048)
  endif()
  set(elf ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${target}.elf)
  add_test(NAME avr_symbols_${target}
    COMMAND ${CMAKE_COMMAND} -DNM=${AVR_NM} -DELF=${elf} -P ${EBUG_AVR_TESTS_DIR}/check_symbols.cmake)
  add_test(NAME avr_size_${target}
    COMMAND ${CMAKE_COMMAND} -DSIZE=${AVR_SIZE} -DELF=${elf} -DFLASH_MAX=${ARG_FLASH_MAX}
            -DRAM_MAX=${ARG_RAM_MAX} -DEEPROM_MAX=${ARG_EEPROM_MAX} -P ${EBUG_AVR_TESTS_DIR}/check_size.cmake)
  set_tests_properties(avr_symbols_${target} avr_size_${target} PROPERTIES LABELS "avr")
endfunction()

# ebug_avr_share_check(<name> IMAGE <target> NAMESPACE <ns> FLASH_MAX <bytes> RAM_MAX <bytes>
#                      [EXPECT_FAILURE <regex>])
# CTest avr_share_<name>: the symbols of C++ namespace <ns> in image <target> (code, tables,
# data) within budget, so that one part's budget holds inside the whole image. With
# EXPECT_FAILURE it is a canary: the check must fail with a message matching <regex>.
function(ebug_avr_share_check name)
  cmake_parse_arguments(ARG "" "IMAGE;NAMESPACE;FLASH_MAX;RAM_MAX;EXPECT_FAILURE" "" ${ARGN})
  set(command ${CMAKE_COMMAND} -DNM=${AVR_NM} -DELF=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${ARG_IMAGE}.elf
      -DNAMESPACE=${ARG_NAMESPACE} -DFLASH_MAX=${ARG_FLASH_MAX} -DRAM_MAX=${ARG_RAM_MAX}
      -P ${EBUG_AVR_TESTS_DIR}/check_share.cmake)
  if(ARG_EXPECT_FAILURE)
    ebug_expect_failure(avr_share_${name} EXPECT ${ARG_EXPECT_FAILURE} COMMAND ${command})
  else()
    add_test(NAME avr_share_${name} COMMAND ${command})
  endif()
  set_tests_properties(avr_share_${name} PROPERTIES LABELS "avr")
endfunction()

# ebug_avr_proof_image(<name> SOURCES <src>... LIBS <lib>... FLASH_MAX <bytes> RAM_MAX <bytes>)
# An image for the eBug's MCU that links a portable library the way the firmware uses it, so that
# its size and symbols can be checked (ebug_avr_image_checks) without the rest of the firmware.
function(ebug_avr_proof_image name)
  cmake_parse_arguments(ARG "" "FLASH_MAX;RAM_MAX" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS OFF)
  ebug_avr_image(${name})
  ebug_avr_image_checks(${name} FLASH_MAX ${ARG_FLASH_MAX} RAM_MAX ${ARG_RAM_MAX})
endfunction()
