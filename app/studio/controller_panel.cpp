#include "studio/controller_panel.h"

#include <QButtonGroup>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QRadioButton>
#include <QVBoxLayout>
#include <cmath>

#include "studio/number_field.h"

namespace ps {

namespace {

// Marks the fields Assumption 1 refuses, with the core's own words.
void markAssumption1(NumberField* kp, NumberField* ki, NumberField* kd) {
  for (NumberField* f : {kp, ki, kd}) f->setExternalProblem({});
  const auto p = kp->value(), i = ki->value(), d = kd->value();
  if (!p || !i || !d) return;
  const QString why = QString::fromStdString(PidGains{*p, *i, *d}.validateAssumption1());
  if (why.isEmpty()) return;
  if (*p <= 0)
    kp->setExternalProblem(why);
  else if (*i <= 0)
    ki->setExternalProblem(why);
  else
    for (NumberField* f : {kp, ki, kd}) f->setExternalProblem(why);
}

PidGains gainsOf(const NumberField* kp, const NumberField* ki, const NumberField* kd) {
  return {kp->value().value_or(0.0), ki->value().value_or(0.0), kd->value().value_or(0.0)};
}

void showGains(NumberField* kp, NumberField* ki, NumberField* kd, const PidGains& g) {
  kp->setValue(g.kp);
  ki->setValue(g.ki);
  kd->setValue(g.kd);
}

}  // namespace

ControllerPanel::ControllerPanel(const PresetCatalog& catalog, QWidget* parent)
    : QWidget(parent), m_catalog(catalog) {
  auto* layout = new QVBoxLayout(this);
  m_kind = new QComboBox;
  m_kind->setObjectName(QStringLiteral("controllerKind"));
  m_kind->addItem(tr("Standard PID (6)"), int(ControllerKind::kPid));
  m_kind->addItem(tr("Cascade PID"), int(ControllerKind::kCascade));
  m_kind->addItem(tr("Reset PID (Table IV)"), int(ControllerKind::kReset));
  m_kind->addItem(tr("Switching PID, robust sets (20)"), int(ControllerKind::kSwitching));
  m_kind->addItem(tr("Switching PID, exact sets (11)"), int(ControllerKind::kSwitchingExact));
  m_kind->addItem(tr("Switching PID+ (ours, not the paper's)"),
                  int(ControllerKind::kSwitchingPlus));
  m_kind->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  auto* kindForm = new QFormLayout;
  kindForm->addRow(tr("Controller"), m_kind);
  layout->addLayout(kindForm);
  layout->addWidget(buildPidGroup());
  layout->addWidget(buildCascadeGroup());
  layout->addWidget(buildResetGroup());
  auto* defaults = new QPushButton(tr("Table III gains"));
  defaults->setObjectName(QStringLiteral("tableDefaults"));
  defaults->setToolTip(tr("Restore the gains of the paper's Table III"));
  layout->addWidget(defaults, 0, Qt::AlignLeft);
  layout->addWidget(buildApplyGroup());
  m_problem = new QLabel;
  m_problem->setObjectName(QStringLiteral("controllerProblem"));
  m_problem->setWordWrap(true);
  m_problem->setStyleSheet(QStringLiteral("color: #b71c1c;"));
  layout->addWidget(m_problem);
  m_apply = new QPushButton(tr("Apply controller"));
  m_apply->setObjectName(QStringLiteral("applyController"));
  layout->addWidget(m_apply);
  layout->addStretch();

  connect(m_kind, &QComboBox::currentIndexChanged, this, [this] { revalidate(); });
  connect(defaults, &QPushButton::clicked, this, [this] { restoreTableDefaults(); });
  connect(m_apply, &QPushButton::clicked, this, [this] {
    if (const auto s = spec()) emit applyRequested(*s, applyMode());
  });
  for (NumberField* f : findChildren<NumberField*>())
    connect(f, &NumberField::edited, this, [this] { revalidate(); });

  ControllerSpec initial;
  initial.gains = catalog.gains;
  initial.cascade = catalog.cascade;
  initial.kind = ControllerKind::kSwitching;
  initial.resetTuning = 1;
  if (const auto it = catalog.resetTunings.find(1); it != catalog.resetTunings.end())
    initial.reset = it->second;
  setSpec(initial);
  showTuning(m_tuning->currentData().toInt());
}

QWidget* ControllerPanel::buildPidGroup() {
  m_pidBox = new QGroupBox(tr("PID gains (Assumption 1: k_p > 0, k_i > 0, k_p·k_d > k_i)"));
  auto* form = new QFormLayout(m_pidBox);
  m_kp = new NumberField(QStringLiteral("k_p"), QStringLiteral("A/deg"));
  m_ki = new NumberField(QStringLiteral("k_i"), QStringLiteral("A/(deg·s)"));
  m_kd = new NumberField(QStringLiteral("k_d"), QStringLiteral("A/(deg/s)"));
  for (NumberField* f : {m_kp, m_ki, m_kd})
    form->addRow(f->name() + QStringLiteral(" [") + f->unit() + QStringLiteral("]"), f);
  return m_pidBox;
}

QWidget* ControllerPanel::buildCascadeGroup() {
  m_cascadeBox = new QGroupBox(tr("Cascade gains: position loop e_θ → ω_d, velocity loop e_ω → i"));
  auto* form = new QFormLayout(m_cascadeBox);
  m_posKp = new NumberField(QStringLiteral("position k_p"), QStringLiteral("1/s"));
  m_posKi = new NumberField(QStringLiteral("position k_i"), QStringLiteral("1/s²"));
  m_posKd = new NumberField(QStringLiteral("position k_d"), QString());
  m_velKp = new NumberField(QStringLiteral("velocity k_p"), QStringLiteral("A/(deg/s)"));
  m_velKi = new NumberField(QStringLiteral("velocity k_i"), QStringLiteral("A/deg"));
  m_velKd = new NumberField(QStringLiteral("velocity k_d"), QStringLiteral("A·s/(deg/s)"));
  m_velKp->setRange(0.0, 1e6, true);
  m_velKi->setRange(0.0, 1e6);
  m_velKd->setRange(0.0, 1e6);
  for (NumberField* f : {m_posKp, m_posKi, m_posKd, m_velKp, m_velKi, m_velKd})
    form->addRow(
        f->unit().isEmpty() ? f->name() : f->name() + QStringLiteral(" [") + f->unit() + ']', f);
  return m_cascadeBox;
}

QWidget* ControllerPanel::buildResetGroup() {
  m_resetBox = new QGroupBox(tr("Reset PID state machine"));
  auto* form = new QFormLayout(m_resetBox);
  m_tuning = new QComboBox;
  m_tuning->setObjectName(QStringLiteral("resetTuning"));
  for (const auto& [tuning, params] : m_catalog.resetTunings)
    m_tuning->addItem(tr("Tuning %1 (F̂_s %2 A, δ %3 s)")
                          .arg(tuning)
                          .arg(params.staticFrictionEstimateA)
                          .arg(params.dwellTimeS),
                      tuning);
  m_tuning->addItem(tr("Custom"), 0);
  m_tuning->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  m_staticEstimate = new NumberField(QStringLiteral("F̂_s"), QStringLiteral("A"));
  m_staticEstimate->setRange(0.0, kCurrentLimitA);
  m_dwell = new NumberField(QStringLiteral("δ"), QStringLiteral("s"));
  m_dwell->setRange(kSampleTimeS, 3600.0);
  form->addRow(tr("Tuning"), m_tuning);
  form->addRow(tr("F̂_s static friction estimate [A]"), m_staticEstimate);
  form->addRow(tr("δ dwell time [s]"), m_dwell);
  connect(m_tuning, &QComboBox::currentIndexChanged, this,
          [this] { showTuning(m_tuning->currentData().toInt()); });
  return m_resetBox;
}

QWidget* ControllerPanel::buildApplyGroup() {
  auto* box = new QGroupBox(tr("New gains take effect"));
  auto* column = new QVBoxLayout(box);
  m_applyMode = new QButtonGroup(this);
  auto* now = new QRadioButton(tr("Bumpless, now: φ is re-initialised so u does not step"));
  auto* next = new QRadioButton(tr("At the next move: the running move keeps its gains"));
  now->setObjectName(QStringLiteral("applyBumpless"));
  next->setObjectName(QStringLiteral("applyNextMove"));
  m_applyMode->addButton(now, int(GainsApply::kBumpless));
  m_applyMode->addButton(next, int(GainsApply::kNextMove));
  now->setChecked(true);
  column->addWidget(now);
  column->addWidget(next);
  return box;
}

ControllerKind ControllerPanel::kind() const {
  return static_cast<ControllerKind>(m_kind->currentData().toInt());
}

void ControllerPanel::setSpec(const ControllerSpec& spec) {
  m_kind->setCurrentIndex(m_kind->findData(int(spec.kind)));
  showGains(m_kp, m_ki, m_kd, spec.gains);
  showGains(m_posKp, m_posKi, m_posKd, spec.cascade.position);
  showGains(m_velKp, m_velKi, m_velKd, spec.cascade.velocity);
  if (spec.kind == ControllerKind::kReset) {  // other kinds carry no tuning (0), as in the CLI
    const int index = m_tuning->findData(spec.resetTuning);
    m_tuning->setCurrentIndex(index >= 0 ? index : m_tuning->findData(0));
    m_staticEstimate->setValue(spec.reset.staticFrictionEstimateA);
    m_dwell->setValue(spec.reset.dwellTimeS);
  }
  revalidate();
}

void ControllerPanel::showTuning(int tuning) {
  const bool custom = tuning == 0;
  m_staticEstimate->setReadOnly(!custom);
  m_dwell->setReadOnly(!custom);
  if (const auto it = m_catalog.resetTunings.find(tuning); it != m_catalog.resetTunings.end()) {
    m_staticEstimate->setValue(it->second.staticFrictionEstimateA);
    m_dwell->setValue(it->second.dwellTimeS);
  }
  revalidate();
}

void ControllerPanel::restoreTableDefaults() {
  showGains(m_kp, m_ki, m_kd, m_catalog.gains);
  showGains(m_posKp, m_posKi, m_posKd, m_catalog.cascade.position);
  showGains(m_velKp, m_velKi, m_velKd, m_catalog.cascade.velocity);
}

std::optional<ControllerSpec> ControllerPanel::spec() const {
  if (!problem().isEmpty()) return std::nullopt;
  ControllerSpec s;
  s.kind = kind();
  s.gains = gainsOf(m_kp, m_ki, m_kd);
  s.cascade = m_catalog.cascade;
  s.cascade.position = gainsOf(m_posKp, m_posKi, m_posKd);
  s.cascade.velocity = gainsOf(m_velKp, m_velKi, m_velKd);
  if (s.kind == ControllerKind::kReset) {
    s.resetTuning = m_tuning->currentData().toInt();
    s.reset.staticFrictionEstimateA = m_staticEstimate->value().value_or(0.0);
    s.reset.dwellTimeS = m_dwell->value().value_or(0.0);
  } else {
    s.resetTuning = 0;  // what makeScenario gives a controller without tunings
  }
  if (!s.validate().empty()) return std::nullopt;  // the fields' checks should have caught it
  return s;
}

QString ControllerPanel::problem() const {
  QList<NumberField*> fields;
  if (kind() == ControllerKind::kCascade)
    fields = {m_posKp, m_posKi, m_posKd, m_velKp, m_velKi, m_velKd};
  else
    fields = {m_kp, m_ki, m_kd};
  if (kind() == ControllerKind::kReset) fields << m_staticEstimate << m_dwell;
  for (const NumberField* f : fields)
    if (const QString why = f->problem(); !why.isEmpty()) return why;
  return {};
}

GainsApply ControllerPanel::applyMode() const {
  return static_cast<GainsApply>(m_applyMode->checkedId());
}

void ControllerPanel::setApplyMode(GainsApply mode) {
  m_applyMode->button(int(mode))->setChecked(true);
}

bool ControllerPanel::setResetStaticEstimate(double staticA) {
  if (!std::isfinite(staticA) || staticA < 0 || staticA > kCurrentLimitA) return false;
  const double dwellS = m_dwell->value().value_or(resetTuning(1).dwellTimeS);
  m_tuning->setCurrentIndex(m_tuning->findData(0));  // custom: the fields become editable
  m_staticEstimate->setValue(staticA);
  m_dwell->setValue(dwellS);
  revalidate();
  return true;
}

ResetParams ControllerPanel::resetFields() const {
  return {m_staticEstimate->value().value_or(0.0), m_dwell->value().value_or(0.0)};
}

void ControllerPanel::revalidate() {
  const ControllerKind k = kind();
  m_pidBox->setVisible(k != ControllerKind::kCascade);
  m_cascadeBox->setVisible(k == ControllerKind::kCascade);
  m_resetBox->setVisible(k == ControllerKind::kReset);
  markAssumption1(m_kp, m_ki, m_kd);
  markAssumption1(m_posKp, m_posKi, m_posKd);
  const QString why = problem();
  m_problem->setText(why.isEmpty() ? QString() : tr("Refused: ") + why);
  m_apply->setEnabled(why.isEmpty());
  emit changed();
}

}  // namespace ps
