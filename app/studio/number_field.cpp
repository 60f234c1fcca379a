#include "studio/number_field.h"

#include <QLocale>
#include <QStyle>
#include <cmath>
#include <limits>

#include "devices/formats/csv_log.h"

namespace ps {

NumberField::NumberField(const QString& name, const QString& unit, QWidget* parent)
    : QLineEdit(parent),
      m_name(name),
      m_unit(unit),
      m_minimum(-std::numeric_limits<double>::max()),
      m_maximum(std::numeric_limits<double>::max()) {
  setObjectName(name);
  setAccessibleName(name);
  setAlignment(Qt::AlignRight);
  setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("-0.000000000")));
  setProperty("refused", false);
  setStyleSheet(QStringLiteral(
      "ps--NumberField[refused=\"true\"] { background: #fde2e2; border: 1px solid #c62828; }"));
  connect(this, &QLineEdit::textChanged, this, [this] {
    updateLook();
    emit edited();
  });
}

void NumberField::setRange(double minimum, double maximum, bool minimumExclusive) {
  m_minimum = minimum;
  m_maximum = maximum;
  m_minimumExclusive = minimumExclusive;
  updateLook();
}

void NumberField::setValue(double value) { setText(csvNumber(value)); }

std::optional<double> NumberField::value() const {
  if (!ownProblem().isEmpty()) return std::nullopt;
  return QLocale::c().toDouble(text().trimmed());
}

QString NumberField::ownProblem() const {
  const QString t = text().trimmed();
  if (t.isEmpty()) return m_name + QStringLiteral(": enter a number");
  bool ok = false;
  const double v = QLocale::c().toDouble(t, &ok);
  if (!ok) return m_name + QStringLiteral(": '") + t + QStringLiteral("' is not a number");
  if (!std::isfinite(v)) return m_name + QStringLiteral(": must be a finite number");
  const QString unit = m_unit.isEmpty() ? QString() : QLatin1Char(' ') + m_unit;
  if (m_minimumExclusive ? v <= m_minimum : v < m_minimum)
    return m_name +
           (m_minimumExclusive ? QStringLiteral(" must be > ") : QStringLiteral(" must be >= ")) +
           csvNumber(m_minimum) + unit;
  if (v > m_maximum) return m_name + QStringLiteral(" must be <= ") + csvNumber(m_maximum) + unit;
  return {};
}

QString NumberField::problem() const {
  const QString own = ownProblem();
  return own.isEmpty() ? m_externalProblem : own;
}

void NumberField::setExternalProblem(const QString& why) {
  if (why == m_externalProblem) return;
  m_externalProblem = why;
  updateLook();
}

void NumberField::updateLook() {
  const QString why = problem();
  setToolTip(why.isEmpty()
                 ? m_name + (m_unit.isEmpty() ? QString() : QStringLiteral(" (") + m_unit + ')')
                 : why);
  const bool refused = !why.isEmpty();
  if (property("refused").toBool() == refused) return;
  setProperty("refused", refused);
  style()->unpolish(this);  // the fixed sheet keys on the property: re-polish to follow it
  style()->polish(this);
  update();
}

}  // namespace ps
