# The core on the eBug: an ATxmega128A1 image that links all of it (proof that it builds without
# heap or exceptions and fits), and an atmega1284p bench image for simavr cycle counts.
# Core budgets of the core issue: flash <= 24 KiB, static RAM <= 1.5 KiB (16 robots, 32 objects).
ebug_avr_proof_image(ebug-core-proof
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/core_proof.cpp
  LIBS ebug_core
  FLASH_MAX 24576 RAM_MAX 1536)

# Cycle budgets: a normal step (3 robots, 16 objects) <= 32,000 cycles (1 ms at 32 MHz); the
# worst-case step (escape search + morph evaluation) <= 320,000.
ebug_avr_cycle_bench(ebug-core-bench
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/core_bench.cpp
  LIBS ebug_core
  BUDGET_MAX 2:32000 5:32000 4:320000)
target_include_directories(ebug-core-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/bench)

# The per-robot motion parts on their own (scenes in tests/core/avr/motion_cycles.cpp).
ebug_avr_cycle_bench(ebug-motion-bench
  SOURCES ${PROJECT_SOURCE_DIR}/tests/core/avr/motion_cycles.cpp
  LIBS ebug_core)

# The formation layer's own scenes (tests/core/avr/formation_cycles.cpp).
ebug_avr_cycle_bench(ebug-formation-bench
  SOURCES ${PROJECT_SOURCE_DIR}/tests/core/avr/formation_cycles.cpp
  LIBS ebug_core
  BUDGET_MAX 1:32000 2:32000)
