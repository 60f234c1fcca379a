#include "plots/live_plot.h"

#include <QLoggingCategory>
#include <QMouseEvent>
#include <QWheelEvent>
#include <cmath>

#include "plots/live_plot_private.h"
#include "plots/plot_style.h"
#include "units.h"

Q_LOGGING_CATEGORY(lcLivePlot, "ps.plots.live")

namespace ps {

using namespace live;

namespace {

double traceValue(LiveTrace trace, const Sample& s) {
  switch (trace) {
    case LiveTrace::kTheta:
      return s.thetaMeasDeg;
    case LiveTrace::kSetpoint:
      return s.setpointDeg;
    case LiveTrace::kPhi:
      return s.phiA * plotstyle::kPhiScale;
    case LiveTrace::kCurrent:
      return s.currentA;
    case LiveTrace::kOmega:
      return s.omegaMeasDegS;
    case LiveTrace::kMode:
      return s.mode;
    case LiveTrace::kSigma:
      return s.sigmaAPerS;
  }
  return 0.0;
}

// Two lines, always, so the row above the plot keeps its height as cursors come and go.
QString formatReadout(const std::array<std::optional<double>, 2>& t,
                      const std::array<std::optional<TracePoint>, 2>& theta) {
  if (!t[0] && !t[1]) return QStringLiteral("cursors: Shift+click sets 1, Ctrl+click sets 2\n ");
  QStringList first;
  for (std::size_t i = 0; i < 2; ++i) {
    if (!t[i]) continue;
    QString part = QStringLiteral("cursor %1: %2 s").arg(i + 1).arg(*t[i], 0, 'f', 3);
    if (theta[i]) part += QStringLiteral(", θ = %1°").arg(theta[i]->value, 0, 'f', 6);
    first << part;
  }
  QString second = QStringLiteral(" ");
  if (t[0] && t[1] && theta[0] && theta[1]) {
    const double dTheta = theta[1]->value - theta[0]->value;
    second = QStringLiteral("Δt = %1 s    Δθ = %2° (%3 counts)")
                 .arg(*t[1] - *t[0], 0, 'f', 3)
                 .arg(dTheta, 0, 'f', 6)
                 .arg(countsFromDeg(dTheta), 0, 'f', 1);
  }
  return first.join(QStringLiteral("    ")) + QLatin1Char('\n') + second;
}

}  // namespace

LivePlot::LivePlot(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  d->build(this);
  updateLayout();
  connect(d->plot, &QCustomPlot::beforeReplot, this, &LivePlot::refresh);
  d->plot->installEventFilter(this);
}

LivePlot::~LivePlot() {
  // The plot's layout owns the lower rect only while it is shown; hand it back to be deleted.
  if (!d->lowerShown) d->plot->plotLayout()->addElement(kLowerRow, 0, d->lowerRect);
}

void LivePlot::append(const std::vector<Sample>& samples) {
  std::size_t refused = 0;
  for (const Sample& s : samples) {
    if (!std::isfinite(s.tS) || (d->count > 0 && s.tS < d->lastTS)) {
      ++refused;
      continue;
    }
    for (std::size_t i = 0; i < kTraceCount; ++i)
      d->buffers[i].append(s.tS, traceValue(static_cast<LiveTrace>(i), s));
    d->lastTS = s.tS;
    ++d->count;
  }
  if (refused > 0)
    qCWarning(lcLivePlot) << "dropped" << refused << "samples with a time before the newest";
  if (!samples.empty()) d->dirty = true;
}

void LivePlot::clear() {
  for (TraceBuffer& b : d->buffers) b.clear();
  d->count = 0;
  d->lastTS = 0.0;
  ++d->feedVersion;
  d->dirty = true;
  if (d->cursorT[0] || d->cursorT[1]) clearCursors();
}

void LivePlot::replot() {
  if (!d->dirty) return;
  d->plot->replot();
}

void LivePlot::refresh() {
  d->dirty = false;
  QCPAxis* x = d->mainX();
  if (!d->paused) {
    if (d->count > 0) {
      x->setRange(d->lastTS - d->windowS, d->lastTS);
    } else {
      x->setRange(0.0, d->windowS);
    }
  }
  const QCPRange range = x->range();
  const int columns = std::max(d->mainRect->width() > 0 ? d->mainRect->width() : width(), 100);
  if (d->fedVersion != d->feedVersion || d->fedLower != range.lower || d->fedUpper != range.upper ||
      d->fedColumns != columns || d->fedCount != d->count) {
    for (std::size_t i = 0; i < kTraceCount; ++i)
      d->feed(static_cast<LiveTrace>(i), range.lower, range.upper, columns);
    d->fedVersion = d->feedVersion;
    d->fedLower = range.lower;
    d->fedUpper = range.upper;
    d->fedColumns = columns;
    d->fedCount = d->count;
  }
  if (!d->paused || d->fitOnce) {
    d->fitOnce = false;
    d->fitValueAxes();
  }
  updateCursorItems();
  emitCursorsIfChanged();
}

void LivePlot::updateLayout() {
  bool wantLower = false;
  for (LiveTrace t : kLowerTraces) wantLower = wantLower || d->visible[idx(t)];
  QCPLayoutGrid* layout = d->plot->plotLayout();
  if (wantLower && !d->lowerShown) {
    layout->addElement(kLowerRow, 0, d->lowerRect);
    layout->setRowStretchFactor(kMainRow, 3.0);
    layout->setRowStretchFactor(kLowerRow, 2.0);
    d->lowerRect->setVisible(true);
    d->lowerShown = true;
  } else if (!wantLower && d->lowerShown) {
    layout->take(d->lowerRect);
    layout->simplify();
    d->lowerRect->setVisible(false);
    d->lowerShown = false;
  }
  d->mainX()->setLabel(d->lowerShown ? QString() : plotstyle::timeLabel());
  for (std::size_t i = 0; i < kTraceCount; ++i) {
    const auto trace = static_cast<LiveTrace>(i);
    d->graphs[i]->setVisible(d->visible[i]);
    if (isLower(trace)) d->valueAxes[i]->setVisible(d->visible[i]);
  }
  d->bandLower->setVisible(d->visible[idx(LiveTrace::kSetpoint)]);
  // Keep the legend in trace order whatever order traces were switched on in.
  d->plot->legend->clearItems();
  for (std::size_t i = 0; i < kTraceCount; ++i)
    if (d->visible[i]) d->graphs[i]->addToLegend();
  updateCursorItems();
}

void LivePlot::updateCursorItems() {
  for (std::size_t c = 0; c < 2; ++c) {
    const bool on = d->cursorT[c].has_value();
    d->cursorMain[c]->setVisible(on);
    d->cursorLower[c]->setVisible(on && d->lowerShown);
    d->cursorLabel[c]->setVisible(on);
    if (!on) continue;
    d->cursorLabel[c]->position->setCoords(*d->cursorT[c], 0.0);
    for (QCPItemStraightLine* line : {d->cursorMain[c], d->cursorLower[c]}) {
      line->point1->setCoords(*d->cursorT[c], 0.0);
      line->point2->setCoords(*d->cursorT[c], 1.0);
    }
  }
  const TraceBuffer& theta = d->buffers[idx(LiveTrace::kTheta)];
  const std::array<std::optional<TracePoint>, 2> points = {
      d->cursorT[0] ? theta.nearest(*d->cursorT[0]) : std::nullopt,
      d->cursorT[1] ? theta.nearest(*d->cursorT[1]) : std::nullopt};
  const QString text = formatReadout(d->cursorT, points);
  d->readout->setText(text);
  d->readout->setTextColor(d->cursorT[0] || d->cursorT[1] ? Qt::black : QColor(120, 120, 120));
}

void LivePlot::emitCursorsIfChanged() {
  const CursorReadout now = cursors();
  const CursorReadout& was = d->lastReadout;
  if (now.valid == was.valid && now.t1S == was.t1S && now.t2S == was.t2S &&
      now.theta1Deg == was.theta1Deg && now.theta2Deg == was.theta2Deg)
    return;
  d->lastReadout = now;
  emit cursorsChanged(now);
}

void LivePlot::setTraceVisible(LiveTrace trace, bool visible) {
  if (d->visible[idx(trace)] == visible) return;
  d->visible[idx(trace)] = visible;
  ++d->feedVersion;
  d->dirty = true;
  updateLayout();
  d->plot->replot(QCustomPlot::rpQueuedReplot);
}

bool LivePlot::traceVisible(LiveTrace trace) const { return d->visible[idx(trace)]; }

void LivePlot::setWindowS(double windowS) {
  if (!std::isfinite(windowS) || windowS <= 0.0) {
    qCWarning(lcLivePlot) << "refused a scrolling window of" << windowS << "s";
    return;
  }
  d->windowS = windowS;
  d->dirty = true;
  d->plot->replot(QCustomPlot::rpQueuedReplot);
}

double LivePlot::windowS() const { return d->windowS; }

void LivePlot::setPaused(bool paused) {
  if (d->paused == paused) return;
  d->paused = paused;
  d->dirty = true;
  emit pausedChanged(paused);
  d->plot->replot(QCustomPlot::rpQueuedReplot);
}

bool LivePlot::paused() const { return d->paused; }

void LivePlot::autoscale() {
  if (d->paused && d->count > 0) {
    const TraceBuffer& theta = d->buffers[idx(LiveTrace::kTheta)];
    const double first = theta.firstTS();
    const double last = std::max(d->lastTS, first + kSampleTimeS);
    d->mainX()->setRange(first, last);
  }
  d->fitOnce = true;
  d->dirty = true;
  d->plot->replot();
}

void LivePlot::setBandDeg(double bandDeg) {
  if (!std::isfinite(bandDeg) || bandDeg < 0.0) {
    qCWarning(lcLivePlot) << "refused a band of" << bandDeg << "deg";
    return;
  }
  d->bandDeg = bandDeg;
  ++d->feedVersion;
  d->dirty = true;
  d->plot->replot(QCustomPlot::rpQueuedReplot);
}

void LivePlot::setCursor(int index, double tS) {
  if ((index != 0 && index != 1) || !std::isfinite(tS)) {
    qCWarning(lcLivePlot) << "refused cursor" << index << "at" << tS << "s";
    return;
  }
  d->cursorT[static_cast<std::size_t>(index)] = tS;
  d->dirty = true;
  updateCursorItems();
  emitCursorsIfChanged();
  d->plot->replot(QCustomPlot::rpQueuedReplot);
}

void LivePlot::clearCursors() {
  d->cursorT = {};
  d->dirty = true;
  updateCursorItems();
  emitCursorsIfChanged();
  d->plot->replot(QCustomPlot::rpQueuedReplot);
}

CursorReadout LivePlot::cursors() const {
  CursorReadout r;
  if (!d->cursorT[0] || !d->cursorT[1]) return r;
  const TraceBuffer& theta = d->buffers[idx(LiveTrace::kTheta)];
  const auto p1 = theta.nearest(*d->cursorT[0]);
  const auto p2 = theta.nearest(*d->cursorT[1]);
  r.t1S = *d->cursorT[0];
  r.t2S = *d->cursorT[1];
  if (!p1 || !p2) return r;
  r.valid = true;
  r.theta1Deg = p1->value;
  r.theta2Deg = p2->value;
  return r;
}

std::size_t LivePlot::sampleCount() const { return d->count; }
QCustomPlot* LivePlot::customPlot() const { return d->plot; }
QCPGraph* LivePlot::graph(LiveTrace trace) const { return d->graphs[idx(trace)]; }

std::size_t LivePlot::memoryBytes() const {
  std::size_t bytes = 0;
  for (const TraceBuffer& b : d->buffers) bytes += b.memoryBytes();
  return bytes;
}

bool LivePlot::eventFilter(QObject* watched, QEvent* event) {
  if (watched != d->plot) return QWidget::eventFilter(watched, event);
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* e = static_cast<QMouseEvent*>(event);
      const bool cursor1 = e->modifiers().testFlag(Qt::ShiftModifier);
      const bool cursor2 = e->modifiers().testFlag(Qt::ControlModifier);
      if (e->button() == Qt::LeftButton && (cursor1 || cursor2)) {
        QCPAxisRect* rect = d->plot->axisRectAt(e->position());
        if (rect == nullptr) rect = d->mainRect;
        setCursor(cursor1 ? 0 : 1, rect->axis(QCPAxis::atBottom)->pixelToCoord(e->position().x()));
        d->consumedPress = true;
        return true;
      }
      d->pressPos = e->position();
      d->dragging = e->button() == Qt::LeftButton;
      break;
    }
    case QEvent::MouseMove: {
      auto* e = static_cast<QMouseEvent*>(event);
      if (d->dragging && (e->position() - d->pressPos).manhattanLength() > 3.0) setPaused(true);
      break;
    }
    case QEvent::MouseButtonRelease:
      d->dragging = false;
      if (d->consumedPress) {
        d->consumedPress = false;
        return true;
      }
      break;
    case QEvent::Wheel:
      if (d->plot->axisRectAt(static_cast<QWheelEvent*>(event)->position()) != nullptr)
        setPaused(true);
      break;
    default:
      break;
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace ps
