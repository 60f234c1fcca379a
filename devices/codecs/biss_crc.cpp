#include "devices/codecs/biss_crc.h"

namespace ps {

std::uint8_t bissCrc6(std::uint64_t bits, int bitCount) {
  if (bitCount < 0) bitCount = 0;
  if (bitCount > 64) bitCount = 64;
  // Shift register form: feed each data bit into the register's top, reduce by the polynomial
  // whenever a 1 falls out. Equivalent to (data · x^6) mod g(x).
  unsigned crc = 0;
  for (int i = bitCount - 1; i >= 0; --i) {
    const unsigned in = static_cast<unsigned>((bits >> i) & 1U);
    const unsigned top = (crc >> 5) & 1U;
    crc = (crc << 1) & 0x3FU;
    if ((top ^ in) != 0U) crc ^= (kBissCrcPolynomial & 0x3FU);
  }
  return static_cast<std::uint8_t>(crc);
}

}  // namespace ps
