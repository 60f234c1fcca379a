// The live plot: scrolling window, pause (also by wheel and drag), autoscale, cursors and their
// readout (also placed by Shift/Ctrl-click), the band following the setpoint, optional traces
// on a second axis rect, and the decimation feeding one to four points per pixel column.
#include <qcustomplot.h>

#include <QSignalSpy>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <vector>

#include "plots/live_plot.h"
#include "test_support.h"
#include "units.h"

using ps::LivePlot;
using ps::LiveTrace;
using ps::Sample;

namespace {

constexpr double kPeriodS = 0.01;

// θ decays towards the setpoint, which steps from 0 to 0.01° at t = 5 s.
Sample sampleAt(std::size_t i) {
  const double t = double(i) * kPeriodS;
  Sample s{};
  s.tS = t;
  s.setpointDeg = t < 5.0 ? 0.0 : 0.01;
  s.thetaMeasDeg = s.setpointDeg + 0.002 * std::exp(-0.1 * t) * std::cos(t);
  s.thetaTrueDeg = s.thetaMeasDeg;
  s.omegaMeasDegS = 0.01 * std::sin(t);
  s.phiA = 40.0 * std::sin(0.3 * t);
  s.sigmaAPerS = 0.1 * std::cos(0.5 * t);
  s.currentA = 0.3 * std::sin(0.2 * t);
  s.mode = (i / 100) % 2 == 0 ? 1 : -1;
  return s;
}

std::vector<Sample> samples(std::size_t from, std::size_t to) {
  std::vector<Sample> v;
  v.reserve(to - from);
  for (std::size_t i = from; i < to; ++i) v.push_back(sampleAt(i));
  return v;
}

struct Fixture {
  LivePlot plot;
  Fixture() {
    plot.resize(1200, 700);
    plot.show();
    plot.setWindowS(10.0);
  }
  QCPAxis* x() const { return plot.customPlot()->axisRect()->axis(QCPAxis::atBottom); }
  QCPAxis* y() const { return plot.customPlot()->axisRect()->axis(QCPAxis::atLeft); }
};

void sendMouse(QWidget* w, QEvent::Type type, QPointF pos, Qt::MouseButton button,
               Qt::MouseButtons buttons, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
  QMouseEvent e(type, pos, w->mapToGlobal(pos), button, buttons, modifiers);
  QApplication::sendEvent(w, &e);
}

}  // namespace

class TestLivePlot : public QObject {
  Q_OBJECT
 private slots:
  void windowFollowsNewestSample() {
    Fixture f;
    f.plot.append(samples(0, 2000));
    f.plot.replot();
    PS_NEAR(f.x()->range().upper, 19.99, 1e-9);
    PS_NEAR(f.x()->range().lower, 9.99, 1e-9);
    f.plot.append(samples(2000, 2500));
    f.plot.replot();
    PS_NEAR(f.x()->range().upper, 24.99, 1e-9);
    QCOMPARE(f.plot.sampleCount(), std::size_t{2500});
  }

  void pauseStopsScrolling() {
    Fixture f;
    QSignalSpy spy(&f.plot, &LivePlot::pausedChanged);
    f.plot.append(samples(0, 2000));
    f.plot.replot();
    f.plot.setPaused(true);
    QCOMPARE(spy.count(), 1);
    QCOMPARE(spy.at(0).at(0).toBool(), true);
    f.plot.append(samples(2000, 3000));
    f.plot.replot();
    PS_NEAR(f.x()->range().upper, 19.99, 1e-9);
    f.plot.setPaused(false);
    f.plot.replot();
    PS_NEAR(f.x()->range().upper, 29.99, 1e-9);
    QCOMPARE(spy.count(), 2);
  }

  void wheelZoomPauses() {
    Fixture f;
    f.plot.append(samples(0, 2000));
    f.plot.replot();
    QSignalSpy spy(&f.plot, &LivePlot::pausedChanged);
    QWidget* w = f.plot.customPlot();
    const QPointF centre = f.plot.customPlot()->axisRect()->rect().center();
    QWheelEvent wheel(centre, w->mapToGlobal(centre), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(w, &wheel);
    QVERIFY(f.plot.paused());
    QCOMPARE(spy.count(), 1);
    QVERIFY(f.x()->range().size() < 10.0);  // and it zoomed in
  }

  void dragPanPauses() {
    Fixture f;
    f.plot.append(samples(0, 2000));
    f.plot.replot();
    QWidget* w = f.plot.customPlot();
    const QPointF c = f.plot.customPlot()->axisRect()->rect().center();
    const double before = f.x()->range().upper;
    sendMouse(w, QEvent::MouseButtonPress, c, Qt::LeftButton, Qt::LeftButton);
    sendMouse(w, QEvent::MouseMove, c + QPointF(200, 0), Qt::NoButton, Qt::LeftButton);
    sendMouse(w, QEvent::MouseButtonRelease, c + QPointF(200, 0), Qt::LeftButton, Qt::NoButton);
    QVERIFY(f.plot.paused());
    QVERIFY(f.x()->range().upper < before);  // dragged right: earlier times come into view
  }

  void autoscaleWhilePausedCoversAllData() {
    Fixture f;
    f.plot.append(samples(0, 3000));
    f.plot.replot();
    f.plot.setPaused(true);
    f.x()->setRange(100.0, 200.0);
    f.y()->setRange(5.0, 6.0);
    f.plot.autoscale();
    QVERIFY(f.x()->range().lower <= 0.0);
    QVERIFY(f.x()->range().upper >= 29.99);
    for (const Sample& s : samples(0, 3000)) {
      QVERIFY(f.y()->range().contains(s.thetaMeasDeg));
      QVERIFY(f.y()->range().contains(s.phiA / 100.0));
      QVERIFY(f.y()->range().contains(s.setpointDeg + ps::kCountDeg));
    }
    QVERIFY(f.plot.paused());
  }

  void scrollingFitsValuesToTheWindow() {
    Fixture f;
    f.plot.setTraceVisible(LiveTrace::kPhi, false);
    f.plot.append(samples(0, 3000));
    f.plot.replot();
    double lo = 1e9, hi = -1e9;
    for (const Sample& s : samples(1999, 3000)) {
      lo = std::min(lo, s.thetaMeasDeg);
      hi = std::max(hi, s.thetaMeasDeg);
    }
    QVERIFY(f.y()->range().lower <= lo && f.y()->range().upper >= hi);
    QVERIFY(f.y()->range().size() < 4.0 * (hi - lo) + 10 * ps::kCountDeg);  // fits, not all
  }

  void cursorsReadOutTimeAndTheta() {
    Fixture f;
    f.plot.append(samples(0, 1000));
    QSignalSpy spy(&f.plot, &LivePlot::cursorsChanged);
    f.plot.setCursor(0, 2.0);
    QVERIFY(!f.plot.cursors().valid);
    f.plot.setCursor(1, 7.5);
    const ps::CursorReadout r = f.plot.cursors();
    QVERIFY(r.valid);
    QCOMPARE(r.t1S, 2.0);
    QCOMPARE(r.t2S, 7.5);
    QCOMPARE(r.theta1Deg, sampleAt(200).thetaMeasDeg);
    QCOMPARE(r.theta2Deg, sampleAt(750).thetaMeasDeg);
    PS_NEAR(r.deltaTS(), 5.5, 1e-12);
    PS_NEAR(r.deltaThetaDeg(), sampleAt(750).thetaMeasDeg - sampleAt(200).thetaMeasDeg, 1e-15);
    QCOMPARE(spy.count(), 1);  // the readout exists once both cursors are placed
    const auto last = spy.last().at(0).value<ps::CursorReadout>();
    QVERIFY(last.valid);
    QCOMPARE(last.t2S, 7.5);
  }

  void badCursorIsRefused() {
    Fixture f;
    f.plot.append(samples(0, 100));
    QSignalSpy spy(&f.plot, &LivePlot::cursorsChanged);
    f.plot.setCursor(2, 1.0);
    f.plot.setCursor(0, std::nan(""));
    QCOMPARE(spy.count(), 0);
    QVERIFY(!f.plot.cursors().valid);
  }

  void clicksPlaceCursors_data() {
    QTest::addColumn<int>("modifier");
    QTest::addColumn<double>("fraction");
    QTest::newRow("Shift-click: cursor 1") << int(Qt::ShiftModifier) << 0.25;
    QTest::newRow("Ctrl-click: cursor 2") << int(Qt::ControlModifier) << 0.75;
  }
  void clicksPlaceCursors() {
    QFETCH(int, modifier);
    QFETCH(double, fraction);
    Fixture f;
    f.plot.append(samples(0, 2000));
    f.plot.replot();
    QSignalSpy spy(&f.plot, &LivePlot::cursorsChanged);
    QWidget* w = f.plot.customPlot();
    const QRect rect = f.plot.customPlot()->axisRect()->rect();
    const QPointF at(rect.left() + fraction * rect.width(), rect.center().y());
    const double expectedT = f.x()->pixelToCoord(at.x());
    const auto mods = Qt::KeyboardModifiers(modifier);
    sendMouse(w, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton, mods);
    sendMouse(w, QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton, mods);
    QVERIFY(!f.plot.paused());  // a cursor click is not a pan
    QCOMPARE(spy.count(), 0);   // one cursor alone: no readout yet
    f.plot.setCursor(modifier == int(Qt::ShiftModifier) ? 1 : 0, 12.0);
    const ps::CursorReadout r = f.plot.cursors();
    QVERIFY(r.valid);
    PS_NEAR(modifier == int(Qt::ShiftModifier) ? r.t1S : r.t2S, expectedT, 1e-9);
  }

  void bandFollowsTheSetpoint() {
    Fixture f;
    f.plot.append(samples(0, 1000));
    f.plot.replot();
    QCPGraph* band = f.plot.graph(LiveTrace::kSetpoint);
    QVERIFY(band->dataCount() >= 2);
    bool sawBefore = false, sawAfter = false;
    for (auto it = band->data()->constBegin(); it != band->data()->constEnd(); ++it) {
      const double setpoint = it->key < 5.0 ? 0.0 : 0.01;
      PS_NEAR(it->value, setpoint + ps::kCountDeg, 1e-15);
      sawBefore = sawBefore || it->key < 5.0;
      sawAfter = sawAfter || it->key >= 5.0;
    }
    QVERIFY(sawBefore && sawAfter);
    f.plot.setBandDeg(2.0 * ps::kCountDeg);
    f.plot.replot();
    PS_NEAR(band->data()->constBegin()->value, 2.0 * ps::kCountDeg, 1e-15);
  }

  void optionalTracesGetTheirOwnAxes() {
    Fixture f;
    f.plot.append(samples(0, 1000));
    QCustomPlot* cp = f.plot.customPlot();
    QCOMPARE(cp->axisRectCount(), 1);
    f.plot.setTraceVisible(LiveTrace::kCurrent, true);
    f.plot.setTraceVisible(LiveTrace::kMode, true);
    f.plot.replot();
    QCOMPARE(cp->axisRectCount(), 2);
    QCPAxisRect* lower = cp->axisRect(1);
    QCOMPARE(lower->axis(QCPAxis::atLeft)->label(), QStringLiteral("u [A]"));
    QVERIFY(lower->axis(QCPAxis::atLeft)->visible());
    QVERIFY(!lower->axis(QCPAxis::atRight)->visible());  // ω is off
    QCOMPARE(lower->axis(QCPAxis::atRight, 1)->label(), QStringLiteral("s (mode, ±1)"));
    QVERIFY(f.plot.graph(LiveTrace::kCurrent)->dataCount() > 0);
    QCOMPARE(cp->legend->itemCount(), 5);  // θ, band, φ/100, u, s
    f.plot.setTraceVisible(LiveTrace::kCurrent, false);
    f.plot.setTraceVisible(LiveTrace::kMode, false);
    f.plot.replot();
    QCOMPARE(cp->axisRectCount(), 1);
    QCOMPARE(cp->legend->itemCount(), 3);
  }

  void oneHourFeedsOneToFourPointsPerColumn() {
    LivePlot plot;
    plot.resize(1600, 900);
    plot.show();
    plot.setWindowS(3600.0);
    std::vector<Sample> hour = samples(0, 360000);
    for (std::size_t i = 0; i < hour.size(); ++i)  // a ripple, so no two buckets look alike
      hour[i].thetaMeasDeg += 1e-4 * std::sin(0.731 * double(i));
    hour[180000].thetaMeasDeg = 0.5;  // one spike in the middle of the hour
    plot.append(hour);
    plot.replot();
    plot.customPlot()->replot();  // the axis rect has its final width after the first
    const int columns = plot.customPlot()->axisRect()->width();
    QCPGraph* theta = plot.graph(LiveTrace::kTheta);
    QVERIFY2(theta->dataCount() <= 4 * columns + 4,
             qPrintable(QString::number(theta->dataCount())));
    QVERIFY(theta->dataCount() >= columns);
    bool found = false;
    const QCPRange range = theta->getValueRange(found);
    QVERIFY(found);
    QCOMPARE(range.upper, 0.5);
  }

  void clearEmptiesThePlot() {
    Fixture f;
    f.plot.append(samples(0, 1000));
    f.plot.setCursor(0, 1.0);
    f.plot.setCursor(1, 2.0);
    f.plot.clear();
    f.plot.replot();
    QCOMPARE(f.plot.sampleCount(), std::size_t{0});
    QCOMPARE(f.plot.graph(LiveTrace::kTheta)->dataCount(), 0);
    QVERIFY(!f.plot.cursors().valid);
  }

  void samplesBackInTimeAreDropped() {
    Fixture f;
    f.plot.append(samples(100, 200));
    f.plot.append(samples(0, 50));
    QCOMPARE(f.plot.sampleCount(), std::size_t{100});
  }

  void badWindowIsRefused() {
    Fixture f;
    f.plot.setWindowS(-1.0);
    f.plot.setWindowS(std::nan(""));
    QCOMPARE(f.plot.windowS(), 10.0);
  }
};

QTEST_MAIN(TestLivePlot)
#include "test_live_plot.moc"
