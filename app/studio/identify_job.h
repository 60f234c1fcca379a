#pragma once
// A friction identification in the background: the velocity sweep on the simulated axis
// (core's runVelocitySweep, unpaced) and its analysis (fit, spectra, trend) on a QThread of its
// own, never on the GUI thread. progress() and finished() are queued to the job's thread (the
// GUI thread). cancel() stops the sweep within one simulated second; destroying a running job
// cancels and waits for it, and none of its signals arrives after that. No widgets.
#include <QObject>
#include <atomic>
#include <vector>

#include "devices/formats/identification_export.h"
#include "identification/identification.h"

class QThread;

namespace ps {

struct IdentifyOutcome {
  IdentificationSetup setup;
  std::vector<SweepPoint> points;  // the completed points
  SweepAnalysis analysis;          // of the points; empty when cancelled
  bool cancelled = false;
  // A sweep in the live session: why it ended ("completed", "cancelled", "sweep refused: …",
  // "motor disabled", …); the analysis is empty unless "completed". Empty for the simulation.
  QString endReason;
};

class IdentifyJob : public QObject {
  Q_OBJECT
 public:
  explicit IdentifyJob(QObject* parent = nullptr);
  ~IdentifyJob() override;  // cancels and waits for a running sweep

  // Starts the sweep; false (nothing started) while one runs or when the setup does not
  // validate (plan, plant, encoder).
  bool start(const IdentificationSetup& setup);
  void cancel();
  [[nodiscard]] bool isRunning() const { return m_running; }

 signals:
  // point: 0-based, == points when done; fraction of the planned time, 0..1.
  void progress(int point, int points, double fraction, int attempt);
  void finished(const ps::IdentifyOutcome& outcome);

 private:
  void waitForWorker();

  QThread* m_worker = nullptr;
  std::atomic<bool> m_cancel{false};
  bool m_running = false;  // GUI thread only: set by start(), cleared before finished()
};

}  // namespace ps
