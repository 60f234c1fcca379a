// The E201-9B BiSS-C codec (docs/architecture.md, The real rig): the poll byte, the incremental
// line reader over recorded byte streams (CR LF, LF, CR; split, merged, byte at a time), the
// data sheet's worked example on its 17-byte CR line, the LF of a CR LF in the next read, the
// interface's "Encoder BiSS timeout error", validation, the 6-bit CRC against a reference written
// here from the polynomial's definition, decoding and the frame builder, every error path and
// the buffer bound.
#include <QtTest>

#include <random>
#include <string>
#include <vector>

#include "codec_support.h"
#include "devices/codecs/biss_crc.h"
#include "devices/codecs/e201_codec.h"

using namespace ps;

namespace {

using ps::test::str;

// Reference CRC, independent of the implementation: the remainder of data(x)·x^6 divided by
// g(x) = x^6 + x + 1, by long division on an explicit list of coefficients.
unsigned referenceCrc6(std::uint64_t data, int bits) {
  std::vector<int> coeff;  // highest degree first: the data bits, then six zeros
  for (int i = bits - 1; i >= 0; --i) coeff.push_back(int((data >> i) & 1U));
  coeff.insert(coeff.end(), 6, 0);
  const int g[7] = {1, 0, 0, 0, 0, 1, 1};  // x^6 + x + 1, highest degree first
  for (size_t i = 0; i + 6 < coeff.size(); ++i) {
    if (coeff[i] == 0) continue;
    for (int k = 0; k < 7; ++k) coeff[i + size_t(k)] ^= g[k];
  }
  unsigned rest = 0;
  for (size_t i = coeff.size() - 6; i < coeff.size(); ++i) rest = (rest << 1) | unsigned(coeff[i]);
  return rest;
}

std::vector<E201Reply> feedAll(E201Codec& codec, const std::string& stream, size_t fragment) {
  std::vector<E201Reply> all;
  for (size_t at = 0; at < stream.size(); at += fragment) {
    for (auto& r : codec.feed(std::string_view(stream).substr(at, fragment))) all.push_back(r);
  }
  return all;
}

// Three frames as the interface sends them, merged in one stream (positions 0x12345, 0, max).
const std::string kRecorded = "12345CD000000000\r\n00000FA000000000\r\nFFFFFCB000000000\r\n";

// The worked example of RLS's data sheet E201D01_10, as the issue quotes it: the line
// `c004c9ba71753000` reads position 0x19374E2, status 0x03 and CRC 0x2A (x^6 + x + 1, sent
// inverted) with 26 position bits and 2 status bits. In the frame they sit 15 bits below its
// top (bits 48..23, the status bits 22..21, the CRC 20..15), the CRC covering the 28 bits of
// position and status: the layout BissLayout expresses with these offsets.
constexpr char kDataSheetLine[] = "c004c9ba71753000";
BissLayout dataSheetLayout() {
  BissLayout layout;
  layout.positionBits = 26;
  layout.positionOffset = 15;
  layout.errorBitOffset = 41;
  layout.warningBitOffset = 42;
  layout.crcOffset = 43;
  layout.crcCoveredOffset = 15;
  layout.crcCoveredBits = 28;
  return layout;
}

const std::string kNotConnected(E201Codec::kNotConnectedLine);

}  // namespace

class TestE201Codec : public QObject {
  Q_OBJECT

 private slots:
  void pollByteIsFour() { QCOMPARE(E201Codec::kPollByte, '4'); }

  // x^k · x^6 mod (x^6 + x + 1), worked by hand: x^6 = x + 1, then multiply by x and replace
  // x^6 again at each step.
  void crcKnownAnswers_data() {
    QTest::addColumn<int>("k");
    QTest::addColumn<uint>("crc");
    QTest::newRow("x^6 = x+1") << 0 << 0x03u;
    QTest::newRow("x^7 = x^2+x") << 1 << 0x06u;
    QTest::newRow("x^8 = x^3+x^2") << 2 << 0x0Cu;
    QTest::newRow("x^9 = x^4+x^3") << 3 << 0x18u;
    QTest::newRow("x^10 = x^5+x^4") << 4 << 0x30u;
    QTest::newRow("x^11 = x^5+x+1") << 5 << 0x23u;
    QTest::newRow("x^12 = x^2+1") << 6 << 0x05u;
    QTest::newRow("x^13 = x^3+x") << 7 << 0x0Au;
  }
  void crcKnownAnswers() {
    QFETCH(int, k);
    QFETCH(uint, crc);
    QCOMPARE(uint(bissCrc6(std::uint64_t{1} << k, k + 1)), crc);
    QCOMPARE(referenceCrc6(std::uint64_t{1} << k, k + 1), crc);
    QCOMPARE(uint(bissCrc6(0, 22)), 0u);
  }

  void crcMatchesReferenceOnRandomData() {
    std::mt19937_64 rng(6);
    for (int trial = 0; trial < 20000; ++trial) {
      const int bits = 1 + int(rng() % 64);
      const std::uint64_t data = bits == 64 ? rng() : rng() & ((std::uint64_t{1} << bits) - 1);
      QCOMPARE(uint(bissCrc6(data, bits)), referenceCrc6(data, bits));
    }
  }

  // Frame 0x12345CD000000000: position 0x12345, nE = nW = 1 (no error, no warning), CRC over
  // the 22 bits 0x48D17 is 0x32, sent inverted as 0x0D.
  void decodesAKnownFrame() {
    const E201Reply reply = E201Codec::decodeLine("12345CD000000000", BissLayout{});
    QVERIFY2(reply.ok(), reply.message.c_str());
    QCOMPARE(reply.frame.position, std::uint64_t{0x12345});
    QVERIFY(!reply.frame.error);
    QVERIFY(!reply.frame.warning);
    QCOMPARE(uint(reply.frame.crcReceived), 0x0Du);
    QCOMPARE(referenceCrc6(0x48D17, 22) ^ 0x3Fu, 0x0Du);
    QCOMPARE(reply.frame.angleDeg, 0x12345 / 1048576.0 * 360.0);
    QCOMPARE(E201Codec::buildLine(0x12345, false, false, BissLayout{}),
             std::string("12345CD000000000\r"));  // CR alone by default, as the data sheet's line
    QCOMPARE(E201Codec::buildLine(0x12345, false, false, BissLayout{}, "\r\n"),
             std::string("12345CD000000000\r\n"));
  }

  // The data sheet's example on the line the interface sends: 16 digits and CR, 17 bytes.
  void decodesTheDataSheetExampleOnItsSeventeenByteLine() {
    const BissLayout layout = dataSheetLayout();
    QCOMPARE(layout.validate(), std::string());
    const std::string line = std::string(kDataSheetLine) + "\r";
    QCOMPARE(line.size(), std::size_t(17));
    E201Codec codec(layout);
    const std::vector<E201Reply> replies = codec.feed(line);
    QCOMPARE(replies.size(), std::size_t(1));
    const E201Reply& reply = replies.front();
    QVERIFY2(reply.ok(), reply.message.c_str());
    QCOMPARE(reply.line, std::string(kDataSheetLine));
    QCOMPARE(reply.frame.position, std::uint64_t{0x19374E2});
    QCOMPARE((reply.frame.raw >> 21) & 3U, std::uint64_t{0x03});  // status: nE = nW = 1
    QVERIFY(!reply.frame.error);
    QVERIFY(!reply.frame.warning);
    QCOMPARE(uint(reply.frame.crcReceived), 0x2Au);
    QCOMPARE(uint(reply.frame.crcExpected), 0x2Au);
    QCOMPARE(referenceCrc6((std::uint64_t{0x19374E2} << 2) | 0x03U, 28) ^ 0x3Fu, 0x2Au);
    QCOMPARE(codec.bufferedBytes(), std::size_t(0));
    // The same frame with CR LF, and the builder gives the data sheet's frame back.
    const std::vector<E201Reply> crlf = codec.feed(std::string(kDataSheetLine) + "\r\n");
    QCOMPARE(crlf.size(), std::size_t(1));
    QVERIFY(crlf.front().ok());
    QCOMPARE(crlf.front().frame.position, std::uint64_t{0x19374E2});
    const std::uint64_t fields = ((std::uint64_t{1} << 34) - 1U) << 15;  // bits 48..15
    QCOMPARE(E201Codec::buildFrame(0x19374E2, false, false, layout), reply.frame.raw & fields);
  }

  // CR LF from the interface, its LF in the next read (the poll returned at the CR): an empty
  // line, neither a reply nor garbage in front of the next frame.
  void lfOfCrLfInTheNextReadIsNoLine() {
    E201Codec codec;
    const std::string frame = "12345CD000000000";
    QCOMPARE(codec.feed(frame + "\r").size(), std::size_t(1));
    QCOMPARE(codec.bufferedBytes(), std::size_t(0));
    const std::vector<E201Reply> next = codec.feed("\n" + frame + "\r");
    QCOMPARE(next.size(), std::size_t(1));
    QVERIFY2(next.front().ok(), next.front().message.c_str());
    QCOMPARE(next.front().line, frame);
    QVERIFY(codec.feed("\n").empty());  // alone in a read: nothing either
    QCOMPARE(codec.bufferedBytes(), std::size_t(0));
  }

  void recognisesTheNotConnectedAnswer_data() {
    QTest::addColumn<QByteArray>("end");
    QTest::addColumn<int>("cut");  // first read's length; the rest comes in a second read
    QTest::newRow("CR, whole") << QByteArray("\r") << 0;
    QTest::newRow("CR LF, whole") << QByteArray("\r\n") << 0;
    QTest::newRow("CR, in two reads") << QByteArray("\r") << 13;
    QTest::newRow("CR LF, cut before LF") << QByteArray("\r\n") << 27;
    QTest::newRow("CR LF, cut in the text") << QByteArray("\r\n") << 8;
  }
  void recognisesTheNotConnectedAnswer() {
    QFETCH(QByteArray, end);
    QFETCH(int, cut);
    E201Codec codec;
    const std::string stream = kNotConnected + str(end) + "12345CD000000000\r";
    std::vector<E201Reply> replies;
    const std::size_t at =
        cut == 0 ? kNotConnected.size() + std::size_t(end.size()) : std::size_t(cut);
    for (auto& r : codec.feed(std::string_view(stream).substr(0, at))) replies.push_back(r);
    for (auto& r : codec.feed(std::string_view(stream).substr(at))) replies.push_back(r);
    QCOMPARE(replies.size(), std::size_t(2));
    QCOMPARE(replies[0].status, E201Status::kNotConnected);
    QVERIFY(!replies[0].ok());
    QCOMPARE(replies[0].line, kNotConnected);
    QCOMPARE(replies[0].message,
             std::string("encoder not connected (the E201 answered \"Encoder BiSS timeout "
                         "error\": the encoder head is not answering its interface)"));
    QVERIFY2(replies[1].ok(), replies[1].message.c_str());  // the head is back: frames again
    QCOMPARE(E201Codec::decodeLine(kNotConnected, BissLayout{}).status, E201Status::kNotConnected);
    // Only that text: a line that merely starts or ends like it is a bad length.
    QCOMPARE(E201Codec::decodeLine(kNotConnected + "!", BissLayout{}).status,
             E201Status::kBadLength);
    QCOMPARE(E201Codec::decodeLine(kNotConnected.substr(1), BissLayout{}).status,
             E201Status::kBadLength);
  }

  void angleIsPositionOverTwoToTheBitsTimes360_data() {
    QTest::addColumn<qulonglong>("position");
    QTest::addColumn<double>("angleDeg");
    QTest::newRow("zero") << 0ull << 0.0;
    QTest::newRow("one count") << 1ull << 360.0 / 1048576.0;
    QTest::newRow("quarter") << 0x40000ull << 90.0;
    QTest::newRow("half") << 0x80000ull << 180.0;
    QTest::newRow("last count") << 0xFFFFFull << 360.0 - 360.0 / 1048576.0;
  }
  void angleIsPositionOverTwoToTheBitsTimes360() {
    QFETCH(qulonglong, position);
    QFETCH(double, angleDeg);
    const std::string line = E201Codec::buildLine(position, false, false, BissLayout{}, "");
    const E201Reply reply = E201Codec::decodeLine(line, BissLayout{});
    QVERIFY(reply.ok());
    QCOMPARE(reply.frame.angleDeg, angleDeg);
  }

  void toleratesLineEnds_data() {
    QTest::addColumn<QByteArray>("end");
    QTest::newRow("CR LF") << QByteArray("\r\n");
    QTest::newRow("LF") << QByteArray("\n");
    QTest::newRow("CR") << QByteArray("\r");
    QTest::newRow("LF CR") << QByteArray("\n\r");
  }
  void toleratesLineEnds() {
    QFETCH(QByteArray, end);
    E201Codec codec;
    const std::string frame = "12345CD000000000" + str(end);
    const auto replies = codec.feed(frame + frame);
    QCOMPARE(replies.size(), size_t(2));
    for (const auto& r : replies) QCOMPARE(r.frame.position, std::uint64_t{0x12345});
  }

  void acceptsLowerCaseHex() {
    QVERIFY(E201Codec::decodeLine("fffffcb000000000", BissLayout{}).ok());
  }

  void readsRecordedStreamInAnyFragmentSize() {
    for (size_t fragment = 1; fragment <= kRecorded.size(); ++fragment) {
      E201Codec codec;
      const auto replies = feedAll(codec, kRecorded, fragment);
      QCOMPARE(replies.size(), size_t(3));
      QCOMPARE(replies[0].frame.position, std::uint64_t{0x12345});
      QCOMPARE(replies[1].frame.position, std::uint64_t{0});
      QCOMPARE(replies[2].frame.position, std::uint64_t{0xFFFFF});
      for (const auto& r : replies) QVERIFY2(r.ok(), r.message.c_str());
      QCOMPARE(codec.bufferedBytes(), size_t(0));
    }
  }

  void noReplyBeforeTheLineEnd() {
    E201Codec codec;
    QVERIFY(codec.feed("12345CD000000000").empty());
    QCOMPARE(codec.bufferedBytes(), size_t(16));
    QCOMPARE(codec.feed("\r").size(), size_t(1));
    QVERIFY(codec.feed("\n").empty());  // the LF of CR LF is not a second line
  }

  void reportsBadLines_data() {
    QTest::addColumn<QByteArray>("line");
    QTest::addColumn<int>("status");
    QTest::addColumn<QByteArray>("inMessage");
    QTest::newRow("15 digits") << QByteArray("12345CD00000000") << int(E201Status::kBadLength)
                               << QByteArray("got 15 characters");
    QTest::newRow("17 digits") << QByteArray("12345CD0000000000") << int(E201Status::kBadLength)
                               << QByteArray("got 17 characters");
    QTest::newRow("letter G") << QByteArray("12345CG000000000") << int(E201Status::kNonHex)
                              << QByteArray("'G' at position 7");
    QTest::newRow("space") << QByteArray(" 2345CD000000000") << int(E201Status::kNonHex)
                           << QByteArray("' ' at position 1");
    QTest::newRow("NUL") << QByteArray("12345CD00000000\0", 16) << int(E201Status::kNonHex)
                         << QByteArray("byte 0x00 at position 16");
    QTest::newRow("bad CRC") << QByteArray("12345CC000000000") << int(E201Status::kCrcMismatch)
                             << QByteArray("CRC mismatch");
    QTest::newRow("error bit") << QByteArray("123454B000000000") << int(E201Status::kErrorBit)
                               << QByteArray("encoder reports an error");
  }
  void reportsBadLines() {
    QFETCH(QByteArray, line);
    QFETCH(int, status);
    QFETCH(QByteArray, inMessage);
    E201Codec codec;
    const auto replies = codec.feed(str(line) + "\r\n");
    QCOMPARE(replies.size(), size_t(1));
    QCOMPARE(int(replies[0].status), status);
    QVERIFY2(replies[0].message.find(str(inMessage)) != std::string::npos,
             replies[0].message.c_str());
    QVERIFY(!replies[0].ok());
  }

  void warningBitKeepsTheFrameValid() {
    const std::string line = E201Codec::buildLine(77, false, true, BissLayout{}, "");
    const E201Reply reply = E201Codec::decodeLine(line, BissLayout{});
    QVERIFY(reply.ok());
    QVERIFY(reply.frame.warning);
    QCOMPARE(reply.frame.position, std::uint64_t{77});
  }

  void crcDetectsEverySingleBitFlip() {
    const BissLayout layout;
    const std::uint64_t good = E201Codec::buildFrame(0x5A5A5, false, false, layout);
    for (int bit = 63; bit >= 36; --bit) {  // position, status and CRC bits
      const BissFrame f = E201Codec::decodeFrame(good ^ (std::uint64_t{1} << bit), layout);
      QVERIFY2(f.crcReceived != f.crcExpected, qPrintable(QString("bit %1").arg(bit)));
    }
    const BissFrame unused = E201Codec::decodeFrame(good ^ 1U, layout);  // outside the CRC
    QCOMPARE(unused.crcReceived, unused.crcExpected);
  }

  void garbageResyncsAtTheLineEnd() {
    E201Codec codec;
    const auto replies = codec.feed("zz\x01#\r\n12345CD000000000\r\n");
    QCOMPARE(replies.size(), size_t(2));
    QCOMPARE(replies[0].status, E201Status::kBadLength);
    QVERIFY(replies[1].ok());
  }

  void overflowIsBoundedAndResyncs() {
    E201Codec codec;
    std::vector<E201Reply> replies;
    for (int i = 0; i < 300; ++i) {
      for (auto& r : codec.feed("A")) replies.push_back(r);
      QVERIFY(codec.bufferedBytes() <= E201Codec::kMaxLineBytes);
    }
    QCOMPARE(replies.size(), size_t(1));  // once, at character 65
    QCOMPARE(replies[0].status, E201Status::kOverflow);
    QCOMPARE(replies[0].line.size(), E201Codec::kMaxLineBytes);
    replies = codec.feed("AAAA\n12345CD000000000\n");
    QCOMPARE(replies.size(), size_t(1));
    QVERIFY(replies[0].ok());
  }

  void resetDropsAPartialLine() {
    E201Codec codec;
    QVERIFY(codec.feed("12345").empty());
    codec.reset();
    const auto replies = codec.feed("12345CD000000000\n");
    QCOMPARE(replies.size(), size_t(1));
    QVERIFY(replies[0].ok());
  }

  void activeHighPolarity() {
    BissLayout layout;
    layout.statusActiveLow = false;
    const std::uint64_t raw = E201Codec::buildFrame(5, true, false, layout);
    QCOMPARE((raw >> 43) & 1U, std::uint64_t{1});  // error bit sent as 1
    QCOMPARE((raw >> 42) & 1U, std::uint64_t{0});
    QVERIFY(E201Codec::decodeFrame(raw, layout).error);
    QVERIFY(E201Codec::decodeFrame(raw, BissLayout{}).warning);  // read active low: inverted
  }

  void validatesLayouts_data() {
    QTest::addColumn<int>("positionBits");
    QTest::addColumn<int>("errorOffset");
    QTest::addColumn<int>("crcOffset");
    QTest::addColumn<int>("crcCoveredBits");
    QTest::addColumn<bool>("valid");
    QTest::newRow("default") << 20 << 20 << 22 << 22 << true;
    QTest::newRow("26 bits") << 26 << 26 << 28 << 28 << true;
    QTest::newRow("no position") << 0 << 20 << 22 << 22 << false;
    QTest::newRow("error inside position") << 20 << 19 << 22 << 22 << false;
    QTest::newRow("CRC past the end") << 20 << 20 << 60 << 22 << false;
    QTest::newRow("CRC covers itself") << 20 << 20 << 22 << 24 << false;
  }
  void validatesLayouts() {
    QFETCH(int, positionBits);
    QFETCH(int, errorOffset);
    QFETCH(int, crcOffset);
    QFETCH(int, crcCoveredBits);
    QFETCH(bool, valid);
    BissLayout layout;
    layout.positionBits = positionBits;
    layout.errorBitOffset = errorOffset;
    layout.warningBitOffset = errorOffset + 1;
    layout.crcOffset = crcOffset;
    layout.crcCoveredBits = crcCoveredBits;
    QCOMPARE(layout.validate().empty(), valid);
    const E201Codec codec(layout);
    QCOMPARE(codec.layoutError().empty(), valid);
    if (!valid) QCOMPARE(codec.layout().positionBits, BissLayout{}.positionBits);
  }

  void roundTripsRandomFrames_data() {
    QTest::addColumn<int>("positionBits");
    QTest::addColumn<bool>("activeLow");
    QTest::newRow("E201-9B default") << 20 << true;
    QTest::newRow("26 bits, active high") << 26 << false;
    QTest::newRow("32 bits") << 32 << true;
  }
  void roundTripsRandomFrames() {
    QFETCH(int, positionBits);
    QFETCH(bool, activeLow);
    BissLayout layout;
    layout.positionBits = positionBits;
    layout.errorBitOffset = positionBits;
    layout.warningBitOffset = positionBits + 1;
    layout.crcOffset = positionBits + 2;
    layout.crcCoveredBits = positionBits + 2;
    layout.statusActiveLow = activeLow;
    QVERIFY(layout.validate().empty());
    E201Codec codec(layout);
    std::mt19937_64 rng(20);
    std::string stream;
    std::vector<std::uint64_t> positions;
    for (int i = 0; i < 5000; ++i) {
      const std::uint64_t position = rng() & ((std::uint64_t{1} << positionBits) - 1);
      const bool warning = (rng() & 1U) != 0U;
      positions.push_back(position);
      stream += E201Codec::buildLine(position, false, warning, layout);
      const E201Reply one =
          E201Codec::decodeLine(E201Codec::buildLine(position, false, warning, layout, ""), layout);
      QVERIFY(one.ok());
      QCOMPARE(one.frame.warning, warning);
    }
    const auto replies = feedAll(codec, stream, 7);  // frames straddle every read
    QCOMPARE(replies.size(), positions.size());
    for (size_t i = 0; i < replies.size(); ++i) {
      QVERIFY(replies[i].ok());
      QCOMPARE(replies[i].frame.position, positions[i]);
      QVERIFY(replies[i].frame.angleDeg >= 0.0 && replies[i].frame.angleDeg < 360.0);
    }
  }
};

QTEST_GUILESS_MAIN(TestE201Codec)
#include "test_e201_codec.moc"
