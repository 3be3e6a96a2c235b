# simavr cycle counts of the firmware application (AVR build; included from firmware/CMakeLists.txt
# because the AVR build's tests/CMakeLists.txt only adds tests/avr). Budgets are what the real
# time needs at 32 MHz, with room for the +-10 % proxy error: a 1 ms stepper update within
# 4000 cycles (12.5 % of a millisecond), an idle pass within 4000, a DRIVE frame within 40000
# (the 1.25 ms it takes to arrive at 115200 baud), a telemetry pass within 40000 and the onboard
# control step within 800000 (half of the 50 ms period at 20 Hz).
ebug_avr_cycle_bench(ebug-firmware-bench
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/firmware_bench.cpp
  LIBS ebug_firmware_app
  BUDGET 1:4000 2:4000 4:40000 5:40000
  BUDGET_MAX 3:800000)
