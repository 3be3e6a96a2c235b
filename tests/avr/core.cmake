# The core on the eBug: an ATxmega128A1 image that links all of it (proof that it builds without
# heap or exceptions and fits), and an atmega1284p bench image for simavr cycle counts.
add_executable(ebug-core-proof ${CMAKE_CURRENT_LIST_DIR}/core_proof.cpp)
target_link_libraries(ebug-core-proof PRIVATE ebug_core)
set_target_properties(ebug-core-proof PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS OFF)
ebug_avr_image(ebug-core-proof)
# Core budgets: flash <= 24 KiB, static RAM <= 1.5 KiB (16 robots, 32 objects).
ebug_avr_image_checks(ebug-core-proof FLASH_MAX 24576 RAM_MAX 1536)

ebug_avr_cycle_bench(ebug-core-bench
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/core_bench.cpp
  LIBS ebug_core)
