# Proof that the image checks can fail: a heap-using image must fail the symbol audit, and the core
# image must fail a size budget that is too small for it.
add_executable(ebug-heap-canary ${CMAKE_CURRENT_LIST_DIR}/heap_canary.cpp)
set_target_properties(ebug-heap-canary PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS OFF)
ebug_avr_image(ebug-heap-canary)
add_test(NAME avr_symbols_audit_rejects_heap
  COMMAND ${CMAKE_COMMAND} -DNM=${AVR_NM} -DELF=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/ebug-heap-canary.elf
          -P ${EBUG_AVR_TESTS_DIR}/check_symbols.cmake)
add_test(NAME avr_size_check_rejects_over_budget
  COMMAND ${CMAKE_COMMAND} -DSIZE=${AVR_SIZE} -DELF=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/ebug-core-proof.elf
          -DFLASH_MAX=100 -DRAM_MAX=10 -DEEPROM_MAX=0 -P ${EBUG_AVR_TESTS_DIR}/check_size.cmake)
set_tests_properties(avr_symbols_audit_rejects_heap avr_size_check_rejects_over_budget
  PROPERTIES WILL_FAIL TRUE LABELS "avr")

# Proof that a failed self-check of a cycle bench fails its test.
ebug_avr_cycle_bench(ebug-check-canary SOURCES ${CMAKE_CURRENT_LIST_DIR}/check_canary.cpp)
if(TEST avr_cycles_ebug-check-canary)
  set_tests_properties(avr_cycles_ebug-check-canary PROPERTIES WILL_FAIL TRUE)
endif()
