# The protocol on the eBug (ebug preset): an ATxmega128A1 image that links the protocol the way the
# firmware uses it (symbol audit, size ceiling), and the simavr cycle bench of the parser.
# Whole image (protocol + the core it encodes + libgcc); the protocol's own share is reported in
# docs/performance.md.
ebug_avr_proof_image(ebug-protocol-proof
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/protocol_proof.cpp
  LIBS ebug_protocol
  FLASH_MAX 16384 RAM_MAX 2560)

# 4 frames of 112 bytes (AP=2) / 107 bytes (AP=1) per parse segment: <= 60 cycles per byte.
ebug_avr_cycle_bench(ebug-protocol-bench
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/protocol_cycle_bench.cpp
  LIBS ebug_protocol
  BUDGET 1:26880 2:25680)
