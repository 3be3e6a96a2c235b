# The firmware application on the host: driven through HostBoard on a virtual clock.
file(GLOB EBUG_FIRMWARE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
ebug_gtest(firmware_tests SOURCES ${EBUG_FIRMWARE_TEST_SOURCES} LIBS ebug_firmware_host ebug_tool_test_support)
# eeprom_bad_input_test runs the tool itself.
add_dependencies(firmware_tests ebug-eeprom)
target_compile_definitions(firmware_tests PRIVATE EBUG_EEPROM_TOOL="$<TARGET_FILE:ebug-eeprom>")

# ebug-eeprom, end to end: an image it writes reads back with the settings that were asked for;
# bad input fails with a message naming it.
set(EBUG_EEPROM_TOOL $<TARGET_FILE:ebug-eeprom>)
set(EBUG_EEPROM_DIR ${CMAKE_CURRENT_BINARY_DIR}/eeprom)
file(MAKE_DIRECTORY ${EBUG_EEPROM_DIR})
add_test(NAME ebug_eeprom_make
  COMMAND ${EBUG_EEPROM_TOOL} make --set robot_id=5 --set wheel_diameter_mm=41.5 -o ${EBUG_EEPROM_DIR}/robot5.eep)
add_test(NAME ebug_eeprom_show COMMAND ${EBUG_EEPROM_TOOL} show ${EBUG_EEPROM_DIR}/robot5.eep)
set_tests_properties(ebug_eeprom_show PROPERTIES DEPENDS ebug_eeprom_make
  PASS_REGULAR_EXPRESSION "robot5.eep: loaded\nrobot_id = 5\nwheel_diameter_mm = 41.5\n")
# Each refusal must name what it refuses (ebug_expect_failure): a crash or a missing tool fails.
ebug_expect_failure(ebug_eeprom_rejects_out_of_range EXPECT "robot_id=99: must be .*got .99."
  COMMAND ${EBUG_EEPROM_TOOL} make --set robot_id=99 -o ${EBUG_EEPROM_DIR}/bad.eep)
ebug_expect_failure(ebug_eeprom_rejects_unknown_name EXPECT "no setting named 'wheel_size'"
  COMMAND ${EBUG_EEPROM_TOOL} make --set wheel_size=3 -o ${EBUG_EEPROM_DIR}/bad.eep)
file(WRITE ${EBUG_EEPROM_DIR}/erased.eep ":10000000FFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFF00\n:00000001FF\n")
ebug_expect_failure(ebug_eeprom_show_blank EXPECT "erased.eep: .* the robot would run on default settings"
  COMMAND ${EBUG_EEPROM_TOOL} show ${EBUG_EEPROM_DIR}/erased.eep)
set_tests_properties(ebug_eeprom_make ebug_eeprom_show ebug_eeprom_rejects_out_of_range
  ebug_eeprom_rejects_unknown_name ebug_eeprom_show_blank PROPERTIES LABELS "firmware_tests;firmware")

# ebug-eeprom make --key-file / show: the signing key block (tests/firmware/ebug_eeprom_key_test.sh).
add_test(NAME ebug_eeprom_key_file COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ebug_eeprom_key_test.sh ${EBUG_EEPROM_TOOL})
set_tests_properties(ebug_eeprom_key_file PROPERTIES LABELS "firmware_tests")
