// Overlaid runs and the one-panel-per-run grid: a graph and legend entry per run in distinct
// colours, times from 0, the first run's band, equal scales across panels.
#include <qcustomplot.h>

#include <QtTest>
#include <set>

#include "plots/overlay_plot.h"
#include "plots/run_plot.h"
#include "test_support.h"
#include "units.h"

namespace {

// A run that starts at startS (as a session's runs do) and settles on setpointDeg.
ps::OverlayRun run(const QString& label, double startS, double setpointDeg, int n, double gain) {
  ps::OverlayRun r{label, {}};
  for (int i = 0; i < n; ++i) {
    ps::Sample s{};
    s.tS = startS + i * 0.01;
    s.setpointDeg = setpointDeg;
    s.thetaMeasDeg = setpointDeg + gain * 0.001 / (1.0 + i * 0.01);
    s.phiA = gain * 0.2;
    r.log.push_back(s);
  }
  return r;
}

std::vector<ps::OverlayRun> fourRuns() {
  return {run("standard PID", 100.0, 0.0, 1500, 1.0), run("cascade PID", 250.0, 0.0, 1500, 2.0),
          run("reset PID", 400.0, 0.0, 1000, -1.0), run("switching PID", 500.0, 0.0, 800, 0.5)};
}

}  // namespace

class TestOverlayPlot : public QObject {
  Q_OBJECT
 private slots:
  void overlayHasOneGraphAndLegendEntryPerRun() {
    QCustomPlot plot;
    plot.resize(800, 450);
    ps::plotOverlay(plot, fourRuns(), {QStringLiteral("fig8"), false});
    QCOMPARE(plot.graphCount(), 4 + 2);  // four θ and the two band lines
    QCOMPARE(plot.legend->itemCount(), 4 + 1);
    std::set<QRgb> colours;
    for (int g = 0; g < 4; ++g) colours.insert(plot.graph(g)->pen().color().rgb());
    QCOMPARE(colours.size(), std::size_t{4});
    QCOMPARE(plot.graph(3)->name(), QStringLiteral("switching PID"));
    QCOMPARE(plot.graph(1)->data()->constBegin()->key, 0.0);  // shifted to start at 0
    PS_NEAR(plot.xAxis->range().upper, 15.0, 1e-9);           // 1500 periods of the longest run
    QCOMPARE(plot.xAxis->label(), QStringLiteral("time [s]"));
    QCOMPARE(plot.graph(4)->data()->constBegin()->value, ps::kCountDeg);
    QCOMPARE(plot.graph(5)->data()->constBegin()->value, -ps::kCountDeg);
  }

  void overlayCanShowPhi() {
    QCustomPlot plot;
    ps::plotOverlay(plot, fourRuns(), {QString(), true});
    QCOMPARE(plot.graphCount(), 8 + 2);
    QVERIFY(plot.yAxis->label().contains(QStringLiteral("φ/100")));
    QVERIFY(plot.yAxis->range().contains(0.004));  // φ/100 of the cascade run
  }

  void bandFollowsTheFirstRunsSetpoint() {
    QCustomPlot plot;
    auto runs = fourRuns();
    for (std::size_t i = 500; i < runs[0].log.size(); ++i) runs[0].log[i].setpointDeg = 0.01;
    ps::plotOverlay(plot, runs);
    QCPGraph* band = plot.graph(4);
    QCOMPARE(band->dataCount(), 3);  // start, the step at 5 s, end
    PS_NEAR((band->data()->constBegin() + 1)->key, 5.0, 1e-9);
    PS_NEAR((band->data()->constBegin() + 1)->value, 0.01 + ps::kCountDeg, 1e-15);
  }

  void gridHasOnePanelPerRunOnEqualScales() {
    QCustomPlot plot;
    plot.resize(1200, 800);
    ps::plotRunGrid(plot, fourRuns(), {QStringLiteral("fig8 panels"), 2});
    QCOMPARE(plot.axisRectCount(), 4);
    const QCPRange x0 = plot.axisRect(0)->axis(QCPAxis::atBottom)->range();
    const QCPRange y0 = plot.axisRect(0)->axis(QCPAxis::atLeft)->range();
    for (int i = 1; i < 4; ++i) {
      QCOMPARE(plot.axisRect(i)->axis(QCPAxis::atBottom)->range(), x0);
      QCOMPARE(plot.axisRect(i)->axis(QCPAxis::atLeft)->range(), y0);
    }
    QVERIFY(y0.contains(0.002) && y0.contains(-0.001));
    QCOMPARE(plot.legend->itemCount(), 3);  // θ, φ/100, band: once, in the first panel
    QCOMPARE(plot.graphCount(), 4 * 4);
    plot.replot();
    // Two columns, two rows; one legend under all panels, overlapping none of them.
    std::set<int> lefts, tops;
    for (int i = 0; i < 4; ++i) {
      const QRect r = plot.axisRect(i)->outerRect();
      lefts.insert(r.left());
      tops.insert(r.top());
      QVERIFY(!r.intersects(plot.legend->outerRect()));
      QVERIFY(plot.legend->outerRect().top() >= r.bottom());
    }
    QCOMPARE(lefts.size(), std::size_t{2});
    QCOMPARE(tops.size(), std::size_t{2});
    QCOMPARE(plot.legend->itemCount(), 3);  // θ, φ/100, the band: once, not per panel
  }

  void plotsCanBeReusedAfterAGrid() {
    QCustomPlot plot;
    ps::plotRunGrid(plot, fourRuns());
    ps::plotRun(plot, fourRuns()[0].log, {});
    QCOMPARE(plot.axisRectCount(), 1);
    QCOMPARE(plot.graphCount(), 4);
    ps::plotOverlay(plot, {});
    QCOMPARE(plot.graphCount(), 0);
    ps::plotRunGrid(plot, {});
    QCOMPARE(plot.axisRectCount(), 1);
  }
};

QTEST_MAIN(TestOverlayPlot)
#include "test_overlay_plot.moc"
