#pragma once
// A friction identification over the rig the live session drives: the plan goes to
// Session::startSweep, the loop runs it at the session's pacing, progress comes from
// LoopStatus::sweep (polled here), and on Session::sweepFinished a completed sweep is analysed
// (analyzeSweep, the sim path's analysis) on a thread of its own. An early end — a refusal by the
// session, cancel, Stop, disable, e-stop, fault, soft limit — fits nothing and carries its reason.
// It never enables the motor: start() refuses while the motor is off. GUI thread only.
#include <QObject>
#include <QPointer>

#include "session/session.h"
#include "studio/identify_job.h"

class QThread;
class QTimer;

namespace ps {

class IdentifyLiveJob : public QObject {
  Q_OBJECT
 public:
  explicit IdentifyLiveJob(Session* session, QObject* parent = nullptr);
  ~IdentifyLiveJob() override;  // cancels a running sweep and waits for a running analysis

  [[nodiscard]] Session* session() const { return m_session.data(); }
  // "" when the plan went to the session (finished() follows), else why nothing was sent.
  [[nodiscard]] QString start(const IdentificationSetup& setup);
  void cancel();
  [[nodiscard]] bool isRunning() const { return m_phase != Phase::kIdle; }

 signals:
  // As IdentifyJob's: point 0-based (== points when done), fraction of the planned time.
  void progress(int point, int points, double fraction, int attempt);
  void finished(const ps::IdentifyOutcome& outcome);

 private:
  enum class Phase { kIdle, kStarting, kRunning, kAnalysing };

  void poll();
  void onSweepFinished(const SweepOutcome& sweep);
  void end(const QString& reason, std::vector<SweepPoint> points);
  void waitForWorker();

  QPointer<Session> m_session;
  QTimer* m_poll = nullptr;
  QThread* m_worker = nullptr;
  Phase m_phase = Phase::kIdle;
  IdentificationSetup m_setup;
  int m_startPolls = 0;      // polls since start() without seeing the sweep active
  bool m_cancelled = false;  // cancel() during the analysis: its result is dropped
};

}  // namespace ps
