#include <avr/interrupt.h>
#include <avr/io.h>

#include "board_parts.h"
#include "pin_map.h"

namespace ebug {
namespace firmware {
namespace xmega {

namespace {
volatile uint32_t g_now_ms = 0;
uint8_t g_reset_cause = 0;
}  // namespace

void clock_init() {
  // Keep why we reset before anything else can reset again; the flags are cleared by writing 1.
  const uint8_t status = RST.STATUS;
  RST.STATUS = status;
  g_reset_cause = static_cast<uint8_t>(
      ((status & RST_PORF_bm) ? kResetPowerOn : 0) | ((status & RST_EXTRF_bm) ? kResetExternal : 0) |
      ((status & RST_BORF_bm) ? kResetBrownOut : 0) | ((status & RST_WDRF_bm) ? kResetWatchdog : 0) |
      ((status & RST_PDIRF_bm) ? kResetDebugger : 0) | ((status & RST_SRF_bm) ? kResetSoftware : 0));

  OSC.CTRL |= OSC_RC32MEN_bm | OSC_RC32KEN_bm;
  while (!(OSC.STATUS & OSC_RC32MRDY_bm) || !(OSC.STATUS & OSC_RC32KRDY_bm)) {
  }
  // DFLL reference defaults to the 32.768 kHz RC: it keeps the 32 MHz within ~0.5 % over temperature,
  // which the UART baud rate needs.
  DFLLRC32M.CTRL = DFLL_ENABLE_bm;
  CCP = CCP_IOREG_gc;
  CLK.CTRL = CLK_SCLKSEL_RC32M_gc;
  OSC.CTRL &= static_cast<uint8_t>(~OSC_RC2MEN_bm);

  EBUG_CLOCK_TIMER.PER = pins::kClockPeriodTicks - 1u;
  EBUG_CLOCK_TIMER.INTCTRLA = TC_OVFINTLVL_MED_gc;
  EBUG_CLOCK_TIMER.CTRLA = TC_CLKSEL_DIV64_gc;
}

uint32_t clock_now_ms() {
  const uint8_t sreg = SREG;
  cli();
  const uint32_t now = g_now_ms;
  SREG = sreg;
  return now;
}

uint8_t reset_cause() {
  return g_reset_cause;
}

}  // namespace xmega
}  // namespace firmware
}  // namespace ebug

ISR(EBUG_CLOCK_OVF_vect) {
  ebug::firmware::xmega::g_now_ms = ebug::firmware::xmega::g_now_ms + 1u;
}
