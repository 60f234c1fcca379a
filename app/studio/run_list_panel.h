#pragma once
// The run list: a sortable table of a RunStore (multi-selection) with, below it, the panel's own
// overlay plot. Buttons:
//  - "Overlay selected": draws the selected runs that still have a log on one plot, in the
//    panel (θ of each run, the ±Δθ band of the first, in degrees against time in s);
//  - "Export CSV…": writes the selected run (exactly one, with a log) with writeRunCsv: every
//    setting and the metrics in the header; a failed write leaves no file;
//  - "Load CSV…": reads a file written by the studio or the CLI (csv_read.h) and appends it to
//    the store as a run (source "file …"), so it can be overlaid and compared.
// The buttons open file dialogs and show errors in a message box; the functions behind them are
// public, return the error (or ""), emit message() and never open a dialog, for MainWindow's
// log panel and for tests.
//
// The store is not owned (MainWindow owns it and feeds it Session::runFinished).
#include <QList>
#include <QString>
#include <QWidget>

class QTableView;
class QPushButton;
class QLabel;
class QCustomPlot;

namespace ps {

class RunStore;

class RunListPanel : public QWidget {
  Q_OBJECT
 public:
  explicit RunListPanel(RunStore* store, QWidget* parent = nullptr);

  [[nodiscard]] QList<int> selectedRunIds() const;  // StoredRun ids, in table order
  void selectRuns(const QList<int>& ids);           // replaces the selection

  // Overlays the selected runs; an error when none of them has a log.
  QString overlaySelected();
  [[nodiscard]] QList<int> overlaidRunIds() const;  // what the overlay plot shows now

  QString exportSelectedCsv(const QString& path);  // exactly one selected run with a log
  QString loadCsv(const QString& path);            // appends the run and selects it

  [[nodiscard]] QTableView* table() const { return m_table; }
  [[nodiscard]] QCustomPlot* overlayPlot() const { return m_plot; }

 signals:
  void message(const QString& level, const QString& text);  // "info", "warning", "error"

 private:
  void updateButtons();
  void showError(const QString& error);
  QString report(const QString& error, const QString& done);

  RunStore* m_store;
  QTableView* m_table = nullptr;
  QPushButton* m_overlayButton = nullptr;
  QPushButton* m_exportButton = nullptr;
  QPushButton* m_loadButton = nullptr;
  QLabel* m_status = nullptr;
  QCustomPlot* m_plot = nullptr;
  QList<int> m_overlaid;
};

}  // namespace ps
