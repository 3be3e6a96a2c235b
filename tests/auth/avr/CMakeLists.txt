# The radio authentication on the eBug (ebug preset): an ATxmega128A1 image that links ebug::auth
# the way the firmware does (symbol audit, its own flash / RAM share, apart from the protocol's
# 8 KiB), and the simavr bench that runs the FIPS-197 and RFC 4493 vectors on the AVR and counts
# the cycles of verifying a DRIVE_BATCH and signing a TELEMETRY (software AES; docs/performance.md).
ebug_avr_proof_image(ebug-auth-proof
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/auth_proof.cpp
  LIBS ebug_auth
  FLASH_MAX 16384 RAM_MAX 1024)
# ebug::auth's own budget: 2.5 KiB of flash (CMAC, signed trailer, window, and the portable AES with
# its 256-byte S-box, which the firmware does not link: it uses the XMEGA's engine) and 64 B of
# static RAM (none of its own: keys and windows are the caller's).
ebug_avr_share_check(auth-in-proof IMAGE ebug-auth-proof NAMESPACE ebug::auth FLASH_MAX 2560 RAM_MAX 64)
ebug_avr_share_check(auth-rejects-over-budget IMAGE ebug-auth-proof NAMESPACE ebug::auth
  FLASH_MAX 256 RAM_MAX 64 EXPECT_FAILURE "over budget: flash [0-9]+ > 256")

# Budgets (max of a segment, cycles): key expansion 1, one block 2, subkeys 3 within 12,000 each;
# a 64-byte CMAC (5 blocks) 4 within 60,000; verifying a 16-robot DRIVE_BATCH 5 (6 blocks plus
# the CRC) within 80,000 (2.5 ms at 32 MHz, half a 20 Hz tick's share of the loop would be 25 ms);
# signing a TELEMETRY 6 (3 blocks) within 40,000; the window 7 within 400.
ebug_avr_cycle_bench(ebug-auth-bench
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/auth_cycle_bench.cpp
  LIBS ebug_auth
  BUDGET_MAX 1:12000 2:12000 3:12000 4:60000 5:80000 6:40000 7:400)
