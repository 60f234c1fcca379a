#include "plots/run_plot.h"

#include <qcustomplot.h>

#include "plots/plot_style.h"
#include "units.h"

namespace ps {

namespace {
QVector<double> column(const std::vector<Sample>& log, double (*get)(const Sample&)) {
  QVector<double> v;
  v.reserve(static_cast<qsizetype>(log.size()));
  for (const Sample& s : log) v.push_back(get(s));
  return v;
}
}  // namespace

void plotRun(QCustomPlot& plot, const std::vector<Sample>& log, const RunPlotStyle& style) {
  plotstyle::resetPlot(plot);
  const QVector<double> t = column(log, [](const Sample& s) { return s.tS; });
  const QVector<double> theta = column(log, [](const Sample& s) { return s.thetaMeasDeg; });
  const double scale = style.phiScale;  // plotstyle::kPhiScale by default
  QVector<double> phi;
  phi.reserve(theta.size());
  for (const Sample& s : log) phi.push_back(s.phiA * scale);
  const double setpoint = log.empty() ? 0.0 : log.back().setpointDeg;

  QCPGraph* thetaGraph = plot.addGraph();
  thetaGraph->setName(QStringLiteral("θ measured [deg]"));
  thetaGraph->setPen(plotstyle::thetaPen());
  thetaGraph->setData(t, theta, true);
  QCPGraph* phiGraph = plot.addGraph();
  phiGraph->setName(QStringLiteral("φ/100 [A]"));
  phiGraph->setPen(plotstyle::phiPen());
  phiGraph->setData(t, phi, true);
  for (double side : {1.0, -1.0}) {
    QCPGraph* band = plot.addGraph();
    band->setName(plotstyle::bandName());
    band->setPen(plotstyle::bandPen());
    const double y = setpoint + side * kCountDeg;
    band->setData({t.isEmpty() ? 0.0 : t.front(), t.isEmpty() ? 1.0 : t.back()}, {y, y}, true);
    if (side < 0) plot.legend->removeItem(plot.legend->itemCount() - 1);
  }
  plot.xAxis->setLabel(plotstyle::timeLabel());
  plot.yAxis->setLabel(plotstyle::thetaPhiLabel());
  plot.legend->setVisible(true);
  plot.rescaleAxes();
  // Keep the band readable: never zoom in further than ±4 counts around the setpoint.
  const QCPRange y = plot.yAxis->range();
  plot.yAxis->setRange(plotstyle::bandFramedRange(y.lower, y.upper, setpoint));
  if (!style.title.isEmpty()) {
    plot.plotLayout()->insertRow(0);
    plot.plotLayout()->addElement(0, 0,
                                  new QCPTextElement(&plot, style.title, plotstyle::titleFont()));
  }
  plot.replot();
}

QString saveRunPng(const QString& path, const std::vector<Sample>& log, const RunPlotStyle& style) {
  QCustomPlot plot;
  plot.resize(style.widthPx, style.heightPx);
  plotRun(plot, log, style);
  if (!plot.savePng(path, style.widthPx, style.heightPx))
    return QStringLiteral("cannot write %1").arg(path);
  return {};
}

}  // namespace ps
