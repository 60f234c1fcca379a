#include "emulator/encoder_responder.h"

#include <cmath>
#include <utility>

#include "units.h"

namespace ps::emu {

EncoderResponder::EncoderResponder(EmulatedShaft& shaft, const FaultSet& faults, std::uint64_t seed,
                                   std::string lineEnd)
    : m_shaft(shaft), m_faults(faults), m_rng(seed), m_lineEnd(std::move(lineEnd)) {}

std::uint64_t EncoderResponder::positionFromDeg(double thetaDeg) {
  constexpr std::int64_t kCounts = std::int64_t{1} << kEncoderBits;
  const std::int64_t counts = std::llround(thetaDeg / kCountDeg) % kCounts;
  return static_cast<std::uint64_t>(counts < 0 ? counts + kCounts : counts);
}

std::string EncoderResponder::feed(std::string_view bytes, double tS) {
  std::string out;
  for (const char c : bytes)
    if (c == E201Codec::kPollByte) out += reply(tS);
  return out;
}

void EncoderResponder::freeze(double tS) { m_frozenLine = frameLine(tS, false); }

std::string EncoderResponder::reply(double tS) {
  if (m_faults.has(Fault::kEncoderSilence)) return {};
  // The interface itself answers, without a frame: no encoder head on its BiSS side.
  if (m_faults.has(Fault::kEncoderDisconnected))
    return std::string(E201Codec::kNotConnectedLine) + m_lineEnd;
  if (m_faults.has(Fault::kEncoderGarbage)) return garbageLine();
  if (m_faults.has(Fault::kEncoderPartial))
    return frameLine(tS, false).substr(0, E201Codec::kFrameHexDigits / 2);
  if (m_faults.has(Fault::kEncoderBadCrc)) return frameLine(tS, true);
  if (m_faults.has(Fault::kEncoderFrozen) && !m_frozenLine.empty()) return m_frozenLine;
  return frameLine(tS, false);
}

std::string EncoderResponder::frameLine(double tS, bool corruptCrc) {
  const std::uint64_t position = positionFromDeg(m_shaft.measureDeg(tS));
  return E201Codec::buildLine(position, false, false, m_layout, m_lineEnd, corruptCrc);
}

std::string EncoderResponder::garbageLine() {
  // Sixteen characters outside 0-9 A-F a-f: the right length, never a frame.
  static constexpr std::string_view kJunk = "GHIJKLMNOPQRSTUVWXYZghijklmnopqrstuvwxyz!#%&*+-/<=>@";
  std::uniform_int_distribution<std::size_t> pick(0, kJunk.size() - 1);
  std::string line;
  for (int i = 0; i < E201Codec::kFrameHexDigits; ++i) line += kJunk[pick(m_rng)];
  return line + m_lineEnd;
}

}  // namespace ps::emu
