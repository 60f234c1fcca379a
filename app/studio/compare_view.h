#pragma once
// The "Compare controllers" view, like the paper's Fig. 8 and 9: pick a scenario (fig8, fig9,
// fig10, fig11 or the current settings for the checked controllers), a seed and a duration, Run;
// a CompareJob runs them in the background (progress bar, Cancel), then the view shows one plot
// panel per run (θ with the ±Δθ band and φ/100, all in one figure) and the metrics table (a
// RunStore of its own, the run list's columns). "Export figure…" writes the figure as PNG, PDF
// or SVG (ps::exportPlot, by suffix).
//
// For `positioner-studio --scenario fig8 --screenshot F`: run("fig8"), wait for finished().
#include <QString>
#include <QWidget>
#include <memory>
#include <vector>

#include "devices/formats/presets.h"
#include "experiment/scenario.h"

class QComboBox;
class QCheckBox;
class QSpinBox;
class QDoubleSpinBox;
class QLineEdit;
class QPushButton;
class QProgressBar;
class QLabel;
class QTableView;
class QCustomPlot;
class QSplitter;

namespace ps {

class CompareJob;
class RunStore;
struct CompareOutcome;

class CompareView : public QWidget {
  Q_OBJECT
 public:
  explicit CompareView(QWidget* parent = nullptr);
  ~CompareView() override;  // cancels a running comparison

  // The template of "current settings" (MainWindow passes its session settings' scenario).
  void setCurrentScenario(const Scenario& scenario);
  void setSeed(std::uint64_t seed);
  void setDurationS(double durationS);
  void setControllers(const std::vector<ControllerKind>& kinds);  // "current settings" checks

  // "fig8" … "fig11" or "current": selects it in the picker and starts. Returns an error (the
  // view shows it too) or "" when the comparison started; finished() follows.
  QString run(const QString& scenarioName);
  void cancel();
  [[nodiscard]] bool isRunning() const;

  [[nodiscard]] int panelCount() const;  // plot panels shown (one per run of the last result)
  [[nodiscard]] RunStore* store() const { return m_store; }  // the last result's runs
  [[nodiscard]] QCustomPlot* figure() const { return m_figure; }
  QString exportFigure(const QString& path);  // .png, .pdf or .svg; an error or ""

 signals:
  void finished();  // after the panels and the table show the result (cancelled or not)
  void message(const QString& level, const QString& text);

 private:
  void buildUi();
  void onFinished(const CompareOutcome& outcome);
  void setRunning(bool running);
  void showStatus(const QString& text, bool error);
  void fitTable();  // the table as tall as its rows, the figure takes the rest
  [[nodiscard]] std::vector<ControllerKind> checkedControllers() const;

  PresetCatalog m_catalog;
  QString m_catalogError;
  Scenario m_current;
  CompareJob* m_job = nullptr;
  RunStore* m_store = nullptr;
  QComboBox* m_scenario = nullptr;
  std::vector<std::pair<ControllerKind, QCheckBox*>> m_controllerChecks;
  QLineEdit* m_seed = nullptr;
  QDoubleSpinBox* m_duration = nullptr;
  QPushButton* m_runButton = nullptr;
  QPushButton* m_cancelButton = nullptr;
  QPushButton* m_exportButton = nullptr;
  QProgressBar* m_progress = nullptr;
  QLabel* m_status = nullptr;
  QCustomPlot* m_figure = nullptr;
  QTableView* m_table = nullptr;
  QSplitter* m_splitter = nullptr;
  int m_panels = 0;
};

}  // namespace ps
