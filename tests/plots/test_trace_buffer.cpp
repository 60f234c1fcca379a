// The min/max decimation pyramid behind the live plot: exact extremes per bucket, counts,
// the points fed for a span, stitching over forgotten raw data, and bounded memory.
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "plots/trace_buffer.h"
#include "test_support.h"

using ps::TraceBucket;
using ps::TraceBuffer;
using ps::TraceBufferLimits;
using ps::TracePoint;

namespace {

constexpr double kPeriodS = 0.01;

// Deterministic values in [-1, 1) with no two alike in practice.
std::vector<double> noise(std::size_t n, std::uint32_t seed = 12345) {
  std::vector<double> v(n);
  for (double& x : v) {
    seed = seed * 1664525u + 1013904223u;
    x = static_cast<double>(seed >> 8) / double(1u << 23) - 1.0;
  }
  return v;
}

TraceBuffer filled(const std::vector<double>& values, const TraceBufferLimits& limits = {}) {
  TraceBuffer b(limits);
  for (std::size_t i = 0; i < values.size(); ++i) b.append(double(i) * kPeriodS, values[i]);
  return b;
}

bool sortedByTime(const std::vector<TracePoint>& points) {
  return std::is_sorted(points.begin(), points.end(),
                        [](const TracePoint& a, const TracePoint& b) { return a.tS < b.tS; });
}

}  // namespace

class TestTraceBuffer : public QObject {
  Q_OBJECT
 private slots:
  void appendRefusesBadSamples() {
    TraceBuffer b;
    QVERIFY(b.append(1.0, 0.5));
    QVERIFY(b.append(1.0, 0.6));  // same time: accepted
    QVERIFY(!b.append(0.5, 0.1));
    QVERIFY(!b.append(std::nan(""), 0.1));
    QVERIFY(!b.append(2.0, std::numeric_limits<double>::infinity()));
    QCOMPARE(b.size(), std::size_t{2});
    QCOMPARE(b.firstTS(), 1.0);
    QCOMPARE(b.lastTS(), 1.0);
  }

  void bucketsKeepMinAndMax_data() {
    QTest::addColumn<int>("level");
    QTest::newRow("level 1 (4 samples)") << 1;
    QTest::newRow("level 2 (16 samples)") << 2;
    QTest::newRow("level 3 (64 samples)") << 3;
  }
  void bucketsKeepMinAndMax() {
    QFETCH(int, level);
    const std::vector<double> v = noise(4096 + 37);
    const TraceBuffer b = filled(v);
    const std::size_t width = std::size_t(1) << (2 * level);
    QCOMPARE(b.levelSize(level), v.size() / width);
    for (std::size_t i = 0; i < b.levelSize(level); ++i) {
      const auto first = v.begin() + static_cast<std::ptrdiff_t>(i * width);
      const auto last = first + static_cast<std::ptrdiff_t>(width);
      const auto mn = std::min_element(first, last);
      const auto mx = std::max_element(first, last);
      const TraceBucket bucket = b.bucket(level, i);
      QCOMPARE(bucket.min.value, *mn);
      QCOMPARE(bucket.max.value, *mx);
      QCOMPARE(bucket.min.tS, double(mn - v.begin()) * kPeriodS);
      QCOMPARE(bucket.max.tS, double(mx - v.begin()) * kPeriodS);
    }
  }

  void zoomedInGivesExactRawSamples() {
    const std::vector<double> v = noise(10000);
    const TraceBuffer b = filled(v);
    std::vector<TracePoint> out;
    b.visible(20.0, 25.0, 800, out);         // 501 samples in the span, budget 1600
    QCOMPARE(out.size(), std::size_t{503});  // and one either side
    for (const TracePoint& p : out) {
      const auto i = static_cast<std::size_t>(std::lround(p.tS / kPeriodS));
      QCOMPARE(p.tS, double(i) * kPeriodS);
      QCOMPARE(p.value, v[i]);
    }
  }

  void zoomedOutGivesOneToFourPointsPerColumn_data() {
    QTest::addColumn<double>("spanS");
    QTest::addColumn<int>("columns");
    QTest::newRow("1 h over 1600 px") << 3600.0 << 1600;
    QTest::newRow("10 min over 1600 px") << 600.0 << 1600;
    QTest::newRow("1 h over 300 px") << 3600.0 << 300;
    QTest::newRow("60 s over 1000 px") << 60.0 << 1000;
  }
  void zoomedOutGivesOneToFourPointsPerColumn() {
    QFETCH(double, spanS);
    QFETCH(int, columns);
    const std::vector<double> v = noise(360000);
    const TraceBuffer b = filled(v);
    std::vector<TracePoint> out;
    b.visible(3600.0 - spanS, 3600.0, static_cast<std::size_t>(columns), out);
    QVERIFY2(out.size() <= 4 * static_cast<std::size_t>(columns) + 4,
             qPrintable(QString::number(out.size())));
    QVERIFY2(out.size() >= static_cast<std::size_t>(columns),
             qPrintable(QString::number(out.size())));
    QVERIFY(sortedByTime(out));
  }

  void spikesSurviveDecimation() {
    std::vector<double> v(360000, 0.25);
    v[123457] = 5.0;   // one-sample spike
    v[300001] = -3.0;  // and a dip
    const TraceBuffer b = filled(v);
    std::vector<TracePoint> out;
    b.visible(0.0, 3600.0, 500, out);
    QVERIFY(out.size() <= 2004);
    const auto [mn, mx] = std::minmax_element(
        out.begin(), out.end(),
        [](const TracePoint& a, const TracePoint& c) { return a.value < c.value; });
    QCOMPARE(mx->value, 5.0);
    PS_NEAR(mx->tS, 1234.57, 1e-9);
    QCOMPARE(mn->value, -3.0);
    PS_NEAR(mn->tS, 3000.01, 1e-9);
  }

  void runsOfEqualValuesKeepOnlyTheirEnds() {
    const TraceBuffer b = filled(std::vector<double>(1000, 1.5));
    std::vector<TracePoint> out;
    b.visible(0.0, 9.99, 2000, out);
    QCOMPARE(out.size(), std::size_t{2});
    QCOMPARE(out.front().tS, 0.0);
    PS_NEAR(out.back().tS, 9.99, 1e-12);
  }

  void newestSampleIsAlwaysShown() {
    const std::vector<double> v = noise(100003);  // partial buckets at every level
    const TraceBuffer b = filled(v);
    std::vector<TracePoint> out;
    b.visible(0.0, b.lastTS(), 200, out);
    double peak = -2.0;
    for (std::size_t i = 100000 - 4096; i < v.size(); ++i) peak = std::max(peak, v[i]);
    double shownPeak = -2.0;
    for (const TracePoint& p : out)
      if (p.tS >= double(100000 - 4096) * kPeriodS) shownPeak = std::max(shownPeak, p.value);
    QCOMPARE(shownPeak, peak);
    QVERIFY(out.back().tS >= double(100000 - 1) * kPeriodS);
  }

  void forgottenRawDataComesFromCoarserLevels() {
    TraceBufferLimits limits;
    limits.rawCapacity = 1024;
    limits.levelCapacity = 512;
    limits.levels = 6;
    const std::vector<double> v = noise(5000);
    const TraceBuffer b = filled(v, limits);
    QCOMPARE(b.rawSize(), std::size_t{1024});
    const double rawStartS = double(5000 - 1024) * kPeriodS;
    std::vector<TracePoint> out;
    b.visible(35.0, b.lastTS(), 1000, out);  // 1500 samples, 1024 still raw
    QVERIFY(sortedByTime(out));
    QVERIFY(out.front().tS <= 35.0);
    std::size_t raw = 0;
    for (const TracePoint& p : out) {
      const auto i = static_cast<std::size_t>(std::lround(p.tS / kPeriodS));
      QCOMPARE(p.value, v[i]);  // every point shown is a real sample
      if (p.tS >= rawStartS) ++raw;
    }
    QCOMPARE(raw, std::size_t{1024});
    QVERIFY(out.size() - raw < 476 / 2 + 4);  // the older part is decimated (buckets of 4)
  }

  void memoryStaysBoundedAfterManySamples() {
    TraceBufferLimits limits;
    limits.rawCapacity = 1024;
    limits.levelCapacity = 256;
    limits.levels = 8;
    TraceBuffer b(limits);
    const std::size_t n = 2000000;
    for (std::size_t i = 0; i < n; ++i) b.append(double(i) * kPeriodS, double(i % 977));
    QCOMPARE(b.size(), n);
    QCOMPARE(b.rawSize(), std::size_t{1024});
    for (int level = 1; level <= 5; ++level) QCOMPARE(b.levelSize(level), std::size_t{256});
    const std::size_t bound = 1024 * sizeof(TracePoint) + 8 * 256 * sizeof(TraceBucket) + 1024;
    QVERIFY2(b.memoryBytes() <= bound, qPrintable(QString::number(b.memoryBytes())));
    std::vector<TracePoint> out;
    b.visible(0.0, b.lastTS(), 400, out);  // the whole session, from the coarse levels
    QVERIFY(sortedByTime(out));
    QVERIFY(out.front().tS <= 65536 * kPeriodS);
    QCOMPARE(out.back().tS, b.lastTS());
  }

  void eightHoursAtDefaultLimitsStayUnderTenMiB() {
    TraceBuffer b;
    const std::size_t n = 8 * 3600 * 100;
    for (std::size_t i = 0; i < n; ++i) b.append(double(i) * kPeriodS, std::sin(double(i)));
    QCOMPARE(b.size(), n);
    QVERIFY2(b.memoryBytes() < 10u * 1024 * 1024, qPrintable(QString::number(b.memoryBytes())));
  }

  void nearestIsTheClosestSample() {
    const std::vector<double> v = noise(1000);
    const TraceBuffer b = filled(v);
    const auto p = b.nearest(1.234);
    QVERIFY(p.has_value());
    PS_NEAR(p->tS, 1.23, 1e-12);
    QCOMPARE(p->value, v[123]);
    QCOMPARE(b.nearest(-5.0)->value, v.front());
    QCOMPARE(b.nearest(1e6)->value, v.back());
    QVERIFY(!TraceBuffer().nearest(1.0).has_value());
  }

  void clearEmptiesEverything() {
    TraceBuffer b = filled(noise(5000));
    b.clear();
    QCOMPARE(b.size(), std::size_t{0});
    QCOMPARE(b.rawSize(), std::size_t{0});
    QCOMPARE(b.levelSize(1), std::size_t{0});
    std::vector<TracePoint> out;
    b.visible(0.0, 100.0, 100, out);
    QVERIFY(out.empty());
    QVERIFY(b.append(0.0, 1.0));  // and starts over from any time
  }
};

QTEST_APPLESS_MAIN(TestTraceBuffer)
#include "test_trace_buffer.moc"
