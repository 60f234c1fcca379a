#include "cli/cli_reader.h"

#include "cli/cli_values.h"

namespace ps::cli {

void OptionReader::fail(const QString& why) {
  if (m_error.isEmpty()) m_error = why;
}

void OptionReader::number(const char* name, double* out) {
  if (ok() && has(name)) fail(parseFiniteNumber(QLatin1String(name), text(name), out));
}

void OptionReader::positive(const char* name, const char* unit, double* out) {
  if (ok() && has(name))
    fail(parsePositiveNumber(QLatin1String(name), text(name), QLatin1String(unit), out));
}

void OptionReader::duration(double* out) {
  if (ok() && has("duration"))
    fail(parseDuration(QStringLiteral("duration"), text("duration"), out));
}

void OptionReader::seed(std::uint64_t* out) {
  if (ok() && has("seed")) fail(parseSeed(QStringLiteral("seed"), text("seed"), out));
}

void OptionReader::integer(const char* name, int minimum, int* out) {
  if (!ok() || !has(name)) return;
  bool parsed = false;
  const int value = text(name).trimmed().toInt(&parsed, 10);
  if (parsed && value >= minimum) {
    *out = value;
    return;
  }
  const QString kind = minimum == 1   ? QStringLiteral("a positive integer")
                       : minimum == 0 ? QStringLiteral("a whole number >= 0")
                                      : QStringLiteral("a whole number >= %1").arg(minimum);
  fail(QStringLiteral("--") + QLatin1String(name) + QStringLiteral(" must be ") + kind +
       QStringLiteral(" (got ") + text(name) + QLatin1Char(')'));
}

void OptionReader::path(const char* name, QString* out) {
  if (!ok() || !has(name)) return;
  *out = text(name);
  if (out->isEmpty()) fail(QStringLiteral("--") + QLatin1String(name) + " needs a path");
}

std::string OptionReader::plant() {
  const std::string name = has("plant") ? text("plant").toStdString() : "paper-rig";
  if (ok() && !m_catalog.plants.contains(name)) {
    QStringList known;
    for (const auto& [key, preset] : m_catalog.plants) known << QString::fromStdString(key);
    fail(QStringLiteral("unknown plant preset '") + QString::fromStdString(name) +
         QStringLiteral("' (expected ") + orList(known) + QLatin1Char(')'));
  }
  return name;
}

QString orList(const QStringList& names) {
  if (names.size() <= 1) return names.join(QString());
  return names.mid(0, names.size() - 1).join(QStringLiteral(", ")) + QStringLiteral(" or ") +
         names.last();
}

}  // namespace ps::cli
