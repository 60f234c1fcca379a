#pragma once
// The studio's main window: composes the panels around the live plot and wires them to the
// session. The e-stop strip sits above the tabs (always visible, Esc application-wide); a timer
// at 30 Hz drains the session's samples into the live plot, replots once and polls the status.
// The window holds no control logic: panels build requests, the session decides.
#include <QMainWindow>
#include <optional>
#include <vector>

#include "devices/formats/presets.h"
#include "session/session.h"
#include "studio/studio_options.h"

class QAction;
class QActionGroup;
class QTabWidget;
class QTimer;

namespace ps {

class AboutDialog;
class CompareView;
class ControllerPanel;
class DevicePanel;
class EStopBar;
class LivePlot;
class LogPanel;
class MotionPanel;
class PlantPanel;
class RunListPanel;
class RunStore;
class StatusPanel;
class StudiesView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  static constexpr int kDrainIntervalMs = 33;

  explicit MainWindow(const StudioOptions& options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  // The settings the panels show, or an error (nothing is applied then).
  [[nodiscard]] std::optional<SessionSettings> panelSettings(QString* why = nullptr) const;
  [[nodiscard]] const SessionSettings& appliedSettings() const { return m_settings; }

  // File actions without dialogs (the menu wraps them); each returns an error or "".
  QString saveConfiguration(const QString& path);
  QString loadConfiguration(const QString& path);  // shows and applies it (restarts the rig)
  QString exportLivePlot(const QString& path);     // .png, .pdf, .svg
  QString exportLiveLog(const QString& path);      // a copy of the session's live CSV log
  QString saveScreenshot(const QString& path);     // the whole window, as shown
  // Any widget as shown (the window, one of its dialogs) as a PNG; an error or "".
  static QString saveScreenshotOf(QWidget& widget, const QString& path);

  void setPacing(Pacing pacing);
  void setBusyWait(bool on);  // kDefaultBusyWaitMs before each deadline, or sleep to it
  void showCompareTab();
  void showStudiesTab();
  AboutDialog* showAbout();  // Help → About Positioner Studio… (one box, kept)
  // A run of a study re-run with its log, added to Runs, selected and overlaid there.
  QString openStudyRun(const Scenario& scenario, const QString& name);
  void showLiveTab();

  [[nodiscard]] Session& session() { return *m_session; }
  [[nodiscard]] ControllerPanel* controllerPanel() const { return m_controller; }
  [[nodiscard]] PlantPanel* plantPanel() const { return m_plant; }
  [[nodiscard]] MotionPanel* motionPanel() const { return m_motion; }
  [[nodiscard]] StatusPanel* statusPanel() const { return m_status; }
  [[nodiscard]] LogPanel* logPanel() const { return m_log; }
  [[nodiscard]] EStopBar* eStopBar() const { return m_eStop; }
  [[nodiscard]] LivePlot* livePlot() const { return m_livePlot; }
  [[nodiscard]] RunStore* runStore() const { return m_runs; }
  [[nodiscard]] RunListPanel* runListPanel() const { return m_runList; }
  [[nodiscard]] CompareView* compareView() const { return m_compare; }
  [[nodiscard]] StudiesView* studiesView() const { return m_studies; }
  [[nodiscard]] DevicePanel* devicePanel() const { return m_devices; }
  [[nodiscard]] const LoopStatus& lastStatus() const { return m_lastStatus; }

 public slots:
  void drain();  // the timer's slot: samples into the plot, one replot, status

 signals:
  void drained(const ps::LoopStatus& status);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildPanels();
  void buildMenus();
  void wirePanels();
  void wireSession();
  void restartRig(const SessionSettings& settings);
  void applyController(const ControllerSpec& spec, GainsApply mode);
  void applyLimits(const SoftLimits& limits, double runDurationS);
  void showSettings(const SessionSettings& settings);
  // QSettings: restores geometry and dock layout; returns the last settings if they still load.
  std::optional<SessionSettings> loadPersisted();
  void savePersisted();
  void warn(const QString& text);
  QString fileDialogAction(QString (MainWindow::*action)(const QString&), const QString& title,
                           const QString& filter, bool save);

  StudioOptions m_options;
  PresetCatalog m_catalog;
  Session* m_session = nullptr;
  SessionSettings m_settings;
  LoopStatus m_lastStatus;
  std::vector<Sample> m_drainBuffer;
  QTimer* m_drainTimer = nullptr;
  QTabWidget* m_tabs = nullptr;
  EStopBar* m_eStop = nullptr;
  LivePlot* m_livePlot = nullptr;
  ControllerPanel* m_controller = nullptr;
  PlantPanel* m_plant = nullptr;
  MotionPanel* m_motion = nullptr;
  StatusPanel* m_status = nullptr;
  LogPanel* m_log = nullptr;
  RunStore* m_runs = nullptr;
  RunListPanel* m_runList = nullptr;
  CompareView* m_compare = nullptr;
  StudiesView* m_studies = nullptr;
  DevicePanel* m_devices = nullptr;
  QActionGroup* m_pacing = nullptr;
  QAction* m_busyWait = nullptr;
};

}  // namespace ps
