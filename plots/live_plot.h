#pragma once
// The live view of a session: θ with the ±Δθ band around the setpoint and φ/100 as in the
// paper's figures, optional u, ω, s and σ, over a scrolling time window. Holds hours of data at
// 100 Hz in min/max-decimated buffers so a replot draws about one point pair per pixel column.
// Mouse: wheel zooms, drag pans (either pauses scrolling); two cursors with Δt/Δθ readouts.
#include <QString>
#include <QWidget>
#include <memory>
#include <vector>

#include "experiment/runner.h"

class QCustomPlot;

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
  void setPaused(bool paused);
  [[nodiscard]] bool paused() const;
  void autoscale();
  void setBandDeg(double bandDeg);  // default one count

  void setCursor(int index, double tS);  // index 0 or 1
  [[nodiscard]] CursorReadout cursors() const;

  [[nodiscard]] std::size_t sampleCount() const;
  [[nodiscard]] QCustomPlot* customPlot() const;

 signals:
  void cursorsChanged(const ps::CursorReadout& readout);
  void pausedChanged(bool paused);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace ps
