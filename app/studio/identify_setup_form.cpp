#include "studio/identify_setup_form.h"

#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>
#include <limits>

#include "devices/formats/csv_log.h"
#include "studio/number_field.h"

namespace ps {

QString parseVelocityList(const QString& text, std::vector<double>* out) {
  if (text.trimmed().isEmpty())
    return QObject::tr("enter the velocities in deg/s, e.g. 0.05, -0.05");
  std::vector<double> values;
  const QStringList items = text.split(QLatin1Char(','));
  for (qsizetype i = 0; i < items.size(); ++i) {
    const QString item = items[i].trimmed();
    if (item.isEmpty())
      return QObject::tr("velocity list: entry %1 is empty (two commas in a row?)").arg(i + 1);
    bool ok = false;
    const double v = QLocale::c().toDouble(item, &ok);
    if (!ok) return QObject::tr("velocity list: '%1' is not a number").arg(item);
    if (!std::isfinite(v)) return QObject::tr("velocity list: '%1' is not finite").arg(item);
    values.push_back(v);
  }
  *out = std::move(values);
  return {};
}

QString velocityListText(const std::vector<double>& velocitiesDegS) {
  QStringList items;
  for (double v : velocitiesDegS) items << csvNumber(v);
  return items.join(QStringLiteral(", "));
}

IdentifySetupForm::IdentifySetupForm(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* sweep = new QGroupBox(tr("Velocity sweep (Section IV-A), gravity compensation off"));
  auto* form = new QFormLayout(sweep);
  m_velocities = new QLineEdit;
  m_velocities->setObjectName(QStringLiteral("identifyVelocities"));
  m_velocities->setToolTip(
      tr("ω_d in deg/s, both signs, comma-separated, run in this order; pairs (+ω, −ω) bring "
         "the shaft back"));
  auto* defaults = new QPushButton(tr("Default list"));
  defaults->setObjectName(QStringLiteral("identifyDefaultList"));
  m_settle = new NumberField(QStringLiteral("settle time"), QStringLiteral("s"));
  m_window = new NumberField(QStringLiteral("window"), QStringLiteral("s"));
  m_travel = new NumberField(QStringLiteral("window travel"), QStringLiteral("deg"));
  m_settle->setRange(0.5, 3600.0);
  m_window->setRange(1.0, 3600.0);
  m_travel->setRange(0.0, 360.0);
  m_travel->setToolTip(
      tr("Each window is lengthened to a whole multiple of this travel (2.25° = two cycles of "
         "the harmonic drive's ripple) so angle-periodic disturbance averages out; 0: fixed"));
  form->addRow(tr("ω_d list [deg/s]"), m_velocities);
  form->addRow(QString(), defaults);
  form->addRow(tr("Settle per point [s]"), m_settle);
  form->addRow(tr("Window per point, at least [s]"), m_window);
  form->addRow(tr("Window travel multiple [deg]"), m_travel);
  m_repeats = new QSpinBox;
  m_repeats->setObjectName(QStringLiteral("identifySaturationRepeats"));
  m_repeats->setRange(0, 5);
  m_repeats->setToolTip(
      tr("A point whose window saturates (the current at its limit 0.1 s in a row, or 10+ "
         "periods over 1 % of it) is measured again (settle and "
         "window), at most this often, while the path stays within ±%1°; a friction beyond "
         "the limit still ends as a saturated point")
          .arg(SweepPlan{}.maxExcursionDeg));
  form->addRow(tr("Repeats of a saturated point"), m_repeats);
  layout->addWidget(sweep);

  auto* pid = new QGroupBox(tr("Velocity PID u = k_p·e_ω + k_i·∫e_ω + k_d·ė_ω"));
  auto* pidForm = new QFormLayout(pid);
  m_kp = new NumberField(QStringLiteral("velocity k_p"), QStringLiteral("A/(deg/s)"));
  m_ki = new NumberField(QStringLiteral("velocity k_i"), QStringLiteral("A/deg"));
  m_kd = new NumberField(QStringLiteral("velocity k_d"), QStringLiteral("A/(deg/s²)"));
  m_kp->setRange(0.0, 1e4, true);
  m_ki->setRange(0.0, 1e4);
  m_kd->setRange(0.0, 1e4);
  for (NumberField* f : {m_kp, m_ki, m_kd})
    pidForm->addRow(f->name() + QStringLiteral(" [") + f->unit() + QLatin1Char(']'), f);
  m_seed = new QSpinBox;
  m_seed->setObjectName(QStringLiteral("identifySeed"));
  m_seed->setRange(0, std::numeric_limits<int>::max());
  pidForm->addRow(tr("Seed (noise of plant and encoder)"), m_seed);
  layout->addWidget(pid);

  m_verdict = new QLabel;
  m_verdict->setObjectName(QStringLiteral("identifyPlanVerdict"));
  m_verdict->setWordWrap(true);
  layout->addWidget(m_verdict);

  connect(m_velocities, &QLineEdit::textChanged, this, [this] { revalidate(); });
  for (NumberField* f : findChildren<NumberField*>())
    connect(f, &NumberField::edited, this, [this] { revalidate(); });
  connect(m_seed, &QSpinBox::valueChanged, this, [this] { emit changed(); });
  connect(m_repeats, &QSpinBox::valueChanged, this, [this] { revalidate(); });
  connect(defaults, &QPushButton::clicked, this,
          [this] { m_velocities->setText(velocityListText(defaultSweepVelocitiesDegS())); });
  setPlan(SweepPlan{});
}

void IdentifySetupForm::setPlan(const SweepPlan& plan) {
  m_velocities->setText(velocityListText(plan.velocitiesDegS));
  m_settle->setValue(plan.settleS);
  m_window->setValue(plan.windowMinS);
  m_travel->setValue(plan.windowTravelDeg);
  m_repeats->setValue(plan.saturationRepeats);
  m_kp->setValue(plan.gains.kp);
  m_ki->setValue(plan.gains.ki);
  m_kd->setValue(plan.gains.kd);
  revalidate();
}

std::optional<SweepPlan> IdentifySetupForm::plan(double velocityLimitDegS, QString* why) const {
  SweepPlan p;
  if (QString problem = parseVelocityList(m_velocities->text(), &p.velocitiesDegS);
      !problem.isEmpty()) {
    if (why) *why = problem;
    return std::nullopt;
  }
  for (const NumberField* f : {m_settle, m_window, m_travel, m_kp, m_ki, m_kd})
    if (const QString problem = f->problem(); !problem.isEmpty()) {
      if (why) *why = problem;
      return std::nullopt;
    }
  p.settleS = *m_settle->value();
  p.windowMinS = *m_window->value();
  p.windowTravelDeg = *m_travel->value();
  p.saturationRepeats = m_repeats->value();
  p.windowMaxS = std::max(p.windowMaxS, p.windowMinS);
  p.gains = {*m_kp->value(), *m_ki->value(), *m_kd->value()};
  p.velocityLimitDegS = velocityLimitDegS;
  if (const std::string problem = p.validate(); !problem.empty()) {
    if (why) *why = QString::fromStdString(problem);
    return std::nullopt;
  }
  return p;
}

void IdentifySetupForm::setSeed(std::uint64_t seed) {
  m_seed->setValue(static_cast<int>(std::min<std::uint64_t>(seed, m_seed->maximum())));
}

std::uint64_t IdentifySetupForm::seed() const {
  return static_cast<std::uint64_t>(m_seed->value());
}

void IdentifySetupForm::setVelocityLimit(double velocityLimitDegS) {
  m_velocityLimitDegS = velocityLimitDegS;
  revalidate();
}

void IdentifySetupForm::revalidate() {
  QString why;
  if (const auto p = plan(m_velocityLimitDegS, &why)) {
    m_verdict->setStyleSheet(QString());
    // The planned time: taken in real time on a rig, computed in about a second in simulation.
    m_verdict->setText(tr("%1 points, %2 s of plan (%3 min in real time, repeats aside)")
                           .arg(p->velocitiesDegS.size())
                           .arg(p->totalDurationS(), 0, 'f', 0)
                           .arg(p->totalDurationS() / 60.0, 0, 'f', 1));
  } else {
    m_verdict->setStyleSheet(QStringLiteral("color: #b71c1c;"));
    m_verdict->setText(tr("Refused: ") + why);
  }
  emit changed();
}

void IdentifySetupForm::setSeedApplies(bool applies, const QString& why) {
  m_seed->setEnabled(applies);
  m_seed->setToolTip(applies ? QString() : why);
}

}  // namespace ps
