// A base-10 logarithm for the velocity controller (eq. 5 takes log10 of |e_forward| + 1 every step).
#ifndef EBUG_CORE_FAST_LOG_H
#define EBUG_CORE_FAST_LOG_H

namespace ebug {
namespace core {

// log10(x) for positive normal x by the exponent bits and a short series for the mantissa: on the
// AVR ~2,300 cycles against ~2,900 for log10f (docs/performance.md). Within 2e-7 * max(1, |log10 x|)
// of the exact value, subnormal inputs too. Zero, negative, infinite and NaN inputs give exactly what
// log10f gives (-inf, NaN, +inf, NaN).
float log10_fast(float x);

}  // namespace core
}  // namespace ebug

#endif
