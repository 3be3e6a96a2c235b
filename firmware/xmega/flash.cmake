cmake_minimum_required(VERSION 3.25)
# cmake -DAVRDUDE=... -DPART=x128a1 -DPROGRAMMER=atmelice_pdi -DPORT=usb -DHEX=image.hex
#       [-DPRINT_ONLY=ON] -P flash.cmake
# Writes the image to the eBug over PDI and verifies it (avrdude verifies by default). With
# PRINT_ONLY it prints the command and stops: the CTest that checks what `flash` would run.
foreach(var AVRDUDE PART PROGRAMMER PORT HEX)
  if(NOT ${var})
    message(FATAL_ERROR "flash.cmake: ${var} is not set (is avrdude installed?)")
  endif()
endforeach()
set(command ${AVRDUDE} -p ${PART} -c ${PROGRAMMER} -P ${PORT} -U flash:w:${HEX}:i)
list(JOIN command " " shown)
message("avrdude command: ${shown}")
if(PRINT_ONLY)
  return()
endif()
if(NOT EXISTS ${HEX})
  message(FATAL_ERROR "flash.cmake: ${HEX} does not exist; build ebug-firmware first")
endif()
execute_process(COMMAND ${command} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "avrdude failed (exit ${rc}): check the programmer cable, the port "
                      "(EBUG_AVRDUDE_PORT) and that the eBug is powered")
endif()
