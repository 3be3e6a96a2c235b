// The ATxmega128A1's AES crypto engine (XMEGA A manual, "AES and DES Crypto Engine"; Atmel
// AVR1318): one AES-128 encryption of a block in place, for the radio signing's CMAC. The key is
// written before every block because after an encryption the KEY register holds the last round
// key. Polled (SRIF), no interrupt, no DMA, no auto-start. Compiled and reviewed against the manual
// only: this project has no XMEGA hardware and simavr has no XMEGA core, so this path has not run
// (the simavr bench measures the portable AES instead; docs/performance.md).
#include <avr/io.h>

#include "board_parts.h"

namespace ebug {
namespace firmware {
namespace xmega {

void aes128_encrypt(const uint8_t key[16], uint8_t block[16]) {
  AES.CTRL = AES_RESET_bm;  // a known state: encryption, no XOR, no auto mode, flags clear
  for (uint8_t i = 0; i < 16; ++i) AES.KEY = key[i];
  for (uint8_t i = 0; i < 16; ++i) AES.STATE = block[i];
  AES.CTRL = AES_START_bm;  // DECRYPT bit clear: encrypt
  while ((AES.STATUS & (AES_SRIF_bm | AES_ERROR_bm)) == 0) {
  }
  for (uint8_t i = 0; i < 16; ++i) block[i] = AES.STATE;  // reading the state clears SRIF
  AES.STATUS = AES_SRIF_bm | AES_ERROR_bm;                // and so does writing ones, in case
}

}  // namespace xmega
}  // namespace firmware
}  // namespace ebug
