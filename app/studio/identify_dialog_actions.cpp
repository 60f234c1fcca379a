// IdentifyDialog's exports and the two apply actions.
#include <qcustomplot.h>

#include <QFileDialog>
#include <QFileInfo>
#include <QMessageBox>

#include "plots/plot_export.h"
#include "studio/controller_panel.h"
#include "studio/identify_dialog.h"
#include "studio/identify_results_view.h"
#include "studio/plant_panel.h"

namespace ps {

namespace {
constexpr int kStaticRow = 2;  // F_s in the order of (22)
}  // namespace

void IdentifyDialog::fileAction(const std::function<QString(const QString&)>& action,
                                const QString& title, const QString& filter) {
  const QString path = QFileDialog::getSaveFileName(this, title, {}, filter);
  if (path.isEmpty()) return;
  if (const QString why = action(path); !why.isEmpty()) QMessageBox::warning(this, title, why);
}

QString IdentifyDialog::exportCsv(const QString& dir) {
  if (!m_hasOutcome) return report(tr("Export CSV"), tr("nothing to export: run a sweep first"));
  const QString why =
      writeIdentificationCsv(dir, m_outcome.setup, m_outcome.points, m_outcome.analysis);
  if (why.isEmpty()) showStatus(tr("CSV written into %1").arg(dir), false);
  return report(tr("Export CSV"), why);
}

QString IdentifyDialog::exportJson(const QString& path) {
  if (!m_hasOutcome) return report(tr("Export JSON"), tr("nothing to export: run a sweep first"));
  const QString why =
      writeIdentificationJson(path, m_outcome.setup, m_outcome.points, m_outcome.analysis);
  if (why.isEmpty()) showStatus(tr("JSON written to %1").arg(path), false);
  return report(tr("Export JSON"), why);
}

QString IdentifyDialog::exportPlots(const QString& path, int widthPx, int heightPx) {
  if (!m_hasOutcome) return report(tr("Export plots"), tr("nothing to export: run a sweep first"));
  const QFileInfo info(path);
  const QString base = info.dir().filePath(info.completeBaseName());
  const QString suffix = info.suffix().toLower();
  QString why;
  if (suffix != QLatin1String("png") && suffix != QLatin1String("pdf") &&
      suffix != QLatin1String("svg"))
    why = tr("cannot write %1: use .png, .pdf or .svg").arg(path);
  if (why.isEmpty())
    why = exportPlot(*m_results->frictionPlot(), base + QStringLiteral("-friction.") + suffix,
                     widthPx, heightPx);
  if (why.isEmpty())
    why = exportPlot(*m_results->spectrumPlot(), base + QStringLiteral("-spectrum.") + suffix,
                     widthPx, heightPx);
  if (why.isEmpty())
    showStatus(tr("Plots written to %1-friction/-spectrum.%2").arg(base, suffix), false);
  return report(tr("Export plots"), why);
}

QString IdentifyDialog::applyToSimulatedRig() {
  const QString what = tr("Apply to simulated rig");
  if (!m_hasOutcome || !m_outcome.analysis.fit.ok)
    return report(what, tr("no accepted fit to apply"));
  auto scenario = m_plant->scenario(m_controller->spec().value_or(ControllerSpec{}));
  if (!scenario)
    return report(what, tr("the Plant panel's settings are refused: ") + m_plant->problem());
  const FrictionModel& m = m_outcome.analysis.fit.model;
  // The panel holds friction before the payload's scale, which multiplies F_c and F_s only.
  const double scale = scenario->plant.frictionScale;
  FrictionParams& f = scenario->plant.friction;
  const double rise = m.staticA / scale - f.staticA;
  f.coulombA = m.coulombA / scale;
  f.staticA = m.staticA / scale;
  f.dwellStaticForwardA += rise;
  f.dwellStaticBackwardA += rise;
  f.viscousAPerDegS = m.viscousAPerDegS;
  f.stribeckVelocityDegS = m.stribeckVelocityDegS;
  f.stribeckExponent = m.stribeckExponent;
  if (const std::string invalid = scenario->validate(); !invalid.empty())
    return report(what, tr("refused: ") + QString::fromStdString(invalid));
  m_plant->setScenario(*scenario);
  if (const QString problem = m_plant->problem(); !problem.isEmpty())
    return report(what, tr("the Plant panel refuses it: ") + problem);
  m_plant->requestApply();  // as the panel's own Apply: MainWindow restarts the rig
  showStatus(tr("Plant panel: F_c %1 A, F_s %2 A, F_v %3 A/(deg/s), v_s %4 deg/s, δ_σ %5 "
                "(friction scale %6); the simulated rig restarts with them.")
                 .arg(f.coulombA, 0, 'g', 5)
                 .arg(f.staticA, 0, 'g', 5)
                 .arg(f.viscousAPerDegS, 0, 'g', 5)
                 .arg(f.stribeckVelocityDegS, 0, 'g', 5)
                 .arg(f.stribeckExponent, 0, 'g', 5)
                 .arg(scale),
             false);
  emit message(QStringLiteral("info"), tr("identify: ") + m_status->text());
  return {};
}

QString IdentifyDialog::applyStaticFrictionToResetPid() {
  const QString what = tr("Use F̂_s for reset PID");
  if (!m_hasOutcome || !m_outcome.analysis.fit.ok)
    return report(what, tr("no accepted fit to apply"));
  const double fs = m_outcome.analysis.fit.parameters[kStaticRow].value;
  if (!m_controller->setResetStaticEstimate(fs))
    return report(what, tr("F̂_s = %1 A is outside 0 … %2 A").arg(fs).arg(kCurrentLimitA));
  showStatus(tr("Controller panel: reset PID custom tuning, F̂_s = %1 A (δ kept at %2 s). "
                "Choose the reset PID there and Apply to use it.")
                 .arg(fs, 0, 'f', 4)
                 .arg(m_controller->resetFields().dwellTimeS),
             false);
  emit message(QStringLiteral("info"), tr("identify: ") + m_status->text());
  return {};
}

}  // namespace ps
