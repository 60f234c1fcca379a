#pragma once
// The look every plot shares (run, live, overlay and grid views): the paper's colours (θ blue,
// φ/100 orange, the ±Δθ band dashed black), legible fonts, axis labels with units.
#include <QColor>
#include <QFont>
#include <QPen>
#include <QString>

class QCPAxis;
class QCPAxisRect;
class QCPLegend;
class QCPRange;
class QCustomPlot;

namespace ps::plotstyle {

inline constexpr double kPhiScale = 0.01;  // φ is drawn as φ/100, as in the paper

[[nodiscard]] QColor thetaColor();
[[nodiscard]] QColor phiColor();
[[nodiscard]] QColor currentColor();
[[nodiscard]] QColor omegaColor();
[[nodiscard]] QColor modeColor();
[[nodiscard]] QColor sigmaColor();
[[nodiscard]] QColor paletteColor(int index);  // distinct colours for overlaid runs

[[nodiscard]] QPen thetaPen();
[[nodiscard]] QPen phiPen();
[[nodiscard]] QPen bandPen();
[[nodiscard]] QPen tracePen(const QColor& color, double widthPx = 1.3);

[[nodiscard]] QFont tickFont();
[[nodiscard]] QFont labelFont();
[[nodiscard]] QFont legendFont();
[[nodiscard]] QFont titleFont();

[[nodiscard]] QString timeLabel();      // "time [s]"
[[nodiscard]] QString thetaPhiLabel();  // "θ [deg], φ/100 [A]"
[[nodiscard]] QString bandName();       // "θ_d ± Δθ"

// Empties the plot (graphs, items, layout) and gives it back one axis rect with a hidden legend
// in its top-right corner, as a new QCustomPlot has; xAxis, yAxis and legend point at them.
void resetPlot(QCustomPlot& plot);
// A new axis rect with default axes on the standard layers (background, grid, axes), styled.
[[nodiscard]] QCPAxisRect* makeAxisRect(QCustomPlot& plot);
// A legend in the top-right corner of the rect, on the legend layer, styled.
QCPLegend* addInsetLegend(QCPAxisRect& rect);

void styleAxis(QCPAxis& axis);
void styleAxisRect(QCPAxisRect& rect);  // every axis of the rect, and its grid
void styleLegend(QCPLegend& legend);

// A θ axis range over data [lo, hi]: symmetric about the setpoint so the band sits in the
// middle, never narrower than ±4 counts, with 5 % headroom.
[[nodiscard]] QCPRange bandFramedRange(double lo, double hi, double setpointDeg);
// [lo, hi] with 5 % headroom, at least minSpan wide (a flat trace gets a visible band).
[[nodiscard]] QCPRange paddedRange(double lo, double hi, double minSpan);

}  // namespace ps::plotstyle
