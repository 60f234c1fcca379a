#include "plots/plot_style.h"

#include <qcustomplot.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "units.h"

namespace ps::plotstyle {

QColor thetaColor() { return {31, 119, 180}; }
QColor phiColor() { return {255, 127, 14}; }
QColor currentColor() { return {44, 160, 44}; }
QColor omegaColor() { return {214, 39, 40}; }
QColor modeColor() { return {148, 103, 189}; }
QColor sigmaColor() { return {140, 86, 75}; }

QColor paletteColor(int index) {
  static const std::array<QColor, 10> kPalette = {
      QColor(31, 119, 180),  QColor(255, 127, 14), QColor(44, 160, 44),   QColor(214, 39, 40),
      QColor(148, 103, 189), QColor(140, 86, 75),  QColor(227, 119, 194), QColor(127, 127, 127),
      QColor(188, 189, 34),  QColor(23, 190, 207)};
  const auto n = static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>(((index % n) + n) % n)];
}

QPen tracePen(const QColor& color, double widthPx) { return QPen(color, widthPx); }
QPen thetaPen() { return tracePen(thetaColor(), 1.5); }
QPen phiPen() { return tracePen(phiColor(), 1.3); }
QPen bandPen() { return QPen(Qt::black, 1.0, Qt::DashLine); }

QFont tickFont() { return QFont(QStringLiteral("sans"), 10); }
QFont labelFont() { return QFont(QStringLiteral("sans"), 11); }
QFont legendFont() { return QFont(QStringLiteral("sans"), 10); }
QFont titleFont() { return QFont(QStringLiteral("sans"), 11, QFont::Bold); }

QString timeLabel() { return QStringLiteral("time [s]"); }
QString thetaPhiLabel() { return QStringLiteral("θ [deg], φ/100 [A]"); }
QString bandName() { return QStringLiteral("θ_d ± Δθ"); }

void resetPlot(QCustomPlot& plot) {
  plot.clearPlottables();
  plot.clearItems();
  plot.plotLayout()->clear();
  plot.plotLayout()->simplify();
  QCPAxisRect* rect = makeAxisRect(plot);
  plot.plotLayout()->addElement(0, 0, rect);
  plot.xAxis = rect->axis(QCPAxis::atBottom);
  plot.yAxis = rect->axis(QCPAxis::atLeft);
  plot.xAxis2 = rect->axis(QCPAxis::atTop);
  plot.yAxis2 = rect->axis(QCPAxis::atRight);
  plot.legend = addInsetLegend(*rect);
  plot.legend->setVisible(false);
}

QCPAxisRect* makeAxisRect(QCustomPlot& plot) {
  auto* rect = new QCPAxisRect(&plot, true);
  rect->setLayer(QStringLiteral("background"));
  for (QCPAxis* axis : rect->axes()) {
    axis->setLayer(QStringLiteral("axes"));
    axis->grid()->setLayer(QStringLiteral("grid"));
  }
  rect->setMinimumMargins(QMargins(15, 10, 24, 15));  // room for the last tick label
  styleAxisRect(*rect);
  return rect;
}

QCPLegend* addInsetLegend(QCPAxisRect& rect) {
  auto* legend = new QCPLegend;
  rect.insetLayout()->addElement(legend, Qt::AlignRight | Qt::AlignTop);
  rect.insetLayout()->setMargins(QMargins(12, 12, 12, 12));
  legend->setLayer(QStringLiteral("legend"));
  styleLegend(*legend);
  return legend;
}

void styleAxis(QCPAxis& axis) {
  axis.setTickLabelFont(tickFont());
  axis.setLabelFont(labelFont());
  axis.setLabelPadding(6);
  axis.grid()->setPen(QPen(QColor(220, 220, 220), 0, Qt::SolidLine));
  axis.grid()->setSubGridVisible(false);
  axis.grid()->setZeroLinePen(QPen(QColor(190, 190, 190), 0, Qt::SolidLine));
}

void styleAxisRect(QCPAxisRect& rect) {
  for (QCPAxis* axis : rect.axes()) styleAxis(*axis);
}

void styleLegend(QCPLegend& legend) {
  legend.setFont(legendFont());
  legend.setBrush(QColor(255, 255, 255, 225));
  legend.setBorderPen(QPen(QColor(160, 160, 160)));
  legend.setIconSize(24, 12);
}

QCPRange bandFramedRange(double lo, double hi, double setpointDeg) {
  const double half =
      std::max({std::abs(hi - setpointDeg), std::abs(lo - setpointDeg), 4.0 * kCountDeg});
  return {setpointDeg - 1.05 * half, setpointDeg + 1.05 * half};
}

QCPRange paddedRange(double lo, double hi, double minSpan) {
  const double mid = 0.5 * (lo + hi);
  const double half = 0.5 * std::max(hi - lo, minSpan) * 1.05;
  return {mid - half, mid + half};
}

}  // namespace ps::plotstyle
