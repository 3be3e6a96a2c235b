// BCH(63,39) over GF(2^6), shortened to 36 bits: the code ARToolKitPlus uses for its ID markers.
#include "ebug/vision/bch_code.h"

#include <array>
#include <stdexcept>

namespace ebug::basestation::vision::bch {
namespace {

constexpr int kFieldOrder = 63;            // multiplicative order of GF(64)
constexpr unsigned kPrimitivePoly = 0x43;  // 1 + x + x^6
constexpr int kSyndromes = 2 * kMaxCorrectableErrors;

struct GaloisField64 {
  std::array<std::uint8_t, 2 * kFieldOrder> exp{};  // doubled so products need no modulo
  std::array<int, 64> log{};

  constexpr GaloisField64() {
    unsigned value = 1;
    for (int i = 0; i < kFieldOrder; ++i) {
      exp[i] = static_cast<std::uint8_t>(value);
      exp[i + kFieldOrder] = static_cast<std::uint8_t>(value);
      log[value] = i;
      value <<= 1;
      if (value & 0x40u) value ^= kPrimitivePoly;
    }
    log[0] = -1;
  }
  constexpr std::uint8_t mul(std::uint8_t a, std::uint8_t b) const {
    return (a == 0 || b == 0) ? 0 : exp[log[a] + log[b]];
  }
  constexpr std::uint8_t div(std::uint8_t a, std::uint8_t b) const {
    return a == 0 ? 0 : exp[log[a] - log[b] + kFieldOrder];
  }
  constexpr std::uint8_t pow_alpha(int power) const {
    return exp[((power % kFieldOrder) + kFieldOrder) % kFieldOrder];
  }
};

constexpr GaloisField64 kField;

using Syndromes = std::array<std::uint8_t, kSyndromes>;

// syndrome_terms[bit][j] = alpha^(bit * (j + 1)): what a set bit adds to syndrome S_(j+1).
struct SyndromeTerms {
  std::array<std::array<std::uint8_t, kSyndromes>, kCodeBits> of_bit{};
  constexpr SyndromeTerms() {
    for (int bit = 0; bit < kCodeBits; ++bit) {
      for (int j = 0; j < kSyndromes; ++j) of_bit[bit][j] = kField.pow_alpha(bit * (j + 1));
    }
  }
};

constexpr SyndromeTerms kSyndromeTerms;

// S_j = r(alpha^j), j = 1..2t.
Syndromes syndromes_of(std::uint64_t received, bool* all_zero) {
  Syndromes s{};
  for (int bit = 0; bit < kCodeBits; ++bit) {
    if (!((received >> bit) & 1u)) continue;
    for (int j = 0; j < kSyndromes; ++j) s[j] ^= kSyndromeTerms.of_bit[bit][j];
  }
  *all_zero = true;
  for (auto v : s) *all_zero = *all_zero && v == 0;
  return s;
}

// Berlekamp-Massey: the error-locator polynomial sigma (sigma[0] = 1) and its degree.
int error_locator(const Syndromes& s, std::array<std::uint8_t, kSyndromes + 1>& sigma) {
  std::array<std::uint8_t, kSyndromes + 1> previous{};
  sigma = {};
  sigma[0] = 1;
  previous[0] = 1;
  int degree = 0;
  int shift = 1;
  std::uint8_t previous_discrepancy = 1;
  for (int n = 0; n < kSyndromes; ++n) {
    std::uint8_t discrepancy = s[n];
    for (int i = 1; i <= degree; ++i) discrepancy ^= kField.mul(sigma[i], s[n - i]);
    if (discrepancy == 0) {
      ++shift;
      continue;
    }
    const auto before = sigma;
    const std::uint8_t scale = kField.div(discrepancy, previous_discrepancy);
    for (int i = 0; i + shift <= kSyndromes; ++i) sigma[i + shift] ^= kField.mul(scale, previous[i]);
    if (2 * degree <= n) {
      degree = n + 1 - degree;
      previous = before;
      previous_discrepancy = discrepancy;
      shift = 1;
    } else {
      ++shift;
    }
  }
  return degree;
}

}  // namespace

std::uint64_t encode_codeword(int id) {
  if (id < 0 || id >= kIdCount) throw std::out_of_range("BCH marker id must be 0..4095");
  const std::uint64_t message = static_cast<std::uint64_t>(id) << kParityBits;
  std::uint64_t remainder = message;
  for (int bit = kCodeBits - 1; bit >= kParityBits; --bit) {
    if ((remainder >> bit) & 1u) remainder ^= static_cast<std::uint64_t>(kGenerator) << (bit - kParityBits);
  }
  return message | remainder;
}

std::uint64_t encode_pattern(int id) {
  return encode_codeword(id) ^ kPrintMask;
}

std::optional<Decoded> decode_pattern(std::uint64_t pattern) {
  std::uint64_t received = (pattern ^ kPrintMask) & kCodeMask;
  bool clean = false;
  const Syndromes s = syndromes_of(received, &clean);
  if (clean) return Decoded{static_cast<int>(received >> kParityBits), 0};

  std::array<std::uint8_t, kSyndromes + 1> sigma{};
  const int degree = error_locator(s, sigma);
  if (degree > kMaxCorrectableErrors) return std::nullopt;

  // Chien search: position p is wrong when sigma(alpha^-p) = 0. Only the 36 positions of the shortened
  // code are searched; fewer roots there than the locator's degree means the word is not correctable.
  std::array<std::uint8_t, kSyndromes + 1> terms = sigma;  // sigma_i * alpha^(-p i), starting at p = 0
  int roots = 0;
  for (int position = 0; position < kCodeBits; ++position) {
    std::uint8_t value = 0;
    for (int i = 0; i <= degree; ++i) value ^= terms[i];
    if (value == 0) {
      received ^= std::uint64_t{1} << position;
      ++roots;
    }
    for (int i = 1; i <= degree; ++i) terms[i] = kField.mul(terms[i], kField.pow_alpha(-i));
  }
  if (roots != degree) return std::nullopt;
  const int id = static_cast<int>(received >> kParityBits);
  if (encode_codeword(id) != received) return std::nullopt;
  return Decoded{id, degree};
}

}  // namespace ebug::basestation::vision::bch
