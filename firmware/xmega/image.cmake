# The eBug image (AVR build only): build/<preset>/bin/ebug-firmware.elf, .hex, .map, its size and
# symbol checks, and the `flash` target with the checks of its avrdude command.
file(GLOB EBUG_XMEGA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
add_executable(ebug-firmware ${EBUG_XMEGA_SOURCES})
target_link_libraries(ebug-firmware PRIVATE ebug_firmware_app)
set_target_properties(ebug-firmware PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
set(EBUG_XBEE_BAUD 115200 CACHE STRING "Baud rate of the eBug's USART to the XBee (the radio's BD setting must match)")
target_compile_definitions(ebug-firmware PRIVATE EBUG_XBEE_BAUD=${EBUG_XBEE_BAUD}UL)
ebug_avr_image(ebug-firmware)
# Issue budget: flash <= 64 KiB of the 128, static RAM (data + bss) <= 4 KiB of the 8; the rest of
# the RAM is the stack.
ebug_avr_image_checks(ebug-firmware FLASH_MAX 65536 RAM_MAX 4096 EEPROM_MAX 2048)
# The protocol's own budget (its issue: 8 KiB flash, 512 B static RAM), as the firmware links it.
ebug_avr_share_check(protocol-in-firmware IMAGE ebug-firmware NAMESPACE ebug::protocol
  FLASH_MAX 8192 RAM_MAX 512)

# The radio signing's own share (ebug::auth: CMAC, signed trailer, replay window; the AES is the
# XMEGA's engine, so no software AES is linked here): 1.5 KiB of flash, no static RAM of its own
# (the key, subkey and windows are the App's). tests/auth/avr checks it with the software AES.
ebug_avr_share_check(auth-in-firmware IMAGE ebug-firmware NAMESPACE ebug::auth FLASH_MAX 1536 RAM_MAX 64)

# --- flash: avrdude over PDI ------------------------------------------------------------------
find_program(EBUG_AVRDUDE avrdude)
set(EBUG_AVRDUDE_PART "x128a1" CACHE STRING "avrdude part id of the eBug MCU")
set(EBUG_AVRDUDE_PROGRAMMER "atmelice_pdi" CACHE STRING "avrdude programmer (-c), a PDI one")
set(EBUG_AVRDUDE_PORT "usb" CACHE STRING "avrdude port (-P)")
set(EBUG_EEPROM_IMAGE "" CACHE FILEPATH
  "Settings image (Intel HEX from the host tool ebug-eeprom) that `flash` also writes; empty: EEPROM untouched")
set(EBUG_FIRMWARE_HEX ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/ebug-firmware.hex)
set(EBUG_FLASH_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/flash.cmake)
set(EBUG_FLASH_ARGS -DAVRDUDE=${EBUG_AVRDUDE} -DPART=${EBUG_AVRDUDE_PART} -DPROGRAMMER=${EBUG_AVRDUDE_PROGRAMMER}
    -DPORT=${EBUG_AVRDUDE_PORT} -DHEX=${EBUG_FIRMWARE_HEX} -DEEPROM=${EBUG_EEPROM_IMAGE})
add_custom_target(flash
  COMMAND ${CMAKE_COMMAND} ${EBUG_FLASH_ARGS} -P ${EBUG_FLASH_SCRIPT}
  DEPENDS ebug-firmware
  COMMENT "Flashing ebug-firmware.hex with ${EBUG_AVRDUDE_PROGRAMMER} on ${EBUG_AVRDUDE_PORT}"
  USES_TERMINAL)

# The flash path without hardware: the exact command the target runs, the part and programmer as
# avrdude knows them, and the .hex against the part's application flash.
add_test(NAME firmware_flash_command
  COMMAND ${CMAKE_COMMAND} ${EBUG_FLASH_ARGS} -DEEPROM= -DPRINT_ONLY=ON -P ${EBUG_FLASH_SCRIPT})
string(REGEX REPLACE "([.+])" "\\\\\\1" _hex_regex "${EBUG_FIRMWARE_HEX}")
set_tests_properties(firmware_flash_command PROPERTIES LABELS "avr;firmware" PASS_REGULAR_EXPRESSION
  "avrdude command: [^ ]*avrdude -p ${EBUG_AVRDUDE_PART} -c ${EBUG_AVRDUDE_PROGRAMMER} -P ${EBUG_AVRDUDE_PORT} -U flash:w:${_hex_regex}:i\n")
add_test(NAME firmware_flash_command_with_eeprom
  COMMAND ${CMAKE_COMMAND} ${EBUG_FLASH_ARGS} -DEEPROM=robot3.eep -DPRINT_ONLY=ON -P ${EBUG_FLASH_SCRIPT})
set_tests_properties(firmware_flash_command_with_eeprom PROPERTIES LABELS "avr;firmware" PASS_REGULAR_EXPRESSION
  "-U flash:w:${_hex_regex}:i -U eeprom:w:robot3\\.eep:i\n")
add_test(NAME firmware_flash_image_fits_part
  COMMAND ${CMAKE_COMMAND} -DAVRDUDE=${EBUG_AVRDUDE} -DPART=${EBUG_AVRDUDE_PART}
          -DPROGRAMMER=${EBUG_AVRDUDE_PROGRAMMER} -DOBJCOPY=${AVR_OBJCOPY} -DHEX=${EBUG_FIRMWARE_HEX}
          -DELF=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/ebug-firmware.elf -DWORK=${CMAKE_CURRENT_BINARY_DIR}/flash-check
          -P ${CMAKE_CURRENT_LIST_DIR}/check_flash_image.cmake)
set_tests_properties(firmware_flash_image_fits_part PROPERTIES LABELS "avr;firmware")
