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

# The per-robot motion parts on their own (scenes in tests/core/avr/motion_cycles.cpp), each within
# its share of the step budgets above: motion_step in the open (5) within half of a normal step
# (16,000), among obstacles (4) within a whole one (32,000); the escape search (1, 2) and
# avoidance of 32 objects (3) within 64,000 and the trap step (6) within 128,000, so that with the
# formation layer the worst case stays within 320,000; diff_drive_command (7) within 8,000; an
# escaping step among 32 objects within R_wf (8, improved escape_at_v_lock) within the trap step's 128,000.
ebug_avr_cycle_bench(ebug-motion-bench
  SOURCES ${PROJECT_SOURCE_DIR}/tests/core/avr/motion_cycles.cpp
  LIBS ebug_core
  BUDGET_MAX 1:64000 2:64000 3:64000 4:32000 5:16000 6:128000 7:8000 8:128000)

# The formation layer's own scenes (tests/core/avr/formation_cycles.cpp).
ebug_avr_cycle_bench(ebug-formation-bench
  SOURCES ${PROJECT_SOURCE_DIR}/tests/core/avr/formation_cycles.cpp
  LIBS ebug_core
  BUDGET_MAX 1:32000 2:32000)
