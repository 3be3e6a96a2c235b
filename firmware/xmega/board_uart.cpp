#include <avr/interrupt.h>
#include <avr/io.h>

#include "board_parts.h"
#include "ebug/firmware/byte_ring.h"
#include "pin_map.h"

namespace ebug {
namespace firmware {
namespace xmega {

namespace {

// 128 bytes take 11 ms to arrive at 115200 baud; the main loop drains far more often.
ByteRing<128> g_rx;
// Room for a telemetry frame and a few peer messages queued in one control step.
ByteRing<256> g_tx;

struct BaudSetting {
  uint16_t bsel;  // 12 bits
  int8_t bscale;  // -7..7
};

// The XMEGA fractional baud generator divides fper / 16 by 2^BSCALE * (BSEL + 1) for BSCALE >= 0
// and by 2^BSCALE * BSEL + 1 for BSCALE < 0. Everything is compared in 1/128 units of that divisor,
// which keeps it integral; the setting closest to the ideal divisor wins.
BaudSetting baud_setting(uint32_t fper, uint32_t baud) {
  const uint32_t ideal = (fper * 8u + baud / 2u) / baud;  // 128 * fper / (16 * baud)
  BaudSetting best = {0, 0};
  uint32_t best_error = 0xFFFFFFFFu;
  for (int8_t bscale = -7; bscale <= 7; ++bscale) {
    uint32_t bsel;
    uint32_t divisor;
    if (bscale >= 0) {
      const uint32_t unit = 128u << bscale;
      const uint32_t n = (ideal + unit / 2u) / unit;
      if (n == 0) continue;
      bsel = n - 1u;
      divisor = n * unit;
    } else {
      const uint32_t unit = 128u >> (-bscale);
      if (ideal < 128u) continue;
      bsel = (ideal - 128u + unit / 2u) / unit;
      divisor = bsel * unit + 128u;
    }
    if (bsel > 4095u) continue;
    const uint32_t error = divisor > ideal ? divisor - ideal : ideal - divisor;
    if (error < best_error) {
      best_error = error;
      best.bsel = static_cast<uint16_t>(bsel);
      best.bscale = bscale;
    }
  }
  return best;
}

}  // namespace

void uart_init(uint32_t baud) {
  EBUG_XBEE_PORT.DIRSET = pins::kXbeeTxPin;
  EBUG_XBEE_PORT.OUTSET = pins::kXbeeTxPin;  // idle high before the transmitter takes the pin
  EBUG_XBEE_PORT.DIRCLR = pins::kXbeeRxPin;
  const BaudSetting setting = baud_setting(F_CPU, baud);
  EBUG_XBEE_USART.BAUDCTRLA = static_cast<uint8_t>(setting.bsel & 0xFFu);
  EBUG_XBEE_USART.BAUDCTRLB =
      static_cast<uint8_t>((static_cast<uint8_t>(setting.bscale) << USART_BSCALE_gp) | (setting.bsel >> 8));
  EBUG_XBEE_USART.CTRLC = USART_CMODE_ASYNCHRONOUS_gc | USART_PMODE_DISABLED_gc | USART_CHSIZE_8BIT_gc;
  // Receive at high level: at 115200 baud a byte is lost if it waits 87 us behind a step interrupt chain.
  EBUG_XBEE_USART.CTRLA = USART_RXCINTLVL_HI_gc | USART_DREINTLVL_OFF_gc;
  EBUG_XBEE_USART.CTRLB = USART_RXEN_bm | USART_TXEN_bm;
}

size_t uart_read(uint8_t* buffer, size_t capacity) {
  size_t n = 0;
  while (n < capacity && g_rx.pop(&buffer[n])) ++n;
  return n;
}

size_t uart_write_space() {
  return g_tx.space();
}

size_t uart_write(const uint8_t* data, size_t length) {
  size_t n = 0;
  while (n < length && g_tx.push(data[n])) ++n;
  if (n > 0) {
    // Data-register-empty interrupt on: it drains the ring and turns itself off when empty.
    EBUG_XBEE_USART.CTRLA = USART_RXCINTLVL_HI_gc | USART_DREINTLVL_LO_gc;
  }
  return n;
}

}  // namespace xmega
}  // namespace firmware
}  // namespace ebug

ISR(EBUG_XBEE_RXC_vect) {
  const uint8_t byte = EBUG_XBEE_USART.DATA;
  ebug::firmware::xmega::g_rx.push(byte);  // a full ring counts the loss; the parser resynchronises
}

ISR(EBUG_XBEE_DRE_vect) {
  uint8_t byte;
  if (ebug::firmware::xmega::g_tx.pop(&byte)) {
    EBUG_XBEE_USART.DATA = byte;
  } else {
    EBUG_XBEE_USART.CTRLA = USART_RXCINTLVL_HI_gc | USART_DREINTLVL_OFF_gc;
  }
}
