#include "plots/friction_plot.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "plots/plot_style.h"

namespace ps {

namespace {

QCPGraph* addPoints(QCustomPlot& plot, const QString& name, const QColor& color,
                    QCPScatterStyle::ScatterShape shape) {
  QCPGraph* g = plot.addGraph();
  g->setName(name);
  g->setLineStyle(QCPGraph::lsNone);
  g->setPen(QPen(color, 1.5));
  g->setScatterStyle(QCPScatterStyle(shape, color, color, 8));
  return g;
}

// −ω_max … ω_max, quadratically spaced towards 0 so the Stribeck dip is resolved; a NaN at 0
// breaks the line where Ψ jumps from −F_s to F_s.
QVector<QCPGraphData> curveData(const FrictionModel& m, double omegaMaxDegS, int samples) {
  QVector<QCPGraphData> data;
  const int n = std::max(samples, 2);
  for (int side : {-1, 1}) {
    for (int k = 0; k < n; ++k) {
      const int i = side < 0 ? n - k : k + 1;  // from the far end towards 0, then outwards
      const double r = static_cast<double>(i) / n;
      const double omega = side * omegaMaxDegS * r * r;
      data.push_back(QCPGraphData(omega, m.frictionA(omega)));
    }
    if (side < 0) data.push_back(QCPGraphData(0.0, std::numeric_limits<double>::quiet_NaN()));
  }
  return data;
}

}  // namespace

void plotFriction(QCustomPlot& plot, std::span<const SweepPoint> points,
                  const FrictionFitResult& fit, const FrictionPlotStyle& style) {
  plotstyle::resetPlot(plot);
  const double kg = fit.ok ? fit.model.gravityA : 0.0;
  QCPGraph* forward = addPoints(plot, QString::fromUtf8(kFrictionForwardName),
                                plotstyle::paletteColor(0), QCPScatterStyle::ssDisc);
  QCPGraph* backward = addPoints(plot, QString::fromUtf8(kFrictionBackwardName),
                                 plotstyle::paletteColor(3), QCPScatterStyle::ssSquare);
  double omegaMax = 0.0, lo = 0.0, hi = 0.0;
  for (const SweepPoint& p : points) {
    const double psi = p.meanCurrentA - kg * p.meanCosTheta;
    if (!std::isfinite(psi) || !std::isfinite(p.meanOmegaDegS)) continue;
    (p.meanOmegaDegS >= 0 ? forward : backward)->addData(p.meanOmegaDegS, psi);
    omegaMax = std::max(omegaMax, std::abs(p.meanOmegaDegS));
    lo = std::min(lo, psi);
    hi = std::max(hi, psi);
  }
  if (omegaMax <= 0) omegaMax = 1.0;
  if (fit.ok) {
    QCPGraph* curve = plot.addGraph();
    curve->setName(QString::fromUtf8(kFrictionCurveName));
    curve->setPen(QPen(Qt::black, 1.8));
    curve->data()->set(curveData(fit.model, 1.05 * omegaMax, style.curveSamples), true);
    for (auto it = curve->data()->constBegin(); it != curve->data()->constEnd(); ++it)
      if (std::isfinite(it->value)) {
        lo = std::min(lo, it->value);
        hi = std::max(hi, it->value);
      }
  }
  plot.xAxis->setLabel(QStringLiteral("ω velocity [deg/s]"));
  plot.yAxis->setLabel(fit.ok ? QStringLiteral("Ψ = u − k̂_g·cos θ [A]")
                              : QStringLiteral("u drive current [A] (gravity not removed)"));
  plot.xAxis->setRange(-1.1 * omegaMax, 1.1 * omegaMax);
  plot.yAxis->setRange(plotstyle::paddedRange(lo, hi, 0.1));
  plot.legend->setVisible(true);
  plot.axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignLeft | Qt::AlignTop);
  QString title = style.title;
  if (!fit.ok && !fit.error.empty())
    title += (title.isEmpty() ? QString() : QStringLiteral(": ")) +
             QStringLiteral("fit refused, ") + QString::fromStdString(fit.error);
  if (!title.isEmpty()) {
    plot.plotLayout()->insertRow(0);
    auto* text = new QCPTextElement(&plot, title, plotstyle::titleFont());
    plot.plotLayout()->addElement(0, 0, text);
  }
  plot.replot();
}

}  // namespace ps
