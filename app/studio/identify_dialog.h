#pragma once
// Experiment → Identify friction…: the paper's Section IV-A on the simulated rig. The operator
// sets the sweep (IdentifySetupForm); the plant (preset, payload, friction, effects, noise) is
// the Plant panel's and the seed starts as its seed. Run hands the sweep to an IdentifyJob
// (unpaced, on its own thread) with a progress bar and Cancel; the result shows in an
// IdentifyResultsView. Then: Export CSV… (a folder), Export JSON…, Export plots…, "Apply to
// simulated rig" (the identified friction into the Plant panel, and the rig restarts with it) and
// "Use F̂_s for reset PID" (the Controller panel's custom reset tuning). The non-dialog methods
// do the same without file dialogs, for scripts and tests; each returns an error or "".
// "Run on" picks the simulated rig (IdentifyJob, unpaced) or the rig the live session drives
// (IdentifyLiveJob: the loop runs the plan at the session's pacing; the motor must be on, the
// wizard never enables it); both end in the same result, plots and exports.
#include <QDialog>
#include <functional>
#include <optional>

#include "studio/identify_job.h"

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;

namespace ps {

class ControllerPanel;
class IdentifyLiveJob;
class IdentifyResultsView;
class IdentifySetupForm;
class PlantPanel;
class Session;
struct LoopStatus;

class IdentifyDialog : public QDialog {
  Q_OBJECT
 public:
  enum class RunOn { kSimulatedRig = 0, kSession = 1 };

  // `session`: the live session "the rig the session drives" runs on (nullptr: refused).
  IdentifyDialog(PlantPanel* plant, ControllerPanel* controller, Session* session = nullptr,
                 QWidget* parent = nullptr);
  ~IdentifyDialog() override;  // cancels a running sweep

  [[nodiscard]] IdentifySetupForm* setupForm() const { return m_form; }
  [[nodiscard]] IdentifyResultsView* resultsView() const { return m_results; }
  // The last finished, not cancelled, sweep (nullptr before one).
  [[nodiscard]] const IdentifyOutcome* outcome() const {
    return m_hasOutcome ? &m_outcome : nullptr;
  }
  void setRunOn(RunOn where);
  [[nodiscard]] RunOn runOn() const;
  // The setup Run would use now: the form's sweep with the Plant panel's plant and the form's
  // seed (simulated rig), or the session's applied plant and seed (the session's rig).
  [[nodiscard]] std::optional<IdentificationSetup> currentSetup(QString* why) const;

  QString run();  // "" when the sweep started; finished() follows
  void cancel();
  [[nodiscard]] bool isRunning() const;

  QString exportCsv(const QString& dir);
  QString exportJson(const QString& path);
  // Two files beside `path`: <base>-friction.<ext> and <base>-spectrum.<ext> (.png, .pdf, .svg).
  QString exportPlots(const QString& path, int widthPx = 1000, int heightPx = 560);
  QString applyToSimulatedRig();
  QString applyStaticFrictionToResetPid();

  // Shows the Plant panel's preset and payload and takes its seed.
  void refreshFromPlant();
  // The serial settings of the session's rig when it is the serial one (the Devices dock's last
  // Connect), for the exported headers.
  void setSessionSerialSettings(std::function<std::optional<SerialSettings>()> provider) {
    m_serialOfSession = std::move(provider);
  }

 signals:
  void finished();  // after the result (or the cancel) shows
  void message(const QString& level, const QString& text);

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  void buildUi();
  [[nodiscard]] std::optional<IdentificationSetup> sessionSetup(QString* why) const;
  void showSessionRig();
  [[nodiscard]] std::optional<SerialSettings> sessionSerialSettings(const LoopStatus& status) const;
  void onProgress(int point, int points, double fraction, int attempt);
  void onFinished(const IdentifyOutcome& outcome);
  void setRunning(bool running);
  void updateButtons();
  void showStatus(const QString& text, bool error);
  QString report(const QString& what, const QString& error);  // status, log, returns error
  void fileAction(const std::function<QString(const QString&)>& action, const QString& title,
                  const QString& filter);

  PlantPanel* m_plant;
  std::function<std::optional<SerialSettings>()> m_serialOfSession;
  ControllerPanel* m_controller;
  IdentifyJob* m_job = nullptr;
  IdentifyLiveJob* m_live = nullptr;
  IdentifyOutcome m_outcome;
  bool m_hasOutcome = false;
  IdentifySetupForm* m_form = nullptr;
  IdentifyResultsView* m_results = nullptr;
  QComboBox* m_runOn = nullptr;
  QLabel* m_rig = nullptr;
  QLabel* m_status = nullptr;
  QProgressBar* m_progress = nullptr;
  QPushButton* m_run = nullptr;
  QPushButton* m_cancel = nullptr;
  QPushButton* m_exportCsv = nullptr;
  QPushButton* m_exportJson = nullptr;
  QPushButton* m_exportPlots = nullptr;
  QPushButton* m_applyPlant = nullptr;
  QPushButton* m_applyReset = nullptr;
};

}  // namespace ps
