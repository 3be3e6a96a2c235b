cmake_minimum_required(VERSION 3.25)
# cmake -DAVRDUDE=... -DPART=x128a1 -DPROGRAMMER=atmelice_pdi -DPORT=usb -DHEX=image.hex
#       [-DEEPROM=settings.eep] [-DPRINT_ONLY=ON] -P flash.cmake
# Writes the image (and, with EEPROM, a settings image from ebug-eeprom) to the eBug over PDI and
# verifies it (avrdude verifies by default). With PRINT_ONLY it prints the command and stops: the
# CTest that checks what `flash` would run.
foreach(var AVRDUDE PART PROGRAMMER PORT HEX)
  if(NOT ${var})
    message(FATAL_ERROR "flash.cmake: ${var} is not set (is avrdude installed?)")
  endif()
endforeach()
set(command ${AVRDUDE} -p ${PART} -c ${PROGRAMMER} -P ${PORT} -U flash:w:${HEX}:i)
if(EEPROM)
  list(APPEND command -U eeprom:w:${EEPROM}:i)
endif()
list(JOIN command " " shown)
message("avrdude command: ${shown}")
if(PRINT_ONLY)
  return()
endif()
if(NOT EXISTS ${HEX})
  message(FATAL_ERROR "flash.cmake: ${HEX} does not exist; build ebug-firmware first")
endif()
if(EEPROM AND NOT EXISTS ${EEPROM})
  message(FATAL_ERROR "flash.cmake: EBUG_EEPROM_IMAGE ${EEPROM} does not exist (make it with ebug-eeprom make)")
endif()
execute_process(COMMAND ${command} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "avrdude failed (exit ${rc}): check the programmer cable, the port "
                      "(EBUG_AVRDUDE_PORT) and that the eBug is powered")
endif()
