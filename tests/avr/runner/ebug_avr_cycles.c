/* ebug-avr-cycles: runs an AVR bench image in simavr and reports the cycles spent between the
 * image's cycle marks (tests/avr/include/cycle_mark.h), per segment id.
 *
 *   ebug-avr-cycles IMAGE.elf [--max-cycles N] [--budget ID:MAX_MEAN] [--budget-max ID:MAX]
 *
 * Prints one line per segment: id, count, min, mean, max cycles. Exits 1 when the image crashes,
 * runs past --max-cycles, records no segment, reports a failed self-check (bench_check in
 * cycle_mark.h: the image checks what the measured code computed), or a segment exceeds a --budget
 * (mean) or --budget-max (worst case); 2 on bad usage. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_avr.h"
#include "sim_elf.h"
#include "sim_io.h"

#define MAX_SEGMENTS 256
#define MAX_BUDGETS 32
#define GPIOR0_DATA_ADDR 0x3E  /* atmega1284p: GPIOR0 is I/O 0x1E */
#define GPIOR1_DATA_ADDR 0x4A  /* GPIOR1 is I/O 0x2A: the id of a failed self-check */
#define MARK_OVERHEAD_CYCLES 2 /* the two `out` instructions of a begin/end pair */

struct segment {
  uint64_t count, total, min, max;
};

struct budget {
  unsigned id;
  uint64_t limit;
  int worst_case; /* 1: limit applies to max, 0: to mean */
};

static struct segment segments[MAX_SEGMENTS];
static int open_id = -1;
static uint64_t open_cycle;
static int mark_error;
static int checks_failed;

static void on_check_failed(struct avr_t* avr, avr_io_addr_t addr, uint8_t value, void* param) {
  (void)param;
  avr->data[addr] = value;
  if (value != 0) {
    fprintf(stderr, "ebug-avr-cycles: self-check %u failed at cycle %" PRIu64 "\n", value,
            (uint64_t)avr->cycle);
    checks_failed++;
  }
}

static void on_mark(struct avr_t* avr, avr_io_addr_t addr, uint8_t value, void* param) {
  (void)param;
  avr->data[addr] = value;
  if (value != 0) {
    if (open_id >= 0) {
      fprintf(stderr, "ebug-avr-cycles: segment %d opened while %d is open\n", value, open_id);
      mark_error = 1;
    }
    open_id = value;
    open_cycle = avr->cycle;
    return;
  }
  if (open_id < 0) {
    fprintf(stderr, "ebug-avr-cycles: end mark without a begin\n");
    mark_error = 1;
    return;
  }
  uint64_t spent = avr->cycle - open_cycle;
  spent = spent > MARK_OVERHEAD_CYCLES ? spent - MARK_OVERHEAD_CYCLES : 0;
  struct segment* s = &segments[open_id];
  if (s->count == 0 || spent < s->min) s->min = spent;
  if (spent > s->max) s->max = spent;
  s->total += spent;
  s->count++;
  open_id = -1;
}

static int parse_budget(const char* text, int worst_case, struct budget* out) {
  unsigned id;
  unsigned long long limit;
  if (sscanf(text, "%u:%llu", &id, &limit) != 2 || id == 0 || id >= MAX_SEGMENTS) return 0;
  out->id = id;
  out->limit = limit;
  out->worst_case = worst_case;
  return 1;
}

static void usage(void) {
  fprintf(stderr,
          "usage: ebug-avr-cycles IMAGE.elf [--max-cycles N] [--budget ID:MAX_MEAN] [--budget-max ID:MAX]\n"
          "Runs an atmega1284p bench image in simavr and prints cycles per marked segment.\n");
}

int main(int argc, char** argv) {
  const char* image = NULL;
  uint64_t max_cycles = 2000000000ULL;
  struct budget budgets[MAX_BUDGETS];
  int budget_count = 0;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage();
      return 0;
    } else if (strcmp(argv[i], "--max-cycles") == 0 && i + 1 < argc) {
      max_cycles = strtoull(argv[++i], NULL, 10);
    } else if ((strcmp(argv[i], "--budget") == 0 || strcmp(argv[i], "--budget-max") == 0) && i + 1 < argc &&
               budget_count < MAX_BUDGETS) {
      const int worst = strcmp(argv[i], "--budget-max") == 0;
      if (!parse_budget(argv[++i], worst, &budgets[budget_count++])) {
        fprintf(stderr, "ebug-avr-cycles: bad budget '%s' (want ID:CYCLES, ID 1-255)\n", argv[i]);
        return 2;
      }
    } else if (argv[i][0] != '-' && image == NULL) {
      image = argv[i];
    } else {
      usage();
      return 2;
    }
  }
  if (image == NULL) {
    usage();
    return 2;
  }

  elf_firmware_t firmware;
  memset(&firmware, 0, sizeof(firmware));
  if (elf_read_firmware(image, &firmware) != 0) {
    fprintf(stderr, "ebug-avr-cycles: cannot read ELF image %s\n", image);
    return 1;
  }
  if (firmware.mmcu[0] == '\0') {
    fprintf(stderr, "ebug-avr-cycles: %s has no .mmcu section (link tests/avr/include/bench_mcu.c)\n", image);
    return 1;
  }
  avr_t* avr = avr_make_mcu_by_name(firmware.mmcu);
  if (avr == NULL) {
    fprintf(stderr, "ebug-avr-cycles: simavr has no core '%s'\n", firmware.mmcu);
    return 1;
  }
  avr_init(avr);
  avr->log = LOG_ERROR;
  avr_load_firmware(avr, &firmware);
  avr_register_io_write(avr, GPIOR0_DATA_ADDR, on_mark, NULL);
  avr_register_io_write(avr, GPIOR1_DATA_ADDR, on_check_failed, NULL);

  int state = cpu_Running;
  while (state != cpu_Done && state != cpu_Crashed && avr->cycle < max_cycles) {
    state = avr_run(avr);
  }

  int failed = mark_error || checks_failed > 0;
  if (state == cpu_Crashed) {
    fprintf(stderr, "ebug-avr-cycles: %s crashed at cycle %" PRIu64 "\n", image, (uint64_t)avr->cycle);
    failed = 1;
  } else if (state != cpu_Done) {
    fprintf(stderr, "ebug-avr-cycles: %s still running after %" PRIu64 " cycles\n", image, max_cycles);
    failed = 1;
  }

  int any = 0;
  printf("%-8s %8s %12s %12s %12s\n", "segment", "count", "min", "mean", "max");
  for (unsigned id = 1; id < MAX_SEGMENTS; ++id) {
    const struct segment* s = &segments[id];
    if (s->count == 0) continue;
    any = 1;
    printf("%-8u %8" PRIu64 " %12" PRIu64 " %12" PRIu64 " %12" PRIu64 "\n", id, s->count, s->min,
           s->total / s->count, s->max);
  }
  if (!any) {
    fprintf(stderr, "ebug-avr-cycles: %s recorded no cycle marks\n", image);
    failed = 1;
  }
  for (int b = 0; b < budget_count; ++b) {
    const struct segment* s = &segments[budgets[b].id];
    const uint64_t measured = s->count == 0 ? 0 : (budgets[b].worst_case ? s->max : s->total / s->count);
    const char* what = budgets[b].worst_case ? "max" : "mean";
    if (s->count == 0) {
      fprintf(stderr, "ebug-avr-cycles: budget for segment %u, which never ran\n", budgets[b].id);
      failed = 1;
    } else if (measured > budgets[b].limit) {
      fprintf(stderr, "ebug-avr-cycles: segment %u %s %" PRIu64 " cycles exceeds budget %" PRIu64 "\n",
              budgets[b].id, what, measured, budgets[b].limit);
      failed = 1;
    } else {
      printf("budget ok: segment %u %s %" PRIu64 " <= %" PRIu64 "\n", budgets[b].id, what, measured,
             budgets[b].limit);
    }
  }
  avr_terminate(avr);
  return failed;
}
