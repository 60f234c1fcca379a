#pragma once
// Reads the options of one parsed command against the preset catalog. Each reader call checks
// its value strictly (cli_values.h); the first problem found is kept and later calls do nothing.
#include <QCommandLineParser>
#include <QString>
#include <cstdint>
#include <string>

#include "devices/formats/presets.h"

namespace ps::cli {

class OptionReader {
 public:
  OptionReader(const QCommandLineParser& parser, const PresetCatalog& catalog)
      : m_parser(parser), m_catalog(catalog) {}

  [[nodiscard]] bool has(const char* name) const { return m_parser.isSet(QLatin1String(name)); }
  [[nodiscard]] QString text(const char* name) const { return m_parser.value(QLatin1String(name)); }
  [[nodiscard]] bool ok() const { return m_error.isEmpty(); }
  [[nodiscard]] const QString& error() const { return m_error; }
  [[nodiscard]] const PresetCatalog& catalog() const { return m_catalog; }
  void fail(const QString& why);

  // Each leaves *out alone when the option is absent.
  void number(const char* name, double* out);
  void positive(const char* name, const char* unit, double* out);
  void duration(double* out);
  void seed(std::uint64_t* out);
  // A whole number >= minimum ("a positive integer" when minimum is 1).
  void integer(const char* name, int minimum, int* out);
  void path(const char* name, QString* out);
  // --plant (default paper-rig), checked against the catalog.
  [[nodiscard]] std::string plant();

 private:
  const QCommandLineParser& m_parser;
  const PresetCatalog& m_catalog;
  QString m_error;
};

// "a, b or c".
[[nodiscard]] QString orList(const QStringList& names);

}  // namespace ps::cli
