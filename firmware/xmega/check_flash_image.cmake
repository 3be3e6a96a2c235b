cmake_minimum_required(VERSION 3.25)
# cmake -DAVRDUDE=... -DPART=x128a1 -DPROGRAMMER=... -DOBJCOPY=avr-objcopy -DHEX=... -DELF=... -DWORK=dir
#       -P check_flash_image.cmake
# What can be checked of the flash path without an eBug on the bench:
#  1. avrdude knows the part: signature 1E 97 4C (ATxmega128A1), programmable over PDI;
#  2. avrdude knows the programmer and it speaks PDI;
#  3. the .hex holds exactly the bytes of the linked image and fits the part's application flash.
execute_process(COMMAND ${AVRDUDE} -p ${PART}/S OUTPUT_VARIABLE part ERROR_VARIABLE part_err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT part MATCHES "signature += 0x1e 0x97 0x4c;")
  message(FATAL_ERROR "avrdude -p ${PART}/S: not the ATxmega128A1 signature\n${part}${part_err}")
endif()
if(NOT part MATCHES "prog_modes += [^;]*PM_PDI")
  message(FATAL_ERROR "avrdude says part ${PART} cannot be programmed over PDI")
endif()
if(NOT part MATCHES "memory \"application\"[^;]*size += (0x[0-9a-fA-F]+|[0-9]+);")
  message(FATAL_ERROR "avrdude -p ${PART}/S: no application flash size")
endif()
math(EXPR app_size "${CMAKE_MATCH_1}")

execute_process(COMMAND ${AVRDUDE} -c ${PROGRAMMER}/S OUTPUT_VARIABLE prog ERROR_VARIABLE prog_err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT prog MATCHES "prog_modes += [^;]*PM_PDI")
  message(FATAL_ERROR "avrdude programmer ${PROGRAMMER} is unknown or has no PDI mode\n${prog}${prog_err}")
endif()

file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${OBJCOPY} -I ihex -O binary ${HEX} ${WORK}/from-hex.bin RESULT_VARIABLE rc1)
execute_process(COMMAND ${OBJCOPY} -O binary -R .eeprom ${ELF} ${WORK}/from-elf.bin RESULT_VARIABLE rc2)
if(NOT rc1 EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "avr-objcopy could not read ${HEX} or ${ELF}")
endif()
file(SHA256 ${WORK}/from-hex.bin hex_sum)
file(SHA256 ${WORK}/from-elf.bin elf_sum)
if(NOT hex_sum STREQUAL elf_sum)
  message(FATAL_ERROR "${HEX} does not hold the bytes of ${ELF}: rebuild the image")
endif()
file(SIZE ${WORK}/from-hex.bin image_size)
if(image_size GREATER app_size)
  message(FATAL_ERROR "image of ${image_size} B does not fit the ${app_size} B application flash of ${PART}")
endif()
message(STATUS "flash path: part ${PART} (PDI, signature 1E 974C), programmer ${PROGRAMMER} (PDI), "
               "image ${image_size} B of ${app_size} B")
