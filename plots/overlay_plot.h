#pragma once
// Several runs on one plot, to compare them: overlaid on one axis rect (θ of each run in its own
// colour, the ±Δθ band of the first run's setpoint), or one panel per run in a grid with the
// same scales, like the paper's Fig. 8. Each run's time starts at 0 at its first sample.
#include <QString>
#include <vector>

#include "experiment/sample.h"

class QCustomPlot;

namespace ps {

struct OverlayRun {
  QString label;  // legend entry or panel title, e.g. "switching PID, seed 1"
  std::vector<Sample> log;
};

struct OverlayStyle {
  QString title;
  bool showPhi = false;  // φ/100 of each run too, dotted in the run's colour
};

// Fills the plot (clears what was there) and replots it.
void plotOverlay(QCustomPlot& plot, const std::vector<OverlayRun>& runs,
                 const OverlayStyle& style = {});

struct GridStyle {
  QString title;
  int columns = 2;
};

// One axis rect per run (θ, φ/100 and the band of its own setpoint, as plotRun draws it), in
// rows of `columns`, every panel on the same time and value ranges; fills the plot and replots.
void plotRunGrid(QCustomPlot& plot, const std::vector<OverlayRun>& runs,
                 const GridStyle& style = {});

}  // namespace ps
