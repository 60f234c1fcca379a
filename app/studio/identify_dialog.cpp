#include "studio/identify_dialog.h"

#include <QComboBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSplitter>
#include <QVBoxLayout>
#include <cmath>
#include <numbers>

#include "studio/controller_panel.h"
#include "studio/identify_live_job.h"
#include "studio/identify_results_view.h"
#include "studio/identify_setup_form.h"
#include "studio/plant_panel.h"

namespace ps {

namespace {

constexpr int kStaticRow = 2;  // F_s in the order of (22)

QString onOff(bool on) { return on ? QObject::tr("on") : QObject::tr("off"); }

}  // namespace

IdentifyDialog::IdentifyDialog(PlantPanel* plant, ControllerPanel* controller, Session* session,
                               QWidget* parent)
    : QDialog(parent), m_plant(plant), m_controller(controller) {
  setObjectName(QStringLiteral("identifyDialog"));
  setWindowTitle(tr("Identify friction (Section IV-A)"));
  m_job = new IdentifyJob(this);
  m_live = new IdentifyLiveJob(session, this);
  buildUi();
  connect(m_job, &IdentifyJob::progress, this, &IdentifyDialog::onProgress);
  connect(m_job, &IdentifyJob::finished, this, &IdentifyDialog::onFinished);
  connect(m_live, &IdentifyLiveJob::progress, this, &IdentifyDialog::onProgress);
  connect(m_live, &IdentifyLiveJob::finished, this, &IdentifyDialog::onFinished);
  if (session)
    connect(session, &Session::rigStateChanged, this, [this] {
      if (!isRunning() && runOn() == RunOn::kSession) showSessionRig();
    });
  connect(m_plant, &PlantPanel::changed, this, [this] {
    if (!isRunning()) refreshFromPlant();
  });
  refreshFromPlant();
  resize(1280, 760);
}

IdentifyDialog::~IdentifyDialog() {
  m_job->cancel();
  m_live->cancel();
}

void IdentifyDialog::buildUi() {
  auto* left = new QWidget;
  auto* column = new QVBoxLayout(left);
  m_runOn = new QComboBox;
  m_runOn->setObjectName(QStringLiteral("identifyRunOn"));
  m_runOn->addItem(tr("simulated rig (unpaced)"), int(RunOn::kSimulatedRig));
  m_runOn->addItem(tr("the rig the session drives (real time)"), int(RunOn::kSession));
  auto* runOnRow = new QHBoxLayout;
  runOnRow->addWidget(new QLabel(tr("Run on:")));
  runOnRow->addWidget(m_runOn, 1);
  column->addLayout(runOnRow);
  m_rig = new QLabel;
  m_rig->setObjectName(QStringLiteral("identifyRig"));
  m_rig->setWordWrap(true);
  column->addWidget(m_rig);
  m_form = new IdentifySetupForm;
  column->addWidget(m_form);
  m_run = new QPushButton(tr("Run sweep"));
  m_run->setObjectName(QStringLiteral("identifyRun"));
  m_run->setDefault(true);
  m_cancel = new QPushButton(tr("Cancel"));
  m_cancel->setObjectName(QStringLiteral("identifyCancel"));
  auto* runRow = new QHBoxLayout;
  runRow->addWidget(m_run);
  runRow->addWidget(m_cancel);
  column->addLayout(runRow);
  m_progress = new QProgressBar;
  m_progress->setObjectName(QStringLiteral("identifyProgress"));
  m_progress->setRange(0, 1000);
  m_progress->setValue(0);
  column->addWidget(m_progress);
  m_status = new QLabel;
  m_status->setObjectName(QStringLiteral("identifyStatus"));
  m_status->setWordWrap(true);
  column->addWidget(m_status);

  auto* results = new QGroupBox(tr("Result"));
  auto* grid = new QGridLayout(results);
  m_exportCsv = new QPushButton(tr("Export CSV…"));
  m_exportJson = new QPushButton(tr("Export JSON…"));
  m_exportPlots = new QPushButton(tr("Export plots…"));
  m_applyPlant = new QPushButton(tr("Apply to simulated rig"));
  m_applyReset = new QPushButton(tr("Use F̂_s for reset PID"));
  m_exportCsv->setObjectName(QStringLiteral("identifyExportCsv"));
  m_exportJson->setObjectName(QStringLiteral("identifyExportJson"));
  m_exportPlots->setObjectName(QStringLiteral("identifyExportPlots"));
  m_applyPlant->setObjectName(QStringLiteral("identifyApplyPlant"));
  m_applyReset->setObjectName(QStringLiteral("identifyApplyReset"));
  m_applyPlant->setToolTip(
      tr("Puts the identified F_c, F_s, F_v, v_s and δ_σ into the Plant panel (divided by the "
         "payload's friction scale where it applies) and restarts the simulated rig with them. "
         "k̂_g is not applied: the simulated gravity follows the payload."));
  grid->addWidget(m_exportCsv, 0, 0);
  grid->addWidget(m_exportJson, 0, 1);
  grid->addWidget(m_exportPlots, 0, 2);
  grid->addWidget(m_applyPlant, 1, 0, 1, 2);
  grid->addWidget(m_applyReset, 1, 2);
  column->addWidget(results);
  column->addStretch();
  auto* scroll = new QScrollArea;  // a small screen scrolls the settings, nothing is clipped
  scroll->setWidget(left);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setMinimumWidth(440);

  m_results = new IdentifyResultsView;
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(scroll);
  split->addWidget(m_results);
  split->setStretchFactor(1, 1);
  split->setSizes({420, 860});
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(split);

  connect(m_runOn, &QComboBox::currentIndexChanged, this, [this] {
    m_form->setSeedApplies(runOn() == RunOn::kSimulatedRig,
                           tr("the session's rig runs with its own seed (Plant panel)"));
    if (!isRunning()) refreshFromPlant();
  });
  connect(m_run, &QPushButton::clicked, this, [this] { run(); });
  connect(m_cancel, &QPushButton::clicked, this, &IdentifyDialog::cancel);
  connect(m_exportCsv, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Export CSV into folder"));
    if (!dir.isEmpty()) exportCsv(dir);
  });
  connect(m_exportJson, &QPushButton::clicked, this, [this] {
    fileAction([this](const QString& path) { return exportJson(path); }, tr("Export JSON"),
               tr("JSON (*.json)"));
  });
  connect(m_exportPlots, &QPushButton::clicked, this, [this] {
    fileAction([this](const QString& path) { return exportPlots(path); }, tr("Export plots"),
               tr("PNG image (*.png);;PDF document (*.pdf);;SVG drawing (*.svg)"));
  });
  connect(m_applyPlant, &QPushButton::clicked, this, [this] { applyToSimulatedRig(); });
  connect(m_applyReset, &QPushButton::clicked, this, [this] { applyStaticFrictionToResetPid(); });
  setRunning(false);
}

void IdentifyDialog::showEvent(QShowEvent* event) {
  if (!isRunning()) refreshFromPlant();
  QDialog::showEvent(event);
}

void IdentifyDialog::refreshFromPlant() {
  if (runOn() == RunOn::kSession) return showSessionRig();
  const auto scenario = m_plant->scenario(m_controller->spec().value_or(ControllerSpec{}));
  if (!scenario) {
    m_rig->setStyleSheet(QStringLiteral("color: #b71c1c;"));
    m_rig->setText(tr("The Plant panel's settings are refused: %1").arg(m_plant->problem()));
    return;
  }
  const PlantParams& p = scenario->plant;
  m_rig->setStyleSheet(QString());
  m_rig->setText(tr("Simulated rig as set in the Plant panel: preset %1, payload %2 Nm "
                    "(gravity %3 A, friction scale %4), gearbox ripple %5, friction drift %6, "
                    "encoder noise %7. The sweep starts at rest at θ = 0° and runs unpaced.")
                     .arg(QString::fromStdString(scenario->plantPreset))
                     .arg(scenario->payloadNm)
                     .arg(p.gravityA)
                     .arg(p.frictionScale)
                     .arg(onOff(p.vibration.enabled), onOff(p.frictionVariation.enabled),
                          onOff(scenario->encoder.noiseEnabled)));
  m_form->setSeed(scenario->seed);
  m_form->setVelocityLimit(p.velocityLimitDegS);
}

std::optional<IdentificationSetup> IdentifyDialog::currentSetup(QString* why) const {
  if (runOn() == RunOn::kSession) return sessionSetup(why);
  const auto scenario = m_plant->scenario(m_controller->spec().value_or(ControllerSpec{}));
  if (!scenario) {
    if (why) *why = tr("plant: ") + m_plant->problem();
    return std::nullopt;
  }
  const auto plan = m_form->plan(scenario->plant.velocityLimitDegS, why);
  if (!plan) return std::nullopt;
  IdentificationSetup s;
  s.plantPreset = scenario->plantPreset;
  s.payloadNm = scenario->payloadNm;
  s.seed = m_form->seed();
  s.plant = scenario->plant;
  s.encoder = scenario->encoder;
  s.plan = *plan;
  s.command = QStringLiteral("positioner-studio: Experiment > Identify friction");
  return s;
}

QString IdentifyDialog::run() {
  if (isRunning()) return report(tr("Run"), tr("a sweep is already running"));
  if (runOn() == RunOn::kSession) showSessionRig();  // the motor's state now
  QString why;
  const auto setup = currentSetup(&why);
  if (!setup) return report(tr("Run"), tr("not started: ") + why);
  if (runOn() == RunOn::kSession) {
    if (const QString refused = m_live->start(*setup); !refused.isEmpty())
      return report(tr("Run"), tr("not started: ") + refused);
  } else if (!m_job->start(*setup)) {
    return report(tr("Run"), tr("not started: the setup is refused"));
  }
  m_results->clear();
  m_hasOutcome = false;
  m_outcome = {};
  setRunning(true);
  showStatus(tr("Running %1 points…").arg(setup->plan.velocitiesDegS.size()), false);
  return {};
}

void IdentifyDialog::cancel() {
  m_job->cancel();
  m_live->cancel();
}

bool IdentifyDialog::isRunning() const { return m_job->isRunning() || m_live->isRunning(); }

void IdentifyDialog::onProgress(int point, int points, double fraction, int attempt) {
  m_progress->setValue(static_cast<int>(std::lround(fraction * 1000.0)));
  QString text = tr("%1 points done, fitting…").arg(points);
  if (point < points) {
    text = tr("point %1 of %2 · %p %").arg(point + 1).arg(points);
    if (attempt > 1)
      text += tr(" · measured again (attempt %1): the current saturated").arg(attempt);
  }
  m_progress->setFormat(text);
}

void IdentifyDialog::onFinished(const IdentifyOutcome& outcome) {
  setRunning(false);
  const std::size_t planned = outcome.setup.plan.velocitiesDegS.size();
  if (outcome.cancelled) {
    m_progress->setFormat(tr("cancelled"));
    showStatus(tr("Cancelled after %1 of %2 points: nothing was fitted.")
                   .arg(outcome.points.size())
                   .arg(planned),
               true);
    emit message(QStringLiteral("warning"), m_status->text());
    emit finished();
    return;
  }
  if (!outcome.endReason.isEmpty() && outcome.endReason != QLatin1String("completed")) {
    m_progress->setFormat(outcome.endReason);
    showStatus(tr("The sweep ended early after %1 of %2 points (%3): nothing was fitted.")
                   .arg(outcome.points.size())
                   .arg(planned)
                   .arg(outcome.endReason),
               true);
    emit message(QStringLiteral("warning"), tr("identify: ") + m_status->text());
    emit finished();
    return;
  }
  m_outcome = outcome;
  m_hasOutcome = true;
  m_progress->setValue(m_progress->maximum());
  m_progress->setFormat(tr("%1 points done").arg(planned));
  m_results->showOutcome(outcome);
  const FrictionFitResult& fit = outcome.analysis.fit;
  if (fit.ok) {
    showStatus(tr("Identified from %1 points.").arg(outcome.points.size()), false);
    const double fs = fit.parameters[kStaticRow].value;
    const auto scenario = m_plant->scenario(m_controller->spec().value_or(ControllerSpec{}));
    const double compensationA = scenario ? scenario->compensationA : kGravityCompensationA;
    const double cosTheta0 =
        std::cos((scenario ? scenario->theta0Deg : 0.0) * std::numbers::pi / 180.0);
    const double residualA = (fit.model.gravityA - compensationA) * cosTheta0;
    m_results->setNote(
        tr("\"Use F̂_s for reset PID\" takes the symmetric fit's F̂_s = %1 A: the reset PID assumes "
           "one static "
           "level for both directions, and (21) fitted with gravity removed gives that level, "
           "with its interval. It is the Stribeck limit at ω → 0, at or below the breakaway "
           "after a dwell, so the reset φ := F̂_s·sign(e) lifts the drive to breakaway without "
           "kicking past it. Residual gravity at θ₀ (i_grav %2 A, k̂_g %3 A): %4 A, so breakaway "
           "≈ %5 A forward, %6 A backward; type another F̂_s in the Controller panel to favour "
           "one direction.")
            .arg(fs, 0, 'f', 4)
            .arg(compensationA, 0, 'f', 4)
            .arg(fit.model.gravityA, 0, 'f', 4)
            .arg(residualA, 0, 'f', 4)
            .arg(fs + residualA, 0, 'f', 4)
            .arg(fs - residualA, 0, 'f', 4));
  } else {
    showStatus(tr("The fit refused the data: %1").arg(QString::fromStdString(fit.error)), true);
  }
  emit message(fit.ok ? QStringLiteral("info") : QStringLiteral("warning"),
               tr("identify: ") + m_status->text());
  updateButtons();
  emit finished();
}

void IdentifyDialog::setRunning(bool running) {
  m_run->setEnabled(!running);
  m_cancel->setEnabled(running);
  m_form->setEnabled(!running);
  m_runOn->setEnabled(!running);
  if (running) {
    m_progress->setValue(0);
    m_results->setNote({});
  }
  updateButtons();
}

void IdentifyDialog::updateButtons() {
  const bool result = m_hasOutcome && !isRunning();
  const bool fitted = result && m_outcome.analysis.fit.ok;
  m_exportCsv->setEnabled(result);
  m_exportJson->setEnabled(result);
  m_exportPlots->setEnabled(result);
  m_applyPlant->setEnabled(fitted);
  m_applyReset->setEnabled(fitted);
}

void IdentifyDialog::showStatus(const QString& text, bool error) {
  m_status->setStyleSheet(error ? QStringLiteral("color: #b71c1c;") : QString());
  m_status->setText(text);
}

QString IdentifyDialog::report(const QString& what, const QString& error) {
  if (error.isEmpty()) return {};
  showStatus(what + QStringLiteral(": ") + error, true);
  emit message(QStringLiteral("error"), tr("identify: ") + m_status->text());
  return error;
}

}  // namespace ps
