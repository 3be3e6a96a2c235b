cmake_minimum_required(VERSION 3.25)
# cmake -DNM=avr-nm -DELF=image.elf -DNAMESPACE=ebug::protocol -DFLASH_MAX=n -DRAM_MAX=n -P check_share.cmake
# What one part of an image costs: the symbols of one C++ namespace (its functions, template
# instances and tables, e.g. ebug::protocol::...), counted from the sizes avr-nm reports. A
# function of another namespace that takes the namespace's types is not counted. Flash =
# code and constant tables (text) + initialised data; static RAM = initialised data + bss. Code the
# compiler inlined into a caller outside the namespace counts for the caller.
execute_process(COMMAND ${NM} -S -C ${ELF} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${ELF}")
endif()
set(flash 0)
set(ram 0)
set(largest "")
string(REPLACE "\n" ";" lines "${symbols}")
foreach(line IN LISTS lines)
  # "<address> <size> <type> <name>"; symbols without a size have no second column.
  if(NOT line MATCHES "^[0-9a-fA-F]+ ([0-9a-fA-F]+) ([A-Za-z]) (.*)$")
    continue()
  endif()
  set(size_hex ${CMAKE_MATCH_1})
  set(type ${CMAKE_MATCH_2})
  set(name "${CMAKE_MATCH_3}")
  # The symbol's own qualified name: before its parameters or template arguments (which may name
  # the namespace's types without being its code), after a return type if there is one.
  string(REPLACE "(anonymous namespace)" "{anonymous}" name "${name}")
  string(REGEX REPLACE "[(<].*$" "" name "${name}")
  if(NOT name MATCHES "^(.* )?${NAMESPACE}::")
    continue()
  endif()
  math(EXPR size "0x${size_hex}")
  if(type MATCHES "^[TtWwRrVv]$")
    math(EXPR flash "${flash} + ${size}")
  elseif(type MATCHES "^[Dd]$")
    math(EXPR flash "${flash} + ${size}")
    math(EXPR ram "${ram} + ${size}")
  elseif(type MATCHES "^[Bb]$")
    math(EXPR ram "${ram} + ${size}")
  endif()
endforeach()
message(STATUS "${ELF}: ${NAMESPACE} uses flash ${flash} B (max ${FLASH_MAX}), static RAM ${ram} B (max ${RAM_MAX})")
include(${CMAKE_CURRENT_LIST_DIR}/budget.cmake)
ebug_fail_over_budget("${NAMESPACE} in ${ELF}" flash ${flash} ${FLASH_MAX} "static RAM" ${ram} ${RAM_MAX})
