/* Cycle marks for AVR benchmarks run in simavr (tests/avr/runner/ebug_avr_cycles.c).
 * A bench image writes a segment id to GPIOR0 before the code it measures and 0 after it; the
 * runner records the simulated cycle counter at each write. Two I/O writes cost 2 cycles, which the
 * runner subtracts. Only for the atmega1284p bench images: the XMEGA has no simavr core. */
#ifndef EBUG_CYCLE_MARK_H
#define EBUG_CYCLE_MARK_H

#include <avr/io.h>
#include <stdint.h>

/* The id names the segment in the runner's report; 0 is reserved for "end". */
static inline void cycle_mark_begin(uint8_t segment_id) {
  __asm__ __volatile__("" ::: "memory");
  GPIOR0 = segment_id;
  __asm__ __volatile__("" ::: "memory");
}

static inline void cycle_mark_end(void) {
  __asm__ __volatile__("" ::: "memory");
  GPIOR0 = 0;
  __asm__ __volatile__("" ::: "memory");
}

/* A self-check of a bench: what the measured code computed must be right, or its cycles mean
 * nothing. A failed check writes its id (1-255) to GPIOR1 and the runner fails. */
static inline void bench_check(int ok, uint8_t check_id) {
  if (!ok) {
    GPIOR1 = check_id;
  }
}

/* Ends the simulation: simavr stops when the CPU sleeps with interrupts disabled. */
static inline void cycle_bench_done(void) {
  __asm__ __volatile__("cli");
  for (;;) {
    __asm__ __volatile__("sleep");
  }
}

#endif
