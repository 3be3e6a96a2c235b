# AVR-only helpers: per-target MCU, images (.hex, .map), size report and the symbol audit.

# ebug_avr_target(<target> [MCU <mcu>]): compile and link <target> for <mcu> (default EBUG_AVR_MCU).
function(ebug_avr_target target)
  cmake_parse_arguments(ARG "" "MCU" "" ${ARGN})
  if(NOT ARG_MCU)
    set(ARG_MCU ${EBUG_AVR_MCU})
  endif()
  target_compile_options(${target} PRIVATE -mmcu=${ARG_MCU})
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
