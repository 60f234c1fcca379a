#pragma once
// The live session (design.md §2): the control loop on a worker thread over a Rig, paced at
// T_s by steady_clock deadlines. Every public function is called from the GUI thread, returns at
// once and never waits on the loop: commands go through a mutex-guarded queue held only for a
// push or a pop, the emergency stop through an atomic the loop reads every period, samples come
// back through a single-producer ring the GUI drains on its own timer.
#include <QDateTime>
#include <QObject>
#include <QString>
#include <functional>
#include <memory>
#include <vector>

#include "experiment/runner.h"
#include "rig.h"

namespace ps {

enum class Pacing { kRealTime, kTimes10, kAsFastAsPossible };
enum class GainsApply { kBumpless, kNextMove };  // now without a step in u, or at the next move

struct SoftLimits {
  double minDeg = -10.0;
  double maxDeg = 10.0;
  [[nodiscard]] bool contains(double thetaDeg) const {
    return thetaDeg >= minDeg && thetaDeg <= maxDeg;
  }
};

// What the loop runs with. `scenario` carries the controller, plant preset and parameters,
// payload, compensation and seed; its theta0, setpoint and duration are per move.
struct SessionSettings {
  Scenario scenario;
  SoftLimits limits;
  double runDurationS = 60.0;  // a move records for this long unless superseded
  Pacing pacing = Pacing::kRealTime;
};

// A finished move: the settings it ran with (theta0 = where it started, setpoint = the target,
// durationS = how long it ran) and its log and metrics, as the batch runner would give.
struct SessionRun {
  int id = 0;
  Scenario scenario;
  RunResult result;
  QDateTime startUtc;
  QString endReason;  // "completed", "superseded by run N", "stop", "emergency stop", "fault: …"
};

struct LoopStatus {
  RigState rigState = RigState::kDisconnected;
  QString faultText;
  bool emergencyStopLatched = false;
  double timeS = 0.0;  // loop time since start
  double setpointDeg = 0.0;
  double thetaMeasDeg = 0.0;
  double loopRateHz = 0.0;  // periods per wall second over the last second
  double jitterP99Ms = 0.0;  // |wake − deadline| over the last 1000 periods
  double jitterMaxMs = 0.0;
  long overruns = 0;          // periods whose work ended after the next deadline
  long droppedSamples = 0;    // samples the GUI did not drain in time (ring full)
  int activeRunId = 0;        // 0 when no move is recording
};

class LoopWorker;  // lives on the loop thread

class Session : public QObject {
  Q_OBJECT
 public:
  explicit Session(QObject* parent = nullptr);
  ~Session() override;  // safe-stops the rig and joins the thread

  // Builds the rig on the loop thread (its serial ports belong there) and starts the loop.
  // Replaces a running rig after a safe stop.
  void start(std::function<std::unique_ptr<Rig>()> makeRig, const SessionSettings& settings);
  void shutdown();

  // Commands, applied at the start of the next period. A refused command emits message().
  void enable();
  void disable();
  void moveTo(double setpointDeg);  // a new run; refused outside the soft limits
  void moveBy(double deltaDeg);
  void stepJog(int counts);
  void jog(double velocityDegS);  // hold-to-jog: the setpoint ramps; 0 ends the jog and holds
  void holdPosition();            // Stop: hold where the shaft is now, motor stays on
  void emergencyStop();           // current to zero, motor off, latched; within one period
  void resetEmergencyStop();      // unlatch (the motor stays off until enable())
  void setController(const ControllerSpec& controller, GainsApply apply);
  void setSettings(const SessionSettings& settings);  // plant, payload, limits, pacing…

  // GUI thread: appends the samples produced since the last call; returns how many.
  std::size_t drainSamples(std::vector<Sample>& out);
  [[nodiscard]] LoopStatus status() const;

  // Path of the live log the loop streams to disk (CSV, flushed every second).
  [[nodiscard]] QString liveLogPath() const;

 signals:
  void runFinished(const ps::SessionRun& run);
  void rigStateChanged(ps::RigState state, const QString& faultText);
  void message(const QString& level, const QString& text);  // "info", "warning", "error"

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace ps

Q_DECLARE_METATYPE(ps::SessionRun)
