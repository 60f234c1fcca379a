#pragma once
// std::string in QCOMPARE messages and QByteArray → std::string, for the codec suites (the
// codecs are plain C++; the tests feed them QByteArray literals).
#include <QByteArray>
#include <QTest>
#include <string>

template <>
inline char* QTest::toString(const std::string& s) {
  return QTest::toString(QByteArray::fromStdString(s));
}

namespace ps::test {
inline std::string str(const QByteArray& bytes) {
  return {bytes.constData(), static_cast<std::size_t>(bytes.size())};
}
}  // namespace ps::test
