// libFuzzer target for the E201-9B BiSS-C codec. Input layout:
//   byte 0      layout: bit 0 active-high status, bits 1-2 position width (20, 26, 32, 17 bits)
//   bytes 1-4   fragment lengths, cycled: each read is 1 + (byte % 32) bytes
//   the rest    the byte stream "from the interface", fed in those fragments
// Invariants checked (a failure aborts, which libFuzzer reports as a crash):
//   - the line buffer never exceeds kMaxLineBytes;
//   - no reply completes without a line end in the same read (an overflow is the one exception);
//   - a decoded position fits the layout's width, its angle lies in [0, 360);
//   - an ok frame has a matching CRC and no error bit, any other reply carries a message;
//   - the replies do not depend on how the stream was cut into reads;
//   - builder → decoder round-trips the position and flags taken from the input;
//   - decoding with an arbitrary, unvalidated layout never shifts out of range (UBSan).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "devices/codecs/e201_codec.h"

using namespace ps;

namespace {

void check(bool condition) {
  if (!condition) std::abort();
}

BissLayout layoutFrom(std::uint8_t flags) {
  static constexpr int kWidths[4] = {20, 26, 32, 17};
  BissLayout layout;
  layout.positionBits = kWidths[(flags >> 1) & 3U];
  layout.errorBitOffset = layout.positionBits;
  layout.warningBitOffset = layout.positionBits + 1;
  layout.crcOffset = layout.positionBits + 2;
  layout.crcCoveredBits = layout.positionBits + 2;
  layout.statusActiveLow = (flags & 1U) == 0U;
  return layout;
}

void checkReply(const E201Reply& r, const BissLayout& layout) {
  const bool decoded = r.status == E201Status::kOk || r.status == E201Status::kCrcMismatch ||
                       r.status == E201Status::kErrorBit;
  check(r.ok() == r.message.empty());
  check(r.line.size() <= E201Codec::kMaxLineBytes);
  check((r.status == E201Status::kNotConnected) == (r.line == E201Codec::kNotConnectedLine));
  if (!decoded) return;
  check(r.line.size() == 16);
  check(r.frame.position < (std::uint64_t{1} << layout.positionBits));
  check(r.frame.angleDeg >= 0.0 && r.frame.angleDeg < 360.0);
  if (r.ok()) check(r.frame.crcReceived == r.frame.crcExpected && !r.frame.error);
}

std::vector<E201Reply> run(const BissLayout& layout, std::string_view stream,
                           const std::uint8_t* cuts) {
  E201Codec codec(layout);
  check(codec.layoutError().empty());
  std::vector<E201Reply> all;
  for (size_t at = 0, k = 0; at < stream.size(); ++k) {
    const size_t length = cuts ? 1 + cuts[k % 4] % 32 : stream.size();
    const std::string_view fragment = stream.substr(at, length);
    at += fragment.size();
    const auto replies = codec.feed(fragment);
    check(codec.bufferedBytes() <= E201Codec::kMaxLineBytes);
    size_t lineEnds = 0;
    for (char c : fragment) lineEnds += (c == '\r' || c == '\n') ? 1 : 0;
    size_t terminated = 0;
    for (const auto& r : replies) {
      if (r.status != E201Status::kOverflow) ++terminated;
      checkReply(r, layout);
      all.push_back(r);
    }
    check(terminated <= lineEnds);
  }
  return all;
}

bool sameReplies(const std::vector<E201Reply>& a, const std::vector<E201Reply>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].status != b[i].status || a[i].line != b[i].line || a[i].message != b[i].message ||
        a[i].frame.raw != b[i].frame.raw)
      return false;
  }
  return true;
}

void roundTrip(const BissLayout& layout, const std::uint8_t* data, size_t size) {
  std::uint64_t position = 0;
  for (size_t i = 0; i < size && i < 8; ++i) position = (position << 8) | data[i];
  const bool error = size > 8 && (data[8] & 1U) != 0U;
  const bool warning = size > 8 && (data[8] & 2U) != 0U;
  const std::string line = E201Codec::buildLine(position, error, warning, layout, "");
  const E201Reply reply = E201Codec::decodeLine(line, layout);
  check(reply.status == (error ? E201Status::kErrorBit : E201Status::kOk));
  check(reply.frame.position == (position & ((std::uint64_t{1} << layout.positionBits) - 1)));
  check(reply.frame.warning == warning && reply.frame.error == error);
  const E201Reply corrupt = E201Codec::decodeLine(
      E201Codec::buildLine(position, error, warning, layout, "", true), layout);
  check(corrupt.status == E201Status::kCrcMismatch);
}

// Arbitrary field offsets and widths, not validated: the decoder must stay defined.
void arbitraryLayout(const std::uint8_t* data, size_t size) {
  if (size < 10) return;
  BissLayout layout;
  const auto pick = [&](size_t i) { return static_cast<int>(data[i] % 80) - 4; };
  layout.positionBits = pick(0);
  layout.positionOffset = pick(1);
  layout.errorBitOffset = pick(2);
  layout.warningBitOffset = pick(3);
  layout.crcOffset = pick(4);
  layout.crcCoveredOffset = pick(5);
  layout.crcCoveredBits = pick(6);
  std::uint64_t raw = 0;
  for (size_t i = 2; i < 10; ++i) raw = (raw << 8) | data[i];
  const BissFrame frame = E201Codec::decodeFrame(raw, layout);
  (void)E201Codec::buildFrame(raw, true, false, layout);
  if (layout.validate().empty()) check(frame.angleDeg >= 0.0 && frame.angleDeg < 360.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  arbitraryLayout(data, size);
  if (size < 5) return 0;
  const BissLayout layout = layoutFrom(data[0]);
  const std::uint8_t* cuts = data + 1;
  const std::string_view stream(reinterpret_cast<const char*>(data) + 5, size - 5);
  const auto fragmented = run(layout, stream, cuts);
  const auto whole = run(layout, stream, nullptr);
  check(sameReplies(fragmented, whole));
  roundTrip(layout, data + 5, size - 5);
  return 0;
}
