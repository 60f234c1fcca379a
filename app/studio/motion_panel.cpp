#include "studio/motion_panel.h"

#include <QApplication>
#include <QComboBox>
#include <QEvent>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "experiment/metrics.h"
#include "studio/number_field.h"

namespace ps {

namespace {
constexpr double kJogSpeedsDegS[] = {0.001, 0.005, 0.01, 0.05, 0.1, 0.5, 1.0};
constexpr double kDefaultJogSpeedDegS = 0.01;
}  // namespace

MotionPanel::MotionPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildStateRow());
  layout->addWidget(buildMoveGroup());
  layout->addWidget(buildJogGroup());
  layout->addWidget(buildLimitsGroup());
  m_message = new QLabel;
  m_message->setObjectName(QStringLiteral("motionProblem"));
  m_message->setWordWrap(true);
  m_message->setStyleSheet(QStringLiteral("color: #b71c1c;"));
  layout->addWidget(m_message);
  layout->addStretch();
  setLimits(m_limits, SessionSettings{}.runDurationS);
}

QWidget* MotionPanel::buildStateRow() {
  auto* box = new QWidget;
  auto* v = new QVBoxLayout(box);
  v->setContentsMargins(0, 0, 0, 0);
  auto* row = new QWidget;
  auto* h = new QHBoxLayout(row);
  h->setContentsMargins(0, 0, 0, 0);
  auto* enable = new QPushButton(tr("Enable"));
  auto* disable = new QPushButton(tr("Disable"));
  auto* hold = new QPushButton(tr("Stop (hold)"));
  enable->setObjectName(QStringLiteral("enable"));
  disable->setObjectName(QStringLiteral("disable"));
  hold->setObjectName(QStringLiteral("hold"));
  hold->setToolTip(tr("Hold the position the shaft has now; the motor stays on"));
  // On its own wrapping line: "motor: disabled · e-stop latched" beside the buttons widened the
  // dock past its width (a horizontal scroll bar after every e-stop).
  m_state = new QLabel(tr("motor: —"));
  m_state->setObjectName(QStringLiteral("motorState"));
  m_state->setWordWrap(true);
  m_state->setToolTip(
      tr("Where the shaft stands: the mean of the last 50 readings (0.5 s), rounded to a count; "
         "one reading can be a count off with the encoder's flicker. In counts from θ_d."));
  for (QPushButton* b : {enable, disable, hold}) h->addWidget(b);
  v->addWidget(row);
  v->addWidget(m_state);
  connect(enable, &QPushButton::clicked, this, &MotionPanel::enableRequested);
  connect(disable, &QPushButton::clicked, this, &MotionPanel::disableRequested);
  connect(hold, &QPushButton::clicked, this, &MotionPanel::holdRequested);
  return box;
}

QWidget* MotionPanel::buildMoveGroup() {
  auto* box = new QGroupBox(tr("Setpoint moves (each move is a recorded run)"));
  auto* grid = new QGridLayout(box);
  m_unit = new QComboBox;
  m_unit->setObjectName(QStringLiteral("moveUnit"));
  m_unit->addItem(tr("deg"));
  m_unit->addItem(tr("counts (Δθ = 360°/2²⁰)"));
  m_absolute = new NumberField(QStringLiteral("absolute setpoint"), QStringLiteral("deg"));
  m_relative = new NumberField(QStringLiteral("relative move"), QStringLiteral("deg"));
  m_absolute->setValue(0.0);
  m_relative->setValue(0.01);
  auto* moveTo = new QPushButton(tr("Move to"));
  auto* moveBy = new QPushButton(tr("Move by"));
  moveTo->setObjectName(QStringLiteral("moveTo"));
  moveBy->setObjectName(QStringLiteral("moveBy"));
  grid->addWidget(new QLabel(tr("Unit")), 0, 0);
  grid->addWidget(m_unit, 0, 1, 1, 2);
  grid->addWidget(new QLabel(tr("θ_d")), 1, 0);
  grid->addWidget(m_absolute, 1, 1);
  grid->addWidget(moveTo, 1, 2);
  grid->addWidget(new QLabel(tr("Δθ_d")), 2, 0);
  grid->addWidget(m_relative, 2, 1);
  grid->addWidget(moveBy, 2, 2);
  connect(moveTo, &QPushButton::clicked, this, [this] { requestMove(true); });
  connect(moveBy, &QPushButton::clicked, this, [this] { requestMove(false); });
  connect(m_absolute, &QLineEdit::returnPressed, this, [this] { requestMove(true); });
  connect(m_relative, &QLineEdit::returnPressed, this, [this] { requestMove(false); });
  connect(m_unit, &QComboBox::currentIndexChanged, this, [this] {
    setLimits(m_limits, m_record->value().value_or(SessionSettings{}.runDurationS));
  });
  return box;
}

QWidget* MotionPanel::buildJogGroup() {
  auto* box = new QGroupBox(tr("Jog (hold the button, or hold F7 / F8)"));
  auto* grid = new QGridLayout(box);
  m_jogSpeed = new QComboBox;
  m_jogSpeed->setObjectName(QStringLiteral("jogSpeed"));
  for (double v : kJogSpeedsDegS)
    m_jogSpeed->addItem(QString::number(v) + QStringLiteral(" deg/s"), v);
  m_jogSpeed->setCurrentIndex(m_jogSpeed->findData(kDefaultJogSpeedDegS));
  m_jogMinus = new QPushButton(tr("◀ Jog − (F7)"));
  m_jogPlus = new QPushButton(tr("Jog + (F8) ▶"));
  m_jogMinus->setObjectName(QStringLiteral("jogMinus"));
  m_jogPlus->setObjectName(QStringLiteral("jogPlus"));
  m_stepCounts = new QSpinBox;
  m_stepCounts->setObjectName(QStringLiteral("stepCounts"));
  m_stepCounts->setRange(1, 1 << 20);
  m_stepCounts->setValue(10);
  m_stepCounts->setSuffix(tr(" counts"));
  auto* stepMinus = new QPushButton(tr("− step (Shift+F7)"));
  auto* stepPlus = new QPushButton(tr("+ step (Shift+F8)"));
  stepMinus->setObjectName(QStringLiteral("stepMinus"));
  stepPlus->setObjectName(QStringLiteral("stepPlus"));
  grid->addWidget(new QLabel(tr("Speed")), 0, 0);
  grid->addWidget(m_jogSpeed, 0, 1, 1, 2);
  grid->addWidget(m_jogMinus, 1, 1);
  grid->addWidget(m_jogPlus, 1, 2);
  grid->addWidget(new QLabel(tr("Step")), 2, 0);
  grid->addWidget(m_stepCounts, 2, 1, 1, 2);
  grid->addWidget(stepMinus, 3, 1);
  grid->addWidget(stepPlus, 3, 2);
  connect(m_jogMinus, &QPushButton::pressed, this, [this] { startJog(-1); });
  connect(m_jogPlus, &QPushButton::pressed, this, [this] { startJog(+1); });
  connect(m_jogMinus, &QPushButton::released, this, [this] { endJog(); });
  connect(m_jogPlus, &QPushButton::released, this, [this] { endJog(); });
  connect(stepMinus, &QPushButton::clicked, this,
          [this] { emit stepJogRequested(-m_stepCounts->value()); });
  connect(stepPlus, &QPushButton::clicked, this,
          [this] { emit stepJogRequested(m_stepCounts->value()); });
  return box;
}

QWidget* MotionPanel::buildLimitsGroup() {
  auto* box = new QGroupBox(tr("Soft position limits and recording"));
  auto* form = new QFormLayout(box);
  m_minLimit = new NumberField(QStringLiteral("lower limit"), QStringLiteral("deg"));
  m_maxLimit = new NumberField(QStringLiteral("upper limit"), QStringLiteral("deg"));
  m_record = new NumberField(QStringLiteral("record each move"), QStringLiteral("s"));
  for (NumberField* f : {m_minLimit, m_maxLimit}) f->setRange(-90.0, 90.0);
  m_record->setRange(kSampleTimeS, kMaxRunDurationS);
  auto* apply = new QPushButton(tr("Apply limits and recording"));
  apply->setObjectName(QStringLiteral("applyLimits"));
  form->addRow(tr("lower limit [deg]"), m_minLimit);
  form->addRow(tr("upper limit [deg]"), m_maxLimit);
  form->addRow(tr("record each move [s]"), m_record);
  form->addRow(apply);
  connect(apply, &QPushButton::clicked, this, [this] { requestLimits(); });
  return box;
}

void MotionPanel::setLimits(const SoftLimits& limits, double runDurationS) {
  m_limits = limits;
  m_minLimit->setValue(limits.minDeg);
  m_maxLimit->setValue(limits.maxDeg);
  m_record->setValue(runDurationS);
  const bool counts = m_unit->currentIndex() == 1;
  const QString unit = counts ? QStringLiteral("counts") : QStringLiteral("deg");
  const double scale = counts ? countsFromDeg(1.0) : 1.0;
  m_absolute->setRange(limits.minDeg * scale, limits.maxDeg * scale);
  m_relative->setRange(-(limits.maxDeg - limits.minDeg) * scale,
                       (limits.maxDeg - limits.minDeg) * scale);
  for (NumberField* f : {m_absolute, m_relative}) f->setPlaceholderText(unit);
}

void MotionPanel::showStatus(const LoopStatus& status) {
  QString text = tr("motor: ") + QString::fromStdString(rigStateName(status.rigState));
  if (status.emergencyStopLatched) text += tr(" · e-stop latched");
  if (status.shaftDeg)
    text += tr(" · shaft %1 counts from θ_d")
                .arg(countOf(status.setpointDeg) - countOf(*status.shaftDeg));
  m_state->setText(text);
}

double MotionPanel::jogSpeedDegS() const { return m_jogSpeed->currentData().toDouble(); }

QPushButton* MotionPanel::jogButton(int direction) const {
  return direction < 0 ? m_jogMinus : m_jogPlus;
}

double MotionPanel::toDeg(double value) const {
  return m_unit->currentIndex() == 1 ? degFromCounts(value) : value;
}

void MotionPanel::requestMove(bool absolute) {
  NumberField* field = absolute ? m_absolute : m_relative;
  if (const QString why = field->problem(); !why.isEmpty()) {
    m_message->setText(tr("Refused: ") + why);
    emit problem(why);
    return;
  }
  m_message->clear();
  const double deg = toDeg(*field->value());
  if (absolute)
    emit moveToRequested(deg);
  else
    emit moveByRequested(deg);
}

void MotionPanel::requestLimits() {
  const auto lo = m_minLimit->value(), hi = m_maxLimit->value();
  QString why = m_minLimit->problem();
  if (why.isEmpty()) why = m_maxLimit->problem();
  if (why.isEmpty()) why = m_record->problem();
  if (why.isEmpty() && *lo >= *hi) why = tr("the lower limit must be below the upper limit");
  if (!why.isEmpty()) {
    m_message->setText(tr("Refused: ") + why);
    emit problem(why);
    return;
  }
  m_message->clear();
  emit limitsRequested(SoftLimits{*lo, *hi}, *m_record->value());
}

void MotionPanel::startJog(int direction) { emit jogRequested(direction * jogSpeedDegS()); }

void MotionPanel::endJog() { emit jogRequested(0.0); }

void MotionPanel::installJogKeys(QWidget* scope) {
  m_keyScope = scope;
  qApp->installEventFilter(this);
}

bool MotionPanel::inKeyScope(const QWidget* target) const {
  for (const QWidget* top = target ? target->window() : nullptr; top;
       top = top->parentWidget() ? top->parentWidget()->window() : nullptr)
    if (top == m_keyScope) return true;
  return false;
}

bool MotionPanel::eventFilter(QObject* watched, QEvent* event) {
  const QEvent::Type type = event->type();
  if (type == QEvent::ApplicationDeactivate && m_keyJog != 0) {
    m_keyJog = 0;  // the release would never arrive
    endJog();
  }
  if (type != QEvent::KeyPress && type != QEvent::KeyRelease)
    return QWidget::eventFilter(watched, event);
  auto* key = static_cast<QKeyEvent*>(event);
  const int direction = key->key() == Qt::Key_F7 ? -1 : key->key() == Qt::Key_F8 ? 1 : 0;
  // Only the events aimed at a widget of this window, with no dialog open over it.
  if (direction == 0 || QApplication::activeModalWidget() ||
      !inKeyScope(qobject_cast<QWidget*>(watched)))
    return QWidget::eventFilter(watched, event);
  if (key->isAutoRepeat()) return true;
  if (key->modifiers() & Qt::ShiftModifier) {
    if (type == QEvent::KeyPress) emit stepJogRequested(direction * m_stepCounts->value());
    return true;
  }
  if (type == QEvent::KeyPress && m_keyJog == 0) {
    m_keyJog = direction;
    startJog(direction);
  } else if (type == QEvent::KeyRelease && m_keyJog == direction) {
    m_keyJog = 0;
    endJog();
  }
  return true;
}

}  // namespace ps
