// The ARToolKitPlus BCH(36,12) ID-marker code, bit-compatible with ARToolKitPlus: 4096 IDs, minimum
// distance 9, up to 4 wrong cells corrected. A "pattern" is the 36-bit word as printed (codeword XOR
// kPrintMask); bit i of it is cell 35 - i of the 6x6 data grid, row by row from the top-left, 1 = white.
#ifndef EBUG_VISION_BCH_CODE_H
#define EBUG_VISION_BCH_CODE_H

#include <cstdint>
#include <optional>

namespace ebug::basestation::vision::bch {

constexpr int kIdCount = 4096;
constexpr int kCodeBits = 36;
constexpr int kDataBits = 12;
constexpr int kParityBits = 24;
constexpr int kMaxCorrectableErrors = 4;
constexpr int kGridCells = 6;  // the data grid is kGridCells x kGridCells
// g(x) of degree 24, bit i = coefficient of x^i.
constexpr std::uint32_t kGenerator = 0x1DB2777u;
constexpr std::uint64_t kPrintMask = 0x8F80B8750ull;
constexpr std::uint64_t kCodeMask = (std::uint64_t{1} << kCodeBits) - 1;

struct Decoded {
  int id;
  int corrected_errors;  // cells that were wrong, 0..kMaxCorrectableErrors
};

// The systematic codeword of `id` (0..4095): parity in bits 0-23, the ID in bits 24-35.
std::uint64_t encode_codeword(int id);

// The printed pattern of `id`: encode_codeword(id) ^ kPrintMask.
std::uint64_t encode_pattern(int id);

// Decodes a printed pattern with the algebraic BCH decoder (syndromes, Berlekamp-Massey, Chien search).
// Returns nothing when more than kMaxCorrectableErrors cells are wrong and the word is not correctable.
std::optional<Decoded> decode_pattern(std::uint64_t pattern);

// The grid cell (row-major index 0..35 from the top-left) that carries bit `bit` of a pattern.
constexpr int cell_of_bit(int bit) {
  return kCodeBits - 1 - bit;
}

}  // namespace ebug::basestation::vision::bch

#endif
