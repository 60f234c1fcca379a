#pragma once
// A run plotted as in the paper's Fig. 8–11: θ (blue) against the ±Δθ tolerance band around the
// setpoint (dashed) and φ/100 (orange), both in degrees on one axis.
#include <QString>
#include <vector>

#include "experiment/sample.h"

class QCustomPlot;

namespace ps {

struct RunPlotStyle {
  QString title;
  double phiScale = 0.01;  // φ/100, as in the paper
  int widthPx = 900;
  int heightPx = 420;
};

// Fills a QCustomPlot with the run (clears what was there).
void plotRun(QCustomPlot& plot, const std::vector<Sample>& log, const RunPlotStyle& style);

// Renders the run offscreen to a PNG; returns an error message or an empty string.
[[nodiscard]] QString saveRunPng(const QString& path, const std::vector<Sample>& log,
                                 const RunPlotStyle& style);

}  // namespace ps
