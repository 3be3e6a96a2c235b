cmake_minimum_required(VERSION 3.25)
# cmake -DSIZE=avr-size -DELF=image.elf -DFLASH_MAX=n -DRAM_MAX=n -DEEPROM_MAX=n -P check_size.cmake
# Flash = .text + .data (initialisers live in flash), static RAM = .data + .bss, EEPROM = .eeprom.
execute_process(COMMAND ${SIZE} -A ${ELF} OUTPUT_VARIABLE table RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${SIZE} failed on ${ELF}")
endif()
foreach(section text data bss eeprom)
  set(${section} 0)
  if(table MATCHES "\n\\.${section}[ \t]+([0-9]+)")
    set(${section} ${CMAKE_MATCH_1})
  endif()
endforeach()
math(EXPR flash "${text} + ${data}")
math(EXPR ram "${data} + ${bss}")
message(STATUS "${ELF}: flash ${flash} B (max ${FLASH_MAX}), static RAM ${ram} B (max ${RAM_MAX}), "
  "EEPROM ${eeprom} B (max ${EEPROM_MAX})")
include(${CMAKE_CURRENT_LIST_DIR}/budget.cmake)
ebug_fail_over_budget("${ELF}" flash ${flash} ${FLASH_MAX} "static RAM" ${ram} ${RAM_MAX} EEPROM ${eeprom} ${EEPROM_MAX})
