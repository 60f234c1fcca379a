// The identification plots: the friction curve as Fig. 6 (measured points per direction with the
// gravity term removed, the fitted curve (21), or the raw currents when the fit refused) and the
// spectra as Fig. 5 (a trace per velocity or one, peaks marked, the peak-vs-ω_d trend). The last
// test renders both from a real default sweep on the paper-rig preset; with
// POSITIONER_WRITE_FIGURES set it writes them to docs/figures/identify-{friction,spectrum}.png.
#include <qcustomplot.h>

#include <QImage>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <set>

#include "devices/formats/presets.h"
#include "identification/identification.h"
#include "identification/sweep_simulation.h"
#include "plots/friction_plot.h"
#include "plots/plot_export.h"
#include "plots/spectrum_plot.h"
#include "test_support.h"

namespace {

ps::SweepPoint point(double omegaDegS, double currentA, double cosTheta) {
  ps::SweepPoint p;
  p.omegaTargetDegS = omegaDegS;
  p.meanOmegaDegS = omegaDegS;
  p.meanCurrentA = currentA;
  p.meanCosTheta = cosTheta;
  return p;
}

// Three points per direction exactly on the paper's curve (22) with its gravity.
std::vector<ps::SweepPoint> paperPoints() {
  const ps::FrictionModel m = ps::paperFrictionModel();
  std::vector<ps::SweepPoint> points;
  for (double w : {0.05, 0.2, 0.8})
    for (double sign : {1.0, -1.0}) {
      const double cosTheta = 0.99 + 0.01 * sign;
      points.push_back(point(sign * w, m.currentA(cosTheta, sign * w), cosTheta));
    }
  return points;
}

ps::FrictionFitResult fitOf(const ps::FrictionModel& m) {
  ps::FrictionFitResult fit;
  fit.ok = true;
  fit.model = m;
  return fit;
}

// A spectrum of 0.1 Hz bins up to 50 Hz with one line at |ω_d|/1.125°.
ps::PointSpectrum spectrum(double omegaDegS, double prominence) {
  ps::PointSpectrum s;
  s.omegaTargetDegS = omegaDegS;
  const double lineHz = std::abs(omegaDegS) / 1.125;
  for (int k = 0; k <= 500; ++k) {
    const double f = 0.1 * k;
    s.spectrum.frequencyHz.push_back(f);
    s.spectrum.amplitude.push_back(1e-4 + (std::abs(f - lineHz) < 0.05 ? 1e-2 : 0.0));
  }
  s.peak.found = true;
  s.peak.frequencyHz = lineHz;
  s.peak.amplitude = 1e-2;
  s.peak.prominence = prominence;
  return s;
}

std::vector<ps::PointSpectrum> fourSpectra() {
  return {spectrum(0.3, 50.0), spectrum(-0.3, 40.0), spectrum(0.9, 60.0), spectrum(-0.05, 2.0)};
}

ps::PeakTrend trendLine() {
  ps::PeakTrend t;
  t.ok = true;
  t.slopeHzPerDegS = 1.0 / 1.125;
  t.interceptHz = 0.01;
  t.points = 3;
  return t;
}

QCPGraph* graphNamed(QCustomPlot& plot, const QString& name) {
  for (int i = 0; i < plot.graphCount(); ++i)
    if (plot.graph(i)->name() == name) return plot.graph(i);
  return nullptr;
}

int graphsIn(QCustomPlot& plot, QCPAxisRect* rect) {
  int n = 0;
  for (int i = 0; i < plot.graphCount(); ++i) n += plot.graph(i)->keyAxis()->axisRect() == rect;
  return n;
}

bool hasColorScale(QCustomPlot& plot) {
  const QList<QCPLayoutElement*> all = plot.plotLayout()->elements(true);
  for (QCPLayoutElement* e : all)
    if (qobject_cast<QCPColorScale*>(e)) return true;
  return false;
}

// Distinct colours of a PNG: a blank or single-colour render has one or two.
int distinctColours(const QString& path) {
  const QImage image(path);
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); y += 3)
    for (int x = 0; x < image.width(); x += 3) colours.insert(image.pixel(x, y));
  return static_cast<int>(colours.size());
}

}  // namespace

class TestIdentificationPlots : public QObject {
  Q_OBJECT

 private slots:
  void frictionPlotHasPointsPerDirectionAndTheCurve() {
    QCustomPlot plot;
    ps::plotFriction(plot, paperPoints(), fitOf(ps::paperFrictionModel()));
    QCOMPARE(plot.graphCount(), 3);
    QCPGraph* forward = graphNamed(plot, ps::kFrictionForwardName);
    QCPGraph* backward = graphNamed(plot, ps::kFrictionBackwardName);
    QCPGraph* curve = graphNamed(plot, ps::kFrictionCurveName);
    QVERIFY(forward && backward && curve);
    QCOMPARE(forward->dataCount(), 3);
    QCOMPARE(backward->dataCount(), 3);
    QCOMPARE(curve->dataCount(), 2 * ps::FrictionPlotStyle{}.curveSamples + 1);  // NaN at 0
    QCOMPARE(plot.legend->itemCount(), 3);
    QVERIFY(plot.legend->visible());
    QCOMPARE(plot.xAxis->label(), QStringLiteral("ω velocity [deg/s]"));
    QCOMPARE(plot.yAxis->label(), QStringLiteral("Ψ = u − k̂_g·cos θ [A]"));
  }

  void frictionPointsHaveTheGravityTermRemoved() {
    QCustomPlot plot;
    const ps::FrictionModel m = ps::paperFrictionModel();
    ps::plotFriction(plot, paperPoints(), fitOf(m));
    QCPGraph* forward = graphNamed(plot, ps::kFrictionForwardName);
    for (auto it = forward->data()->constBegin(); it != forward->data()->constEnd(); ++it)
      PS_NEAR(it->value, m.frictionA(it->key), 1e-12);  // Ψ = u − k_g·cos θ lies on the curve
  }

  void frictionCurveIsTheFittedModel() {
    QCustomPlot plot;
    const ps::FrictionModel m = ps::paperFrictionModel();
    ps::plotFriction(plot, paperPoints(), fitOf(m));
    QCPGraph* curve = graphNamed(plot, ps::kFrictionCurveName);
    int finite = 0;
    for (auto it = curve->data()->constBegin(); it != curve->data()->constEnd(); ++it) {
      if (std::isnan(it->value)) {
        QCOMPARE(it->key, 0.0);  // the jump at ω = 0 is a gap
        continue;
      }
      QCOMPARE(it->value, m.frictionA(it->key));
      ++finite;
    }
    QCOMPARE(finite, 2 * ps::FrictionPlotStyle{}.curveSamples);
    PS_NEAR(curve->data()->constBegin()->key, -1.05 * 0.8, 1e-12);
    QVERIFY(plot.xAxis->range().contains(-0.8) && plot.xAxis->range().contains(0.8));
  }

  void refusedFitShowsRawCurrentsAndNoCurve() {
    QCustomPlot plot;
    ps::FrictionFitResult refused;
    refused.error = "one direction only";
    const std::vector<ps::SweepPoint> points = paperPoints();
    ps::plotFriction(plot, points, refused);
    QCOMPARE(plot.graphCount(), 2);
    QVERIFY(!graphNamed(plot, ps::kFrictionCurveName));
    QVERIFY(plot.yAxis->label().contains(QStringLiteral("gravity not removed")));
    QCOMPARE(graphNamed(plot, ps::kFrictionForwardName)->data()->constBegin()->value,
             points[0].meanCurrentA);
    auto* title = qobject_cast<QCPTextElement*>(plot.plotLayout()->element(0, 0));
    QVERIFY(title);
    QVERIFY2(title->text().contains(QStringLiteral("one direction only")),
             qPrintable(title->text()));
  }

  void spectraShowATracePerVelocityAndTheTrend() {
    QCustomPlot plot;
    const auto spectra = fourSpectra();
    ps::plotSpectra(plot, spectra, trendLine());
    QCOMPARE(graphsIn(plot, plot.axisRect()), 4 + 2);  // traces, strong and weak peak markers
    QCPAxisRect* trend = ps::spectrumTrendRect(plot);
    QVERIFY(trend);
    QCOMPARE(graphsIn(plot, trend), 2 + 1);    // strong and weak peaks, the trend line
    QCOMPARE(plot.graph(0)->dataCount(), 50);  // 0.1 … 5 Hz: DC left out
    QCOMPARE(plot.graph(0)->data()->constBegin()->key, 0.1);
    QCOMPARE(plot.legend->itemCount(), 2);  // the markers; the colour scale names the traces
    QVERIFY(hasColorScale(plot));
    QCOMPARE(plot.xAxis->label(), QStringLiteral("frequency [Hz]"));
    QCOMPARE(plot.yAxis->label(), QStringLiteral("|F(ω_d − ω)| [deg/s]"));
    QCOMPARE(plot.yAxis->scaleType(), QCPAxis::stLogarithmic);
    QCOMPARE(trend->axis(QCPAxis::atBottom)->label(), QStringLiteral("|ω_d| [deg/s]"));
    QCOMPARE(trend->axis(QCPAxis::atLeft)->label(), QStringLiteral("peak frequency [Hz]"));
  }

  void peaksAreMarkedByProminence() {
    QCustomPlot plot;
    ps::plotSpectra(plot, fourSpectra(), trendLine());
    QCPGraph* strong = graphNamed(plot, ps::kSpectrumPeaksName);
    QCPGraph* weak = graphNamed(plot, ps::kSpectrumWeakPeaksName);
    QCOMPARE(strong->dataCount(), 3);
    QCOMPARE(weak->dataCount(), 1);
    PS_NEAR(weak->data()->constBegin()->key, 0.05 / 1.125, 1e-12);
    QCOMPARE(graphNamed(plot, ps::kTrendPeaksName)->dataCount(), 3);
    QCOMPARE(graphNamed(plot, ps::kTrendWeakPeaksName)->dataCount(), 1);
  }

  void trendLineIsCoresLine() {
    QCustomPlot plot;
    const ps::PeakTrend t = trendLine();
    ps::plotSpectra(plot, fourSpectra(), t);
    QCPGraph* line = nullptr;
    for (int i = 0; i < plot.graphCount(); ++i)
      if (plot.graph(i)->name().startsWith(QLatin1String(ps::kTrendLineName))) line = plot.graph(i);
    QVERIFY(line);
    QCOMPARE(line->dataCount(), 2);
    QCOMPARE(line->data()->constBegin()->value, t.interceptHz);
    const auto end = line->data()->constEnd() - 1;
    PS_NEAR(end->value, t.interceptHz + t.slopeHzPerDegS * end->key, 1e-12);
    QVERIFY(line->name().contains(QStringLiteral("1.125°")));
  }

  void noTrendLineWithoutATrend() {
    QCustomPlot plot;
    ps::plotSpectra(plot, fourSpectra(), ps::PeakTrend{});
    QCOMPARE(graphsIn(plot, ps::spectrumTrendRect(plot)), 2);
  }

  void oneVelocityCanBeShownAlone() {
    QCustomPlot plot;
    const auto spectra = fourSpectra();
    ps::SpectrumPlotStyle style;
    style.selected = 2;
    ps::plotSpectra(plot, spectra, trendLine(), style);
    QCOMPARE(graphsIn(plot, plot.axisRect()), 1 + 2);
    QCOMPARE(plot.graph(0)->name(), ps::spectrumLabel(spectra[2]));
    QCOMPARE(plot.graph(0)->name(), QStringLiteral("ω_d = +0.9 deg/s"));
    QCOMPARE(graphNamed(plot, ps::kSpectrumPeaksName)->dataCount(), 1);
    QCOMPARE(plot.legend->itemCount(), 3);  // the trace and the two markers
    QVERIFY(!hasColorScale(plot));
    QCOMPARE(graphsIn(plot, ps::spectrumTrendRect(plot)), 2 + 1 + 1);  // + the selected peak
  }

  void titleSpansThePanels() {
    QCustomPlot plot;
    ps::SpectrumPlotStyle style;
    style.title = QStringLiteral("Fig. 5");
    ps::plotSpectra(plot, fourSpectra(), trendLine(), style);
    QCOMPARE(plot.plotLayout()->columnCount(), 1);
    auto* title = qobject_cast<QCPTextElement*>(plot.plotLayout()->element(0, 0));
    QVERIFY(title && title->text() == QStringLiteral("Fig. 5"));
  }

  void emptyInputsPlotNothing() {
    QCustomPlot plot;
    ps::plotFriction(plot, {}, ps::FrictionFitResult{});
    QCOMPARE(plot.graphCount(), 2);
    QCOMPARE(plot.graph(0)->dataCount() + plot.graph(1)->dataCount(), 0);
    ps::plotSpectra(plot, {}, ps::PeakTrend{});
    QCOMPARE(graphsIn(plot, plot.axisRect()), 2);
  }

  void realSweepRendersLegibleFigures() {
    const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
    QVERIFY2(presets.error.isEmpty(), qPrintable(presets.error));
    const ps::PlantPreset& rig = presets.catalog.plants.at("paper-rig");
    const ps::SweepPlan plan;  // the default sweep, as positioner-cli identify runs it
    const ps::SweepRunResult run = ps::runVelocitySweep(plan, rig.plant, rig.encoder, 1);
    const ps::SweepAnalysis a = ps::analyzeSweep(run.points);
    QVERIFY2(a.fit.ok, a.fit.error.c_str());
    QCustomPlot friction, spectra;
    ps::plotFriction(friction, run.points, a.fit,
                     {QStringLiteral("Identified friction, paper-rig preset, default sweep"), 400});
    ps::plotSpectra(spectra, a.spectra, a.trend,
                    {QStringLiteral("Spectrum of ω_d − ω per velocity, paper-rig preset"), -1,
                     ps::SpectrumOptions{}.maxHz, ps::SpectrumOptions{}.minProminence});
    QCOMPARE(graphNamed(friction, ps::kFrictionForwardName)->dataCount(), 18);
    QCOMPARE(graphsIn(spectra, spectra.axisRect()), 36 + 2);
    QTemporaryDir tmp;
    const QString write = qEnvironmentVariable("POSITIONER_WRITE_FIGURES");
    const QString dir =
        write.isEmpty() ? tmp.path() : QStringLiteral(POSITIONER_SOURCE_DIR "/docs/figures");
    for (const auto& [plot, name] : {std::pair{&friction, "identify-friction.png"},
                                     std::pair{&spectra, "identify-spectrum.png"}}) {
      const QString path = dir + QLatin1Char('/') + QLatin1String(name);
      const QString why = ps::exportPlot(*plot, path, 1100, 600);
      QVERIFY2(why.isEmpty(), qPrintable(why));
      QVERIFY2(distinctColours(path) > 20, qPrintable(path));
    }
  }
};

QTEST_MAIN(TestIdentificationPlots)
#include "test_identification_plots.moc"
