#pragma once
// The live view of a session: θ with the ±Δθ band around the setpoint and φ/100 as in the
// paper's figures, optional u, ω, s and σ, over a scrolling time window. Holds hours of data at
// 100 Hz in min/max-decimated buffers so a replot draws about one point pair per pixel column.
// Mouse: wheel zooms, drag pans (either pauses scrolling); two cursors with Δt/Δθ readouts:
// Shift+left click places cursor 1, Ctrl+left click cursor 2.
// θ, the band and φ/100 share the upper axis (deg); u, ω, s and σ, when shown, get an axis rect
// below with one value axis each (u left, ω right, σ outer left, s outer right), same time axis.
// While scrolling, the value axes fit the visible data at every replot; paused, they stay where
// the user put them. Memory: see trace_buffer.h; seven traces hold 64 MB after 8 h at 100 Hz
// (positioner-plot-bench measured 61 MB of resident growth).
#include <QString>
#include <QWidget>
#include <memory>
#include <vector>

#include "experiment/sample.h"

class QCustomPlot;
class QCPGraph;

namespace ps {

enum class LiveTrace { kTheta, kSetpoint, kPhi, kCurrent, kOmega, kMode, kSigma };

struct CursorReadout {
  bool valid = false;  // both cursors placed
  double t1S = 0.0, t2S = 0.0, theta1Deg = 0.0, theta2Deg = 0.0;
  [[nodiscard]] double deltaTS() const { return t2S - t1S; }
  [[nodiscard]] double deltaThetaDeg() const { return theta2Deg - theta1Deg; }
};

class LivePlot : public QWidget {
  Q_OBJECT
 public:
  explicit LivePlot(QWidget* parent = nullptr);
  ~LivePlot() override;

  void append(const std::vector<Sample>& samples);  // marks dirty; replot() draws
  void clear();
  void replot();  // redraws if anything changed since the last replot

  void setTraceVisible(LiveTrace trace, bool visible);
  [[nodiscard]] bool traceVisible(LiveTrace trace) const;
  void setWindowS(double windowS);  // scrolling window width
  [[nodiscard]] double windowS() const;
  void setPaused(bool paused);
  [[nodiscard]] bool paused() const;
  // Scrolling: fits the value axes to the visible window. Paused: the time axis to all the
  // data held and the value axes to what that shows.
  void autoscale();
  void setBandDeg(double bandDeg);  // default one count

  void setCursor(int index, double tS);  // index 0 or 1
  void clearCursors();
  [[nodiscard]] CursorReadout cursors() const;  // θ is the stored sample nearest each cursor

  [[nodiscard]] std::size_t sampleCount() const;
  [[nodiscard]] QCustomPlot* customPlot() const;
  [[nodiscard]] QCPGraph* graph(LiveTrace trace) const;  // kSetpoint: the band's upper line
  [[nodiscard]] std::size_t memoryBytes() const;         // held by the trace buffers

 signals:
  void cursorsChanged(const ps::CursorReadout& readout);
  void pausedChanged(bool paused);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void refresh();  // before every replot: scroll, feed the visible points, fit, cursors
  void updateLayout();
  void updateCursorItems();
  void emitCursorsIfChanged();

  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace ps
