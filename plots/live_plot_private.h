#pragma once
// LivePlot's insides, shared by live_plot.cpp (behaviour: scrolling, pause, cursors, mouse) and
// live_plot_view.cpp (the QCustomPlot elements it builds and feeds). Nothing else includes it.
#include <qcustomplot.h>

#include <array>
#include <optional>
#include <vector>

#include "plots/live_plot.h"
#include "plots/trace_buffer.h"
#include "units.h"

namespace ps {

namespace live {

inline constexpr std::size_t kTraceCount = 7;
inline constexpr std::array<LiveTrace, 4> kLowerTraces = {LiveTrace::kCurrent, LiveTrace::kOmega,
                                                          LiveTrace::kMode, LiveTrace::kSigma};
inline constexpr int kLegendRow = 0;
inline constexpr int kMainRow = 1;
inline constexpr int kLowerRow = 2;

[[nodiscard]] inline std::size_t idx(LiveTrace trace) { return static_cast<std::size_t>(trace); }
[[nodiscard]] inline bool isLower(LiveTrace trace) {
  return trace != LiveTrace::kTheta && trace != LiveTrace::kSetpoint && trace != LiveTrace::kPhi;
}

struct Extent {
  double lo = 0.0;
  double hi = 0.0;
  bool valid = false;
  void add(double v) {
    lo = valid ? std::min(lo, v) : v;
    hi = valid ? std::max(hi, v) : v;
    valid = true;
  }
};

}  // namespace live

struct LivePlot::Private {
  QCustomPlot* plot = nullptr;
  QCPAxisRect* mainRect = nullptr;
  QCPAxisRect* lowerRect = nullptr;
  bool lowerShown = false;
  std::array<TraceBuffer, live::kTraceCount> buffers;
  std::array<QCPGraph*, live::kTraceCount> graphs{};
  QCPGraph* bandLower = nullptr;
  std::array<QCPAxis*, live::kTraceCount> valueAxes{};
  std::array<bool, live::kTraceCount> visible{true, true, true, false, false, false, false};
  std::array<live::Extent, live::kTraceCount> extents{};
  double windowS = 60.0;
  double bandDeg = kCountDeg;
  bool paused = false;
  bool dirty = true;
  bool fitOnce = false;
  std::size_t count = 0;
  double lastTS = 0.0;
  std::array<std::optional<double>, 2> cursorT;
  std::array<QCPItemStraightLine*, 2> cursorMain{};
  std::array<QCPItemStraightLine*, 2> cursorLower{};
  std::array<QCPItemText*, 2> cursorLabel{};  // "1", "2" at the top of the lines
  QCPTextElement* readout = nullptr;          // beside the legend, above the plot
  CursorReadout lastReadout;
  std::vector<TracePoint> scratch;
  QVector<QCPGraphData> graphData;
  // What the graphs were last fed for; a replot with the same key reuses it.
  int feedVersion = 0;
  int fedVersion = -1;
  double fedLower = 0.0, fedUpper = 0.0;
  int fedColumns = -1;
  std::size_t fedCount = 0;
  bool consumedPress = false;
  bool dragging = false;
  QPointF pressPos;

  QCPAxis* mainX() const { return mainRect->axis(QCPAxis::atBottom); }
  QCPAxis* lowerX() const { return lowerRect->axis(QCPAxis::atBottom); }
  QCPItemStraightLine* makeCursorLine(QCPAxisRect* rect, QCPAxis* valueAxis, const QColor& c);
  void build(QWidget* owner);  // the plot, its axis rects, graphs, legend and cursor items
  void feed(LiveTrace trace, double lower, double upper, int columns);
  void fitValueAxes();  // to the extents of the last feed
};

}  // namespace ps
