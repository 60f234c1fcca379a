#include <QVBoxLayout>

#include "plots/live_plot_private.h"
#include "plots/plot_style.h"
#include "units.h"

namespace ps {

using namespace live;

namespace {

struct TraceLook {
  QString legend;
  QString axisLabel;  // lower traces only
  QPen pen;
  double minSpan;  // of an autoscaled axis
};

TraceLook lookOf(LiveTrace trace) {
  using namespace plotstyle;
  switch (trace) {
    case LiveTrace::kTheta:
      return {QStringLiteral("θ [deg]"), {}, thetaPen(), 0.0};
    case LiveTrace::kSetpoint:
      return {bandName(), {}, bandPen(), 0.0};
    case LiveTrace::kPhi:
      return {QStringLiteral("φ/100 [A]"), {}, phiPen(), 0.0};
    case LiveTrace::kCurrent:
      return {QStringLiteral("u [A]"), QStringLiteral("u [A]"), tracePen(currentColor()), 0.02};
    case LiveTrace::kOmega:
      return {QStringLiteral("ω [deg/s]"), QStringLiteral("ω [deg/s]"), tracePen(omegaColor()),
              4.0 * kVelocityQuantumDegS};
    case LiveTrace::kMode:
      return {QStringLiteral("s (mode)"), QStringLiteral("s (mode, ±1)"),
              tracePen(QColor(148, 103, 189, 150), 1.0), 3.0};
    case LiveTrace::kSigma:
      return {QStringLiteral("σ [A/s]"), QStringLiteral("σ [A/s]"), tracePen(sigmaColor()), 0.01};
  }
  return {};
}

}  // namespace

QCPItemStraightLine* LivePlot::Private::makeCursorLine(QCPAxisRect* rect, QCPAxis* valueAxis,
                                                       const QColor& c) {
  auto* line = new QCPItemStraightLine(plot);
  line->setClipAxisRect(rect);
  for (QCPItemPosition* p : {line->point1, line->point2}) {
    p->setAxes(rect->axis(QCPAxis::atBottom), valueAxis);
    p->setAxisRect(rect);
    p->setTypeX(QCPItemPosition::ptPlotCoords);
    p->setTypeY(QCPItemPosition::ptAxisRectRatio);
  }
  line->setPen(QPen(c, 1.5));
  line->setVisible(false);
  return line;
}

void LivePlot::Private::feed(LiveTrace trace, double lower, double upper, int columns) {
  const std::size_t i = idx(trace);
  extents[i] = {};
  QCPGraph* g = graphs[i];
  if (!visible[i]) {
    g->data()->clear();
    if (trace == LiveTrace::kSetpoint) bandLower->data()->clear();
    return;
  }
  buffers[i].visible(lower, upper, static_cast<std::size_t>(columns), scratch);
  const double offset = trace == LiveTrace::kSetpoint ? bandDeg : 0.0;
  graphData.resize(static_cast<qsizetype>(scratch.size()));
  for (std::size_t k = 0; k < scratch.size(); ++k) {
    const TracePoint& p = scratch[k];
    graphData[static_cast<qsizetype>(k)] = QCPGraphData(p.tS, p.value + offset);
    if (p.tS >= lower && p.tS <= upper) {
      extents[i].add(p.value + offset);
      extents[i].add(p.value - offset);
    }
  }
  // A span between two stored points shows their line: frame it by them.
  if (!extents[i].valid)
    for (const TracePoint& p : scratch) extents[i].add(p.value);
  g->data()->set(graphData, true);
  if (trace == LiveTrace::kSetpoint) {
    for (QCPGraphData& p : graphData) p.value -= 2.0 * bandDeg;
    bandLower->data()->set(graphData, true);
  }
}

void LivePlot::Private::build(QWidget* owner) {
  auto* layout = new QVBoxLayout(owner);
  layout->setContentsMargins(0, 0, 0, 0);
  plot = new QCustomPlot(owner);
  layout->addWidget(plot);
  plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot->setNoAntialiasingOnDrag(true);

  mainRect = plot->axisRect();
  lowerRect = plotstyle::makeAxisRect(*plot);
  auto* margins = new QCPMarginGroup(plot);
  for (QCPAxisRect* rect : {mainRect, lowerRect}) {
    rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
    rect->axis(QCPAxis::atTop)->setVisible(false);
    rect->setMinimumMargins(QMargins(15, 10, 24, 15));  // room for the last tick label
  }
  mainRect->axis(QCPAxis::atRight)->setVisible(false);
  mainRect->axis(QCPAxis::atLeft)->setLabel(plotstyle::thetaPhiLabel());
  lowerX()->setLabel(plotstyle::timeLabel());
  QCPAxis* uAxis = lowerRect->axis(QCPAxis::atLeft);
  QCPAxis* omegaAxis = lowerRect->axis(QCPAxis::atRight);
  QCPAxis* sigmaAxis = lowerRect->addAxis(QCPAxis::atLeft);
  QCPAxis* modeAxis = lowerRect->addAxis(QCPAxis::atRight);
  for (QCPAxis* axis : {sigmaAxis, modeAxis}) {
    axis->setLayer(QStringLiteral("axes"));
    axis->grid()->setVisible(false);
  }
  valueAxes[idx(LiveTrace::kTheta)] = valueAxes[idx(LiveTrace::kSetpoint)] =
      valueAxes[idx(LiveTrace::kPhi)] = mainRect->axis(QCPAxis::atLeft);
  valueAxes[idx(LiveTrace::kCurrent)] = uAxis;
  valueAxes[idx(LiveTrace::kOmega)] = omegaAxis;
  valueAxes[idx(LiveTrace::kSigma)] = sigmaAxis;
  valueAxes[idx(LiveTrace::kMode)] = modeAxis;
  QSharedPointer<QCPAxisTickerFixed> modeTicker(new QCPAxisTickerFixed);
  modeTicker->setTickStep(1.0);
  modeTicker->setScaleStrategy(QCPAxisTickerFixed::ssNone);
  modeAxis->setTicker(modeTicker);
  modeAxis->setRange(-1.5, 1.5);
  QList<QCPAxis*> lowerValueAxes;
  for (LiveTrace trace : kLowerTraces) {
    QCPAxis* axis = valueAxes[idx(trace)];
    const TraceLook look = lookOf(trace);
    axis->setLabel(look.axisLabel);
    QColor labelColor = look.pen.color();
    labelColor.setAlpha(255);
    axis->setLabelColor(labelColor);
    axis->setTickLabels(true);
    lowerValueAxes << axis;
  }
  mainRect->setRangeZoomAxes({mainX()}, {valueAxes[0]});
  mainRect->setRangeDragAxes({mainX()}, {valueAxes[0]});
  lowerRect->setRangeZoomAxes({lowerX()}, lowerValueAxes);
  lowerRect->setRangeDragAxes({lowerX()}, lowerValueAxes);
  for (QCPAxisRect* rect : {mainRect, lowerRect}) plotstyle::styleAxisRect(*rect);
  connect(mainX(), qOverload<const QCPRange&>(&QCPAxis::rangeChanged), lowerX(),
          qOverload<const QCPRange&>(&QCPAxis::setRange));
  connect(lowerX(), qOverload<const QCPRange&>(&QCPAxis::rangeChanged), mainX(),
          qOverload<const QCPRange&>(&QCPAxis::setRange));

  // Created in drawing order: θ over φ/100, the band over both; u over the busy mode trace.
  for (LiveTrace trace :
       {LiveTrace::kPhi, LiveTrace::kTheta, LiveTrace::kSetpoint, LiveTrace::kMode,
        LiveTrace::kSigma, LiveTrace::kOmega, LiveTrace::kCurrent}) {
    const std::size_t i = idx(trace);
    QCPAxisRect* rect = isLower(trace) ? lowerRect : mainRect;
    QCPGraph* g = plot->addGraph(rect->axis(QCPAxis::atBottom), valueAxes[i]);
    const TraceLook look = lookOf(trace);
    g->setName(look.legend);
    // One-pixel cosmetic pens take the raster engine's fast line path; a wider antialiased pen
    // goes through the stroker and costs ~10× more over a dense trace.
    QPen pen = look.pen;
    pen.setWidthF(1.0);
    pen.setCosmetic(true);
    g->setPen(pen);
    if (trace == LiveTrace::kSetpoint || trace == LiveTrace::kMode)
      g->setLineStyle(QCPGraph::lsStepLeft);
    graphs[i] = g;
    if (trace != LiveTrace::kSetpoint) continue;
    bandLower = plot->addGraph(mainX(), valueAxes[0]);
    bandLower->setPen(plotstyle::bandPen());
    bandLower->setLineStyle(QCPGraph::lsStepLeft);
    bandLower->removeFromLegend();
  }

  // The legend gets its own row above the plot, so it never hides the newest samples.
  mainRect->insetLayout()->take(plot->legend);
  plot->plotLayout()->insertRow(kLegendRow);
  auto* legendRow = new QCPLayoutGrid;
  plot->plotLayout()->addElement(kLegendRow, 0, legendRow);
  plot->plotLayout()->setRowStretchFactor(kLegendRow, 0.001);
  legendRow->addElement(0, 0, plot->legend);
  readout = new QCPTextElement(plot, QString(), plotstyle::legendFont());
  readout->setTextFlags(Qt::AlignRight | Qt::AlignVCenter);
  readout->setMargins(QMargins(10, 4, 12, 2));
  legendRow->addElement(0, 1, readout);  // takes the rest of the width
  legendRow->setColumnStretchFactor(0, 0.001);
  legendRow->setMargins(QMargins(0, 0, 0, 0));
  plot->legend->setFillOrder(QCPLegend::foColumnsFirst);
  plot->legend->setMargins(QMargins(10, 6, 10, 2));
  plot->legend->setColumnSpacing(18);
  plotstyle::styleLegend(*plot->legend);
  plot->legend->setBorderPen(Qt::NoPen);
  plot->legend->setVisible(true);

  const std::array<QColor, 2> cursorColors = {QColor(0, 137, 123), QColor(216, 27, 96)};
  for (std::size_t c = 0; c < 2; ++c) {
    cursorMain[c] = makeCursorLine(mainRect, valueAxes[0], cursorColors[c]);
    cursorLower[c] = makeCursorLine(lowerRect, uAxis, cursorColors[c]);
    auto* label = new QCPItemText(plot);
    label->setClipAxisRect(mainRect);
    label->position->setAxes(mainX(), valueAxes[0]);
    label->position->setAxisRect(mainRect);
    label->position->setTypeX(QCPItemPosition::ptPlotCoords);
    label->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
    label->setPositionAlignment(Qt::AlignLeft | Qt::AlignTop);
    label->setPadding(QMargins(3, 1, 3, 1));
    label->setText(QString::number(c + 1));
    label->setFont(plotstyle::legendFont());
    label->setColor(cursorColors[c]);
    label->setVisible(false);
    cursorLabel[c] = label;
  }

  lowerRect->setVisible(false);  // outside the layout until a lower trace is shown
  mainX()->setRange(0.0, windowS);
}

void LivePlot::Private::fitValueAxes() {
  Extent main;
  for (LiveTrace t : {LiveTrace::kTheta, LiveTrace::kSetpoint, LiveTrace::kPhi}) {
    const Extent& e = extents[idx(t)];
    if (!e.valid) continue;
    main.add(e.lo);
    main.add(e.hi);
  }
  if (main.valid) valueAxes[0]->setRange(plotstyle::paddedRange(main.lo, main.hi, 8 * kCountDeg));
  for (LiveTrace t : kLowerTraces) {
    const Extent& e = extents[idx(t)];
    if (!e.valid || t == LiveTrace::kMode) continue;
    valueAxes[idx(t)]->setRange(plotstyle::paddedRange(e.lo, e.hi, lookOf(t).minSpan));
  }
}

}  // namespace ps
