#include "studio/identify_results_view.h"

#include <qcustomplot.h>

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include "plots/friction_plot.h"
#include "plots/spectrum_plot.h"

namespace ps {

namespace {

constexpr std::array<const char*, kFrictionParameterCount> kLabels = {
    "k_g gravity", "F_c Coulomb", "F_s static", "F_v viscous", "v_s Stribeck", "δ_σ exponent"};
constexpr std::array<const char*, kFrictionParameterCount> kUnits = {"A",         "A",     "A",
                                                                     "A/(deg/s)", "deg/s", "–"};

QTableWidgetItem* numberItem(double v) {
  auto* item = new QTableWidgetItem(QString::number(v, 'g', 5));
  item->setData(Qt::UserRole, v);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

}  // namespace

IdentifyResultsView::IdentifyResultsView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  m_table = new QTableWidget(kFrictionParameterCount, kColumns);
  m_table->setObjectName(QStringLiteral("identifyParameters"));
  m_table->setHorizontalHeaderLabels(
      {tr("parameter"), tr("value"), tr("95 % low"), tr("95 % high"), tr("unit"), tr("(22)")});
  m_table->verticalHeader()->hide();
  m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  m_table->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  m_table->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  m_fitSummary = new QLabel;
  m_fitSummary->setObjectName(QStringLiteral("identifyFitSummary"));
  m_fitSummary->setWordWrap(true);
  m_trendSummary = new QLabel;
  m_trendSummary->setObjectName(QStringLiteral("identifyTrendSummary"));
  m_trendSummary->setWordWrap(true);
  m_note = new QLabel;
  m_note->setObjectName(QStringLiteral("identifyStaticNote"));
  m_note->setWordWrap(true);
  m_note->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  auto* tableRow = new QHBoxLayout;
  tableRow->addWidget(m_table);
  tableRow->addWidget(m_note, 1);
  layout->addLayout(tableRow);
  layout->addWidget(m_fitSummary);
  layout->addWidget(m_trendSummary);

  m_tabs = new QTabWidget;
  m_friction = new QCustomPlot;
  m_friction->setObjectName(QStringLiteral("identifyFrictionPlot"));
  auto* spectrumPage = new QWidget;
  auto* spectrumColumn = new QVBoxLayout(spectrumPage);
  spectrumColumn->setContentsMargins(0, 0, 0, 0);
  m_spectrumPicker = new QComboBox;
  m_spectrumPicker->setObjectName(QStringLiteral("identifySpectrumPicker"));
  m_spectrum = new QCustomPlot;
  m_spectrum->setObjectName(QStringLiteral("identifySpectrumPlot"));
  auto* pickerRow = new QHBoxLayout;
  pickerRow->addWidget(new QLabel(tr("Spectrum of")));
  pickerRow->addWidget(m_spectrumPicker, 1);
  spectrumColumn->addLayout(pickerRow);
  spectrumColumn->addWidget(m_spectrum, 1);
  m_tabs->addTab(m_friction, tr("Friction curve (Fig. 6)"));
  m_tabs->addTab(spectrumPage, tr("Spectrum of ω_d − ω (Fig. 5)"));
  layout->addWidget(m_tabs, 1);
  connect(m_spectrumPicker, &QComboBox::currentIndexChanged, this, [this] { replotSpectrum(); });
  clear();
}

void IdentifyResultsView::clear() {
  m_hasOutcome = false;
  m_outcome = {};
  m_table->clearContents();
  for (int r = 0; r < kFrictionParameterCount; ++r) {
    m_table->setItem(r, kName, new QTableWidgetItem(QString::fromUtf8(kLabels[r])));
    m_table->setItem(r, kUnit, new QTableWidgetItem(QString::fromUtf8(kUnits[r])));
  }
  m_fitSummary->setText(tr("No result yet: set the sweep and Run."));
  m_fitSummary->setStyleSheet(QString());
  m_trendSummary->clear();
  m_note->clear();
  const QSignalBlocker block(m_spectrumPicker);
  m_spectrumPicker->clear();
  fitTable();
  plotFriction(*m_friction, {}, FrictionFitResult{});
  plotSpectra(*m_spectrum, {}, PeakTrend{});
}

void IdentifyResultsView::showOutcome(const IdentifyOutcome& outcome) {
  clear();
  m_outcome = outcome;
  m_hasOutcome = true;
  const FrictionFitResult& fit = outcome.analysis.fit;
  const FrictionVector paper = paperFrictionModel().toVector();
  for (int r = 0; r < kFrictionParameterCount; ++r) {
    m_table->setItem(r, kPaper, numberItem(paper[r]));
    if (!fit.ok) continue;  // a refused fit reports nothing as valid
    const FittedParameter& p = fit.parameters[static_cast<std::size_t>(r)];
    m_table->setItem(r, kValue, numberItem(p.value));
    m_table->setItem(r, kCiLow, numberItem(p.ciLow));
    m_table->setItem(r, kCiHigh, numberItem(p.ciHigh));
  }
  if (fit.ok) {
    m_fitSummary->setStyleSheet(QString());
    m_fitSummary->setText(tr("Residual RMS %1 A over %2 points (%3 degrees of freedom, %4 "
                             "iterations); intervals are 95 %.")
                              .arg(fit.residualRmsA, 0, 'g', 4)
                              .arg(fit.observations)
                              .arg(fit.degreesOfFreedom)
                              .arg(fit.iterations));
  } else {
    m_fitSummary->setStyleSheet(QStringLiteral("color: #b71c1c;"));
    m_fitSummary->setText(tr("Fit refused: %1").arg(QString::fromStdString(fit.error)));
  }
  const PeakTrend& t = outcome.analysis.trend;
  m_trendSummary->setText(
      t.ok ? tr("Spectral peak f = %1 Hz/(deg/s)·|ω_d| %2 %3 Hz (r² %4, %5 peaks): a "
                "disturbance every %6° of travel.")
                 .arg(t.slopeHzPerDegS, 0, 'f', 4)
                 .arg(t.interceptHz < 0 ? QStringLiteral("−") : QStringLiteral("+"))
                 .arg(std::abs(t.interceptHz), 0, 'f', 4)
                 .arg(t.r2, 0, 'f', 3)
                 .arg(t.points)
                 .arg(t.slopeHzPerDegS > 0 ? 1.0 / t.slopeHzPerDegS : 0.0, 0, 'f', 4)
           : tr("Spectrum: fewer than 3 prominent peaks, no trend against ω_d."));
  fitTable();
  plotFriction(*m_friction, outcome.points, fit);
  const QSignalBlocker block(m_spectrumPicker);
  m_spectrumPicker->addItem(tr("all velocities"), -1);
  for (std::size_t i = 0; i < outcome.analysis.spectra.size(); ++i)
    m_spectrumPicker->addItem(spectrumLabel(outcome.analysis.spectra[i]), static_cast<int>(i));
  replotSpectrum();
}

void IdentifyResultsView::fitTable() {
  // Exactly as large as its cells: every column shows, the note beside it takes the rest.
  m_table->resizeColumnsToContents();
  m_table->resizeRowsToContents();
  const int frame = 2 * m_table->frameWidth();
  m_table->setFixedSize(
      m_table->horizontalHeader()->length() + frame,
      m_table->horizontalHeader()->height() + m_table->verticalHeader()->length() + frame);
}

void IdentifyResultsView::setNote(const QString& text) { m_note->setText(text); }

void IdentifyResultsView::selectSpectrum(int pointIndex) {
  const int index = m_spectrumPicker->findData(pointIndex);
  if (index >= 0) m_spectrumPicker->setCurrentIndex(index);
}

void IdentifyResultsView::replotSpectrum() {
  if (!m_hasOutcome) return;
  SpectrumPlotStyle style;
  style.selected = m_spectrumPicker->currentData().toInt();
  plotSpectra(*m_spectrum, m_outcome.analysis.spectra, m_outcome.analysis.trend, style);
}

}  // namespace ps
