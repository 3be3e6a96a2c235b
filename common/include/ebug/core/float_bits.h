// Float comparisons done on the IEEE-754 bit patterns, for the motion parts of the core: an integer
// compare costs a few AVR cycles and bytes against ~50 cycles and a call for a float compare.
#ifndef EBUG_CORE_FLOAT_BITS_H
#define EBUG_CORE_FLOAT_BITS_H

#include <stdint.h>
#include <string.h>

namespace ebug {
namespace core {

// a < b for a positive (or +0) b and any a but NaN, the bit patterns compared as signed integers (a
// negative a is a negative integer). A NaN b (sign clear) counts as above every number.
inline bool below_positive(float a, float positive_b) {
  int32_t a_bits = 0;
  int32_t b_bits = 0;
  memcpy(&a_bits, &a, sizeof a_bits);
  memcpy(&b_bits, &positive_b, sizeof b_bits);
  return a_bits < b_bits;
}

}  // namespace core
}  // namespace ebug

#endif
