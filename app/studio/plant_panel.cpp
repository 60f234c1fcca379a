#include "studio/plant_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "studio/number_field.h"

namespace ps {

namespace {
constexpr double kCustomPayload = -1.0;  // the payload combo's data for "custom"

QString labelOf(const NumberField* f) {
  return f->unit().isEmpty() ? f->name() : f->name() + QStringLiteral(" [") + f->unit() + ']';
}

// An entry for a parameter of experiment/param_schema.h: its label, unit and range.
template <class S>
NumberField* fieldFor(const ParamField<S>& p) {
  auto* f = new NumberField(QString::fromUtf8(p.label), QString::fromUtf8(p.unit));
  f->setRange(p.range.min, p.range.max, p.range.minExclusive);
  return f;
}

double FrictionParams::*frictionMember(std::size_t i) {
  return std::get<double FrictionParams::*>(kFrictionFields[i].member);
}
}  // namespace

PlantPanel::PlantPanel(const PresetCatalog& catalog, QWidget* parent)
    : QWidget(parent), m_catalog(catalog) {
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildPlantGroup());
  layout->addWidget(buildLoadGroup());
  m_problem = new QLabel;
  m_problem->setObjectName(QStringLiteral("plantProblem"));
  m_problem->setWordWrap(true);
  m_problem->setStyleSheet(QStringLiteral("color: #b71c1c;"));
  layout->addWidget(m_problem);
  m_apply = new QPushButton(tr("Apply: restart the simulated rig at θ₀"));
  m_apply->setObjectName(QStringLiteral("applyPlant"));
  m_apply->setToolTip(
      tr("Stops the motor, rebuilds the simulated rig with these settings and "
         "places the shaft at the initial angle"));
  layout->addWidget(m_apply);
  layout->addStretch();

  for (NumberField* f : findChildren<NumberField*>())
    connect(f, &NumberField::edited, this, [this] { revalidate(); });
  for (QCheckBox* c : findChildren<QCheckBox*>())
    connect(c, &QCheckBox::toggled, this, [this] { revalidate(); });
  connect(m_seed, &QSpinBox::valueChanged, this, [this] { revalidate(); });
  connect(m_payload, &QComboBox::currentIndexChanged, this, [this] {
    m_customPayload->setEnabled(m_payload->currentData().toDouble() == kCustomPayload);
    revalidate();
  });
  connect(m_preset, &QComboBox::currentIndexChanged, this,
          [this] { showPreset(m_preset->currentText()); });
  connect(m_apply, &QPushButton::clicked, this, &PlantPanel::applyRequested);

  const PaperSetup defaults;
  m_compensation->setValue(kGravityCompensationA);
  m_theta0->setValue(defaults.theta0Deg);
  m_seed->setValue(static_cast<int>(defaults.seed));
  m_customPayload->setValue(kNominalPayloadNm);
  m_payload->setCurrentIndex(m_payload->findData(kNominalPayloadNm));
  m_preset->setCurrentIndex(
      std::max(0, m_preset->findText(QString::fromStdString(defaults.plantPreset))));
  showPreset(m_preset->currentText());
}

QWidget* PlantPanel::buildPlantGroup() {
  auto* box = new QGroupBox(tr("Plant (simulated rig)"));
  auto* form = new QFormLayout(box);
  m_preset = new QComboBox;
  m_preset->setObjectName(QStringLiteral("plantPreset"));
  m_preset->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  for (const auto& [name, preset] : m_catalog.plants)
    m_preset->addItem(QString::fromStdString(name));
  m_presetText = new QLabel;
  m_presetText->setWordWrap(true);
  m_presetText->setStyleSheet(QStringLiteral("color: palette(mid);"));
  form->addRow(tr("Preset"), m_preset);
  form->addRow(m_presetText);
  m_inertia = fieldFor(kPlantFields[0]);
  form->addRow(labelOf(m_inertia), m_inertia);
  for (std::size_t i = 0; i < kFrictionFields.size(); ++i) {
    m_friction[i] = fieldFor(kFrictionFields[i]);
    // Static friction rising with the time spent stuck (docs/plant-model.md): F_∞ = F_s turns
    // the effect off in that direction.
    if (QString::fromLatin1(kFrictionFields[i].key).startsWith(QLatin1String("dwell_static")))
      m_friction[i]->setToolTip(
          tr("Breakaway after a long stick: F(t) = F_s + (F_∞ − F_s)·t/(t + γ). "
             "Equal to F_s: no dwell effect."));
    form->addRow(labelOf(m_friction[i]), m_friction[i]);
  }
  m_vibration = new QCheckBox(tr("gearbox ripple (Fig. 5)"));
  m_drift = new QCheckBox(tr("friction drift (Section V)"));
  m_drift->setObjectName(QStringLiteral("frictionDrift"));
  form->addRow(m_vibration);
  form->addRow(m_drift);
  return box;
}

QWidget* PlantPanel::buildLoadGroup() {
  auto* box = new QGroupBox(tr("Payload, compensation, start, noise"));
  auto* form = new QFormLayout(box);
  m_payload = new QComboBox;
  m_payload->setObjectName(QStringLiteral("payload"));
  for (std::size_t i = 0; i < m_catalog.payloads.size(); ++i) {
    const QString name = i < m_catalog.payloadNames.size()
                             ? QString::fromStdString(m_catalog.payloadNames[i])
                             : QString::number(m_catalog.payloads[i].payloadNm) + " Nm";
    m_payload->addItem(name, m_catalog.payloads[i].payloadNm);
  }
  m_payload->addItem(tr("Custom"), kCustomPayload);
  m_payload->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  m_payload->setMinimumContentsLength(14);
  m_customPayload = new NumberField(QStringLiteral("custom payload"), QStringLiteral("Nm"));
  m_customPayload->setRange(0.0, 10000.0, true);
  m_compensation = new NumberField(QStringLiteral("gravity compensation"), QStringLiteral("A"));
  m_compensation->setRange(0.0, kCurrentLimitA);

  m_theta0 = new NumberField(QStringLiteral("initial θ₀"), QStringLiteral("deg"));
  m_theta0->setRange(-90.0, 90.0);
  m_noise = new QCheckBox(tr("encoder noise (Table II)"));
  m_noise->setObjectName(QStringLiteral("encoderNoise"));
  m_seed = new QSpinBox;
  m_seed->setObjectName(QStringLiteral("seed"));
  m_seed->setRange(0, std::numeric_limits<int>::max());
  form->addRow(tr("Payload"), m_payload);
  form->addRow(labelOf(m_customPayload), m_customPayload);
  form->addRow(tr("i_grav amplitude [A]"), m_compensation);
  form->addRow(labelOf(m_theta0), m_theta0);
  form->addRow(m_noise);
  form->addRow(tr("Seed"), m_seed);
  return box;
}

void PlantPanel::showPreset(const QString& name) {
  const auto it = m_catalog.plants.find(name.toStdString());
  if (it == m_catalog.plants.end()) return;
  m_presetText->setText(QString::fromStdString(it->second.description));
  showPlant(it->second.plant);
  m_noise->setChecked(it->second.encoder.noiseEnabled);
  revalidate();
}

void PlantPanel::showPlant(const PlantParams& p) {
  m_inertia->setValue(p.inertiaAPerDegS2);
  for (std::size_t i = 0; i < m_friction.size(); ++i)
    m_friction[i]->setValue(p.friction.*frictionMember(i));
  m_vibration->setChecked(p.vibration.enabled);
  m_drift->setChecked(p.frictionVariation.enabled);
}

std::optional<double> PlantPanel::payloadNm() const {
  const double choice = m_payload->currentData().toDouble();
  if (choice != kCustomPayload) return choice;
  return m_customPayload->value();
}

QString PlantPanel::fieldProblem() const {
  QList<const NumberField*> fields = {m_inertia};
  for (const NumberField* f : m_friction) fields << f;
  fields << m_compensation << m_theta0;
  if (m_payload->currentData().toDouble() == kCustomPayload) fields << m_customPayload;
  for (const NumberField* f : fields)
    if (const QString why = f->problem(); !why.isEmpty()) return why;
  if (m_catalog.plants.find(m_preset->currentText().toStdString()) == m_catalog.plants.end())
    return tr("no plant preset selected");
  return {};
}

std::optional<Scenario> PlantPanel::scenario(const ControllerSpec& controller) const {
  if (!fieldProblem().isEmpty()) return std::nullopt;
  Scenario s = build(controller);
  if (!s.validate().empty()) return std::nullopt;
  return s;
}

Scenario PlantPanel::build(const ControllerSpec& controller) const {
  const std::string preset = m_preset->currentText().toStdString();
  Scenario s = makeScenario(m_catalog.paperSetup(preset), controller.kind, controller.resetTuning,
                            *payloadNm(), *m_theta0->value());
  s.controller = controller;
  s.plant.inertiaAPerDegS2 = *m_inertia->value();
  for (std::size_t i = 0; i < m_friction.size(); ++i)
    s.plant.friction.*frictionMember(i) = *m_friction[i]->value();
  s.plant.vibration.enabled = m_vibration->isChecked();
  s.plant.frictionVariation.enabled = m_drift->isChecked();
  s.encoder.noiseEnabled = m_noise->isChecked();
  s.compensationA = *m_compensation->value();
  s.setpointDeg = s.theta0Deg;  // the rig holds where it starts until the first move
  s.seed = static_cast<std::uint64_t>(m_seed->value());
  return s;
}

QString PlantPanel::problem() const {
  if (const QString why = fieldProblem(); !why.isEmpty()) return why;
  // The plant side only: checked with the catalog's (valid) Table III controller.
  ControllerSpec probe;
  probe.gains = m_catalog.gains;
  probe.cascade = m_catalog.cascade;
  return QString::fromStdString(build(probe).validate());
}

void PlantPanel::setScenario(const Scenario& s) {
  const int preset = m_preset->findText(QString::fromStdString(s.plantPreset));
  if (preset >= 0) m_preset->setCurrentIndex(preset);
  showPreset(m_preset->currentText());
  showPlant(s.plant);
  const int payload = m_payload->findData(s.payloadNm);
  m_payload->setCurrentIndex(payload >= 0 ? payload : m_payload->findData(kCustomPayload));
  m_customPayload->setValue(s.payloadNm);
  m_compensation->setValue(s.compensationA);
  m_theta0->setValue(s.theta0Deg);
  m_noise->setChecked(s.encoder.noiseEnabled);
  m_seed->setValue(
      static_cast<int>(std::min<std::uint64_t>(s.seed, std::numeric_limits<int>::max())));
  revalidate();
}

void PlantPanel::setNoiseEnabled(bool enabled) { m_noise->setChecked(enabled); }

void PlantPanel::revalidate() {
  const QString why = problem();
  m_problem->setText(why.isEmpty() ? QString() : tr("Refused: ") + why);
  m_apply->setEnabled(why.isEmpty());
  emit changed();
}

}  // namespace ps
