#pragma once
// The 6-bit CRC of a BiSS-C single-cycle data frame: polynomial x^6 + x + 1 (0x43), start value
// 0, data shifted in most significant bit first. The encoder transmits the complement of this
// value; the caller inverts (BissLayout::crcInverted), so this function stays the plain CRC.
#include <cstdint>

namespace ps {

inline constexpr std::uint8_t kBissCrcPolynomial = 0x43;  // x^6 + x + 1, bit 6 included
inline constexpr int kBissCrcBits = 6;

// CRC over the `bitCount` low bits of `bits` (the most significant of them first).
// bitCount is clamped to 0..64.
[[nodiscard]] std::uint8_t bissCrc6(std::uint64_t bits, int bitCount);

}  // namespace ps
