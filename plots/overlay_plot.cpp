#include "plots/overlay_plot.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cmath>

#include "plots/plot_style.h"
#include "units.h"

namespace ps {

namespace {

struct Extent {
  double lo = 0.0;
  double hi = 0.0;
  bool valid = false;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = valid ? std::min(lo, v) : v;
    hi = valid ? std::max(hi, v) : v;
    valid = true;
  }
};

double startOf(const std::vector<Sample>& log) { return log.empty() ? 0.0 : log.front().tS; }
// A run's samples open each period: n samples cover n periods.
double durationOf(const std::vector<Sample>& log) {
  return log.empty() ? 0.0 : log.back().tS - log.front().tS + kSampleTimeS;
}

QCPGraph* addTrace(QCustomPlot& plot, QCPAxisRect& rect, const std::vector<Sample>& log,
                   double (*value)(const Sample&), const QString& name, const QPen& pen) {
  QCPGraph* g = plot.addGraph(rect.axis(QCPAxis::atBottom), rect.axis(QCPAxis::atLeft));
  g->setName(name);
  g->setPen(pen);
  QVector<QCPGraphData> data;
  data.reserve(static_cast<qsizetype>(log.size()));
  const double t0 = startOf(log);
  for (const Sample& s : log) data.push_back(QCPGraphData(s.tS - t0, value(s)));
  g->data()->set(data, true);
  return g;
}

// θ_d ± Δθ of the run, as step lines through the setpoint's changes only.
void addBand(QCustomPlot& plot, QCPAxisRect& rect, const std::vector<Sample>& log, bool inLegend) {
  if (log.empty()) return;
  const double t0 = startOf(log);
  for (double side : {1.0, -1.0}) {
    QCPGraph* g = plot.addGraph(rect.axis(QCPAxis::atBottom), rect.axis(QCPAxis::atLeft));
    g->setName(plotstyle::bandName());
    g->setPen(plotstyle::bandPen());
    g->setLineStyle(QCPGraph::lsStepLeft);
    QVector<QCPGraphData> data;
    for (std::size_t i = 0; i < log.size(); ++i) {
      if (i > 0 && i + 1 < log.size() && log[i].setpointDeg == log[i - 1].setpointDeg) continue;
      data.push_back(QCPGraphData(log[i].tS - t0, log[i].setpointDeg + side * kCountDeg));
    }
    g->data()->set(data, true);
    if (!inLegend || side < 0) g->removeFromLegend();
  }
}

double theta(const Sample& s) { return s.thetaMeasDeg; }
double phiScaled(const Sample& s) { return s.phiA * plotstyle::kPhiScale; }

void addTitle(QCustomPlot& plot, const QString& title) {
  if (title.isEmpty()) return;
  plot.plotLayout()->insertRow(0);
  plot.plotLayout()->addElement(0, 0, new QCPTextElement(&plot, title, plotstyle::titleFont()));
}

}  // namespace

void plotOverlay(QCustomPlot& plot, const std::vector<OverlayRun>& runs,
                 const OverlayStyle& style) {
  plotstyle::resetPlot(plot);
  QCPAxisRect& rect = *plot.axisRect();
  Extent values;
  double durationS = 0.0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const OverlayRun& run = runs[i];
    const QColor color = plotstyle::paletteColor(static_cast<int>(i));
    addTrace(plot, rect, run.log, theta, run.label, plotstyle::tracePen(color, 1.0));
    for (const Sample& s : run.log) values.add(s.thetaMeasDeg);
    if (style.showPhi) {
      QPen pen = plotstyle::tracePen(color, 1.0);
      pen.setStyle(Qt::DotLine);
      addTrace(plot, rect, run.log, phiScaled, run.label + QStringLiteral(" φ/100 [A]"), pen);
      for (const Sample& s : run.log) values.add(phiScaled(s));
    }
    durationS = std::max(durationS, durationOf(run.log));
  }
  const double setpoint =
      runs.empty() || runs.front().log.empty() ? 0.0 : runs.front().log.back().setpointDeg;
  if (!runs.empty()) addBand(plot, rect, runs.front().log, true);
  plot.xAxis->setLabel(plotstyle::timeLabel());
  plot.yAxis->setLabel(style.showPhi ? plotstyle::thetaPhiLabel() : QStringLiteral("θ [deg]"));
  plot.xAxis->setRange(0.0, std::max(durationS, kSampleTimeS));
  plot.yAxis->setRange(values.valid ? plotstyle::bandFramedRange(values.lo, values.hi, setpoint)
                                    : plotstyle::bandFramedRange(setpoint, setpoint, setpoint));
  plot.legend->setVisible(!runs.empty());
  addTitle(plot, style.title);
  plot.replot();
}

void plotRunGrid(QCustomPlot& plot, const std::vector<OverlayRun>& runs, const GridStyle& style) {
  plotstyle::resetPlot(plot);
  if (runs.empty()) {
    addTitle(plot, style.title);
    plot.replot();
    return;
  }
  plot.plotLayout()->clear();  // the panels replace the default rect (and its legend)
  plot.plotLayout()->simplify();
  const int columns = std::max(style.columns, 1);
  auto* panels = new QCPLayoutGrid;
  plot.plotLayout()->addElement(0, 0, panels);
  // One legend for every panel, in a row of its own under them: inside a panel it would hide
  // part of that panel's traces.
  auto* legend = new QCPLegend;
  plot.plotLayout()->addElement(1, 0, legend);
  plot.plotLayout()->setRowStretchFactor(1, 0.001);
  legend->setLayer(QStringLiteral("legend"));
  legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plotstyle::styleLegend(*legend);
  legend->setBorderPen(Qt::NoPen);
  legend->setBrush(Qt::NoBrush);
  plot.legend = legend;
  auto* margins = new QCPMarginGroup(&plot);
  Extent values;
  double durationS = 0.0;
  std::vector<QCPAxisRect*> rects;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const OverlayRun& run = runs[i];
    auto* cell = new QCPLayoutGrid;
    panels->addElement(static_cast<int>(i) / columns, static_cast<int>(i) % columns, cell);
    cell->addElement(0, 0, new QCPTextElement(&plot, run.label, plotstyle::titleFont()));
    QCPAxisRect* rect = plotstyle::makeAxisRect(plot);
    cell->addElement(1, 0, rect);
    cell->setRowStretchFactor(0, 0.001);
    rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
    rect->axis(QCPAxis::atBottom)->setLabel(plotstyle::timeLabel());
    rect->axis(QCPAxis::atLeft)->setLabel(plotstyle::thetaPhiLabel());
    const bool first = i == 0;
    if (first) {  // the plot's axes and legend are the first panel's
      plot.xAxis = rect->axis(QCPAxis::atBottom);
      plot.yAxis = rect->axis(QCPAxis::atLeft);
      plot.xAxis2 = rect->axis(QCPAxis::atTop);
      plot.yAxis2 = rect->axis(QCPAxis::atRight);
    }
    QCPGraph* t = addTrace(plot, *rect, run.log, theta, QStringLiteral("θ measured [deg]"),
                           plotstyle::thetaPen());
    QCPGraph* p =
        addTrace(plot, *rect, run.log, phiScaled, QStringLiteral("φ/100 [A]"), plotstyle::phiPen());
    addBand(plot, *rect, run.log, first);
    if (!first) {
      t->removeFromLegend();
      p->removeFromLegend();
    }
    for (const Sample& s : run.log) {
      values.add(s.thetaMeasDeg);
      values.add(phiScaled(s));
    }
    durationS = std::max(durationS, durationOf(run.log));
    rects.push_back(rect);
  }
  const double setpoint =
      runs.empty() || runs.front().log.empty() ? 0.0 : runs.front().log.back().setpointDeg;
  const QCPRange y = values.valid ? plotstyle::bandFramedRange(values.lo, values.hi, setpoint)
                                  : plotstyle::bandFramedRange(setpoint, setpoint, setpoint);
  for (QCPAxisRect* rect : rects) {
    rect->axis(QCPAxis::atBottom)->setRange(0.0, std::max(durationS, kSampleTimeS));
    rect->axis(QCPAxis::atLeft)->setRange(y);
  }
  plot.legend->setVisible(true);
  addTitle(plot, style.title);
  plot.replot();
}

}  // namespace ps
