#pragma once
// Plot export by file suffix: .png, .pdf (QCustomPlot's own writers) and .svg (QSvgGenerator).
#include <QString>

class QCustomPlot;

namespace ps {

// Writes the plot at widthPx × heightPx (0: its current size); an error message or "".
[[nodiscard]] QString exportPlot(QCustomPlot& plot, const QString& path, int widthPx = 0,
                                 int heightPx = 0);

}  // namespace ps
