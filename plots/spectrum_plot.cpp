#include "plots/spectrum_plot.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cmath>

#include "plots/plot_style.h"

namespace ps {

namespace {

constexpr char kTrendRectName[] = "spectrumTrend";

struct Extent {
  double lo = 0.0;
  double hi = 0.0;
  bool valid = false;
  void add(double v) {
    if (!std::isfinite(v) || v <= 0) return;  // a log axis shows positive values only
    lo = valid ? std::min(lo, v) : v;
    hi = valid ? std::max(hi, v) : v;
    valid = true;
  }
};

QCPGraph* addGraph(QCustomPlot& plot, QCPAxisRect& rect, const QString& name, const QPen& pen) {
  QCPGraph* g = plot.addGraph(rect.axis(QCPAxis::atBottom), rect.axis(QCPAxis::atLeft));
  g->setName(name);
  g->setPen(pen);
  return g;
}

QCPGraph* addMarkers(QCustomPlot& plot, QCPAxisRect& rect, const QString& name, bool filled,
                     const QColor& color) {
  QCPGraph* g = addGraph(plot, rect, name, QPen(color, 1.5));
  g->setLineStyle(QCPGraph::lsNone);
  g->setScatterStyle(QCPScatterStyle(filled ? QCPScatterStyle::ssDisc : QCPScatterStyle::ssCircle,
                                     QPen(color, 1.5), filled ? QBrush(color) : QBrush(), 8));
  return g;
}

void useLogAxis(QCPAxis& axis) {
  axis.setScaleType(QCPAxis::stLogarithmic);
  QSharedPointer<QCPAxisTickerLog> ticker(new QCPAxisTickerLog);
  axis.setTicker(ticker);
  axis.setNumberFormat(QStringLiteral("eb"));
  axis.setNumberPrecision(0);
}

void fillTrend(QCustomPlot& plot, QCPAxisRect& rect, std::span<const PointSpectrum> spectra,
               const PeakTrend& trend, const SpectrumPlotStyle& style, bool one) {
  QCPGraph* strong =
      addMarkers(plot, rect, QString::fromUtf8(kTrendPeaksName), true, plotstyle::paletteColor(0));
  QCPGraph* weak =
      addMarkers(plot, rect, QString::fromUtf8(kTrendWeakPeaksName), false, QColor(150, 150, 150));
  double omegaMax = 0.0;
  for (const PointSpectrum& s : spectra) {
    omegaMax = std::max(omegaMax, std::abs(s.omegaTargetDegS));
    if (!s.peak.found) continue;
    (s.peak.prominence >= style.minProminence ? strong : weak)
        ->addData(std::abs(s.omegaTargetDegS), s.peak.frequencyHz);
  }
  if (omegaMax <= 0) omegaMax = 1.0;
  if (trend.ok) {
    QCPGraph* line =
        addGraph(plot, rect,
                 QStringLiteral("%1: %2 Hz/(deg/s), λ = %3°")
                     .arg(QString::fromUtf8(kTrendLineName))
                     .arg(trend.slopeHzPerDegS, 0, 'f', 3)
                     .arg(trend.slopeHzPerDegS > 0 ? 1.0 / trend.slopeHzPerDegS : 0.0, 0, 'f', 3),
                 QPen(Qt::black, 1.5, Qt::DashLine));
    line->setData({0.0, 1.05 * omegaMax},
                  {trend.interceptHz, trend.interceptHz + trend.slopeHzPerDegS * 1.05 * omegaMax},
                  true);
  }
  if (one) {
    const PointSpectrum& s = spectra[static_cast<std::size_t>(style.selected)];
    if (s.peak.found) {
      QCPGraph* mark = addGraph(plot, rect, spectrumLabel(s), QPen(plotstyle::paletteColor(3), 2));
      mark->setLineStyle(QCPGraph::lsNone);
      mark->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle,
                                            QPen(plotstyle::paletteColor(3), 2), QBrush(), 14));
      mark->addData(std::abs(s.omegaTargetDegS), s.peak.frequencyHz);
    }
  }
  rect.axis(QCPAxis::atBottom)->setLabel(QStringLiteral("|ω_d| [deg/s]"));
  rect.axis(QCPAxis::atLeft)->setLabel(QStringLiteral("peak frequency [Hz]"));
  rect.axis(QCPAxis::atBottom)->setRange(0.0, 1.1 * omegaMax);
  rect.axis(QCPAxis::atLeft)->setRange(0.0, style.maxHz);
  QCPLegend* legend = plotstyle::addInsetLegend(rect);
  rect.insetLayout()->setInsetAlignment(0, Qt::AlignLeft | Qt::AlignTop);
  for (int i = 0; i < plot.graphCount(); ++i)
    if (QCPGraph* g = plot.graph(i); g->keyAxis()->axisRect() == &rect) {
      g->removeFromLegend(plot.legend);
      g->addToLegend(legend);
    }
  legend->setVisible(true);
}

}  // namespace

QString spectrumLabel(const PointSpectrum& s) {
  return QStringLiteral("ω_d = %1%2 deg/s")
      .arg(s.omegaTargetDegS > 0 ? QStringLiteral("+") : QString())
      .arg(s.omegaTargetDegS, 0, 'g', 4);
}

void plotSpectra(QCustomPlot& plot, std::span<const PointSpectrum> spectra, const PeakTrend& trend,
                 const SpectrumPlotStyle& style) {
  plotstyle::resetPlot(plot);
  const bool one = style.selected >= 0 && static_cast<std::size_t>(style.selected) < spectra.size();
  QCPAxisRect& rect = *plot.axisRect();
  double omegaLo = 0.0, omegaHi = 0.0;
  for (std::size_t i = 0; i < spectra.size(); ++i) {
    const double w = std::abs(spectra[i].omegaTargetDegS);
    omegaLo = i == 0 ? w : std::min(omegaLo, w);
    omegaHi = i == 0 ? w : std::max(omegaHi, w);
  }
  const QCPRange omegaRange(omegaLo, std::max(omegaHi, omegaLo + 1e-9));
  QCPColorGradient gradient(QCPColorGradient::gpJet);
  Extent amplitude;
  for (std::size_t i = 0; i < spectra.size(); ++i) {
    if (one && static_cast<int>(i) != style.selected) continue;
    const PointSpectrum& s = spectra[i];
    const QColor color =
        one ? plotstyle::paletteColor(0)
            : QColor::fromRgb(gradient.color(std::abs(s.omegaTargetDegS), omegaRange));
    QCPGraph* g = addGraph(plot, rect, spectrumLabel(s), QPen(color, one ? 1.5 : 1.0));
    for (std::size_t k = 1; k < s.spectrum.frequencyHz.size(); ++k) {  // DC is never shown
      if (s.spectrum.frequencyHz[k] > style.maxHz) break;
      g->addData(s.spectrum.frequencyHz[k], s.spectrum.amplitude[k]);
      amplitude.add(s.spectrum.amplitude[k]);
    }
    if (!one) g->removeFromLegend();
  }
  QCPGraph* strong = addMarkers(plot, rect, QString::fromUtf8(kSpectrumPeaksName), true, Qt::black);
  QCPGraph* weak =
      addMarkers(plot, rect, QString::fromUtf8(kSpectrumWeakPeaksName), false, Qt::black);
  for (std::size_t i = 0; i < spectra.size(); ++i) {
    if (one && static_cast<int>(i) != style.selected) continue;
    const SpectralPeak& p = spectra[i].peak;
    if (!p.found) continue;
    (p.prominence >= style.minProminence ? strong : weak)->addData(p.frequencyHz, p.amplitude);
    amplitude.add(p.amplitude);
  }
  useLogAxis(*plot.yAxis);
  plot.xAxis->setLabel(QStringLiteral("frequency [Hz]"));
  plot.yAxis->setLabel(QStringLiteral("|F(ω_d − ω)| [deg/s]"));
  plot.xAxis->setRange(0.0, style.maxHz);
  plot.yAxis->setRange(amplitude.valid ? QCPRange(amplitude.lo / 2, amplitude.hi * 3)
                                       : QCPRange(1e-6, 1e-2));
  plot.legend->setVisible(true);

  // The panels side by side in a row of their own, so a title above spans them all.
  plot.plotLayout()->take(&rect);
  plot.plotLayout()->simplify();
  auto* row = new QCPLayoutGrid;
  plot.plotLayout()->addElement(0, 0, row);
  row->addElement(0, 0, &rect);
  auto* margins = new QCPMarginGroup(&plot);
  rect.setMarginGroup(QCP::msTop | QCP::msBottom, margins);
  int column = 1;
  if (!one && !spectra.empty()) {
    auto* scale = new QCPColorScale(&plot);
    row->addElement(0, column++, scale);
    scale->setType(QCPAxis::atRight);
    scale->setGradient(gradient);
    scale->setDataRange(omegaRange);
    scale->setLabel(QStringLiteral("|ω_d| [deg/s]"));
    scale->setBarWidth(12);
    plotstyle::styleAxis(*scale->axis());
    scale->setMarginGroup(QCP::msTop | QCP::msBottom, margins);
  }
  QCPAxisRect* trendRect = plotstyle::makeAxisRect(plot);
  trendRect->setObjectName(QString::fromLatin1(kTrendRectName));
  row->addElement(0, column, trendRect);
  trendRect->setMarginGroup(QCP::msTop | QCP::msBottom, margins);
  row->setColumnStretchFactor(0, 3.0);
  if (column == 2) row->setColumnStretchFactor(1, 0.01);
  row->setColumnStretchFactor(column, 2.0);
  fillTrend(plot, *trendRect, spectra, trend, style, one);
  if (!style.title.isEmpty()) {
    plot.plotLayout()->insertRow(0);
    auto* text = new QCPTextElement(&plot, style.title, plotstyle::titleFont());
    plot.plotLayout()->addElement(0, 0, text);
    plot.plotLayout()->setRowStretchFactor(0, 0.01);
  }
  plot.replot();
}

QCPAxisRect* spectrumTrendRect(QCustomPlot& plot) {
  for (QCPAxisRect* r : plot.axisRects())
    if (r->objectName() == QLatin1String(kTrendRectName)) return r;
  return nullptr;
}

}  // namespace ps
