#include "cli/cli_values.h"

#include <QLocale>
#include <cmath>

#include "units.h"

namespace ps::cli {

namespace {
QString got(const QString& text) { return QStringLiteral(" (got ") + text + QLatin1Char(')'); }
QString dashed(const QString& option) { return QStringLiteral("--") + option; }
}  // namespace

QString parseFiniteNumber(const QString& option, const QString& text, double* out) {
  bool ok = false;
  const double value = QLocale::c().toDouble(text, &ok);
  if (!ok || !std::isfinite(value))
    return dashed(option) + QStringLiteral(" must be a finite number") + got(text);
  *out = value;
  return {};
}

QString parsePositiveNumber(const QString& option, const QString& text, const QString& unit,
                            double* out) {
  if (QString why = parseFiniteNumber(option, text, out); !why.isEmpty()) return why;
  if (*out <= 0) return dashed(option) + QStringLiteral(" must be > 0 ") + unit + got(text);
  return {};
}

QString parseDuration(const QString& option, const QString& text, double* out) {
  if (QString why = parsePositiveNumber(option, text, QStringLiteral("s"), out); !why.isEmpty())
    return why;
  if (*out < kSampleTimeS * (1.0 - 1e-9))
    return dashed(option) + QStringLiteral(" must be at least one sampling period (0.01 s)") +
           got(text);
  return {};
}

QString parseSeed(const QString& option, const QString& text, std::uint64_t* out) {
  const QString trimmed = text.trimmed();
  bool ok = !trimmed.startsWith(QLatin1Char('-')) && !trimmed.startsWith(QLatin1Char('+'));
  const qulonglong value = ok ? trimmed.toULongLong(&ok, 10) : 0;
  if (!ok || value > kMaxSeed)
    return dashed(option) + QStringLiteral(" must be an integer 0..") + QString::number(kMaxSeed) +
           got(text);
  *out = value;
  return {};
}

QString parseTuning(const QString& option, const QString& text, int* out) {
  bool ok = false;
  const int value = text.trimmed().toInt(&ok, 10);
  if (!ok || value < 1 || value > 4)
    return dashed(option) + QStringLiteral(" must be 1..4") + got(text);
  *out = value;
  return {};
}

}  // namespace ps::cli
