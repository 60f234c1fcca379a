#pragma once
// What the identification wizard shows of a finished sweep: the fitted [k_g, F_c, F_s, F_v, v_s,
// δ_σ] with their 95 % intervals beside the paper's (22), the residual RMS or the fit's refusal
// reason, the spectral trend, and the two plots (friction as Fig. 6, spectra as Fig. 5 with a
// picker for one velocity or all). Each table cell keeps the exact value in Qt::UserRole.
#include <QWidget>

#include "studio/identify_job.h"

class QComboBox;
class QCustomPlot;
class QLabel;
class QTableWidget;
class QTabWidget;

namespace ps {

class IdentifyResultsView : public QWidget {
  Q_OBJECT
 public:
  // Columns of the parameter table.
  enum Column { kName = 0, kValue, kCiLow, kCiHigh, kUnit, kPaper, kColumns };

  explicit IdentifyResultsView(QWidget* parent = nullptr);

  void showOutcome(const IdentifyOutcome& outcome);  // a finished (not cancelled) sweep
  void clear();

  [[nodiscard]] QCustomPlot* frictionPlot() const { return m_friction; }
  [[nodiscard]] QCustomPlot* spectrumPlot() const { return m_spectrum; }
  [[nodiscard]] QTableWidget* parameterTable() const { return m_table; }
  // A remark beside the table (the wizard explains its choice of F̂_s there).
  void setNote(const QString& text);
  // Shows one velocity's spectrum (its index in the sweep) or all of them (-1).
  void selectSpectrum(int pointIndex);

 private:
  void replotSpectrum();
  void fitTable();

  IdentifyOutcome m_outcome;
  bool m_hasOutcome = false;
  QTableWidget* m_table = nullptr;
  QLabel* m_fitSummary = nullptr;
  QLabel* m_trendSummary = nullptr;
  QLabel* m_note = nullptr;
  QTabWidget* m_tabs = nullptr;
  QCustomPlot* m_friction = nullptr;
  QCustomPlot* m_spectrum = nullptr;
  QComboBox* m_spectrumPicker = nullptr;
};

}  // namespace ps
