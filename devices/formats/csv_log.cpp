#include "devices/formats/csv_log.h"

#include <QFileInfo>
#include <QLocale>
#include <QSaveFile>

#include <variant>

#include "experiment/param_schema.h"

namespace ps {

namespace {

constexpr char kLineEnd[] = "\r\n";

QString text(const std::string& s) { return QString::fromStdString(s); }
QString flag(bool b) { return b ? QStringLiteral("true") : QStringLiteral("false"); }

class HeaderBuilder {
 public:
  void add(const QString& key, const QString& value) { m_header.emplace_back(key, value); }
  void add(const QString& key, double value) { add(key, csvNumber(value)); }
  void add(const QString& key, int value) { add(key, QString::number(value)); }
  void add(const QString& key, bool value) { add(key, flag(value)); }
  // A parameter table's fields, keyed prefix + key.
  template <class S, std::size_t N>
  void add(const char* prefix, const S& s, const std::array<ParamField<S>, N>& fields) {
    for (const ParamField<S>& f : fields)
      std::visit([&](auto member) { add(QLatin1String(prefix) + QLatin1String(f.key), s.*member); },
                 f.member);
  }
  void add(CsvHeader entries) {
    for (auto& entry : entries) m_header.push_back(std::move(entry));
  }
  CsvHeader take() { return std::move(m_header); }

 private:
  CsvHeader m_header;
};

void addController(HeaderBuilder& h, const ControllerSpec& c) {
  h.add("controller", text(controllerName(c.kind)));
  if (c.kind == ControllerKind::kSwitchingPlus)
    h.add("controller_note",
          QStringLiteral("switching-plus is Positioner Studio's extension of the "
                         "switching PID (its jump sets), not the paper's law"));
  const bool reset = c.kind == ControllerKind::kReset;
  QString tuning = reset ? QStringLiteral("custom") : QStringLiteral("none");
  if (reset && c.resetTuning >= 1) tuning = QString::number(c.resetTuning);
  h.add("tuning", tuning);
  if (c.kind == ControllerKind::kCascade) {
    // kp/ki/kd are the position loop's, the loop the CLI's --kp/--ki/--kd act on.
    h.add("", c.cascade.position, kGainFields);
    h.add(kCascadeVelocityPrefix, c.cascade.velocity, kGainFields);
    h.add("cascade_velocity_command_limit_deg_s", c.cascade.velocityCommandLimitDegS);
  } else {
    h.add("", c.gains, kGainFields);
  }
  if (reset) h.add(kResetPrefix, c.reset, kResetFields);
  if (c.kind == ControllerKind::kPid) h.add(kPidOptionsPrefix, c.pidOptions, kPidOptionFields);
  h.add("current_limit_a", kCurrentLimitA);
}

void addPlant(HeaderBuilder& h, const Scenario& s) {
  const PlantParams& p = s.plant;
  h.add("plant_preset", text(s.plantPreset));
  h.add(plantCsvHeader(p, s.encoder));
  h.add("encoder_count_deg", kCountDeg);
}

void addRun(HeaderBuilder& h, const Scenario& s) {
  h.add("", s, kScenarioFields);
  h.add("", s, kInitialFields);
  h.add("phi0_a", s.phi0A ? csvNumber(*s.phi0A) : QStringLiteral("default"));
  h.add("seed", QString::number(s.seed));
  h.add("sample_time_s", kSampleTimeS);
}

void addMetrics(HeaderBuilder& h, const Metrics& m) {
  h.add("settled", m.settled);
  h.add("settling_time_s", m.settlingTimeS ? csvNumber(*m.settlingTimeS) : QStringLiteral("none"));
  h.add("settled_true", m.settledTrue ? flag(*m.settledTrue) : QStringLiteral("none"));
  h.add("on_target", m.onTarget);
  h.add("final_error_counts", m.finalErrorCounts);
  h.add("final_error_true_counts",
        m.finalErrorTrueCounts ? csvNumber(*m.finalErrorTrueCounts) : QStringLiteral("none"));
  h.add("hunting", m.hunting);
  h.add("jumps", m.jumps);
  h.add("iae_deg_s", m.iaeDegS);
  h.add("peak_current_a", m.peakCurrentA);
}

void addFault(HeaderBuilder& h, const std::optional<RunFault>& fault) {
  if (!fault) {
    h.add("fault", QStringLiteral("none"));
    return;
  }
  h.add("fault", fault->device + QLatin1Char(' ') + fault->kind);
  h.add("fault_device", fault->device);
  h.add("fault_kind", fault->kind);
  h.add("fault_t_s", fault->tS);
  h.add("fault_message", fault->message);
  h.add("fault_host_stall_ms", fault->hostStallMs);
}

// A header value stays on its line: line breaks become spaces before quoting.
QString headerValue(QString value) {
  value.replace(QLatin1String("\r\n"), QLatin1String(" "));
  value.replace(QLatin1Char('\r'), QLatin1Char(' '));
  value.replace(QLatin1Char('\n'), QLatin1Char(' '));
  return csvField(value);
}

QByteArray render(const Scenario& scenario, const RunResult& result, const CsvLogInfo& info) {
  QByteArray out;
  out.reserve(static_cast<qsizetype>(result.log.size()) * 160 + 4096);
  appendCsvHeader(out, runCsvHeader(scenario, result.metrics, info));
  for (const Sample& s : result.log) appendCsvRow(out, s);
  return out;
}

QString cannotWrite(const QString& path, const QString& why) {
  return QStringLiteral("cannot write ") + path + QStringLiteral(": ") + why;
}

// What QSaveFile would get wrong or refuse before it opens anything.
QString pathProblem(const QString& path) {
  if (path.isEmpty()) return QStringLiteral("empty file name");
  const QFileInfo file(path);
  if (file.isDir()) return path + QStringLiteral(" is a folder, not a file");
  // A device or a pipe would be replaced by the rename, not written to.
  if (file.exists() && !file.isFile()) return path + QStringLiteral(" is not a regular file");
  return {};
}

}  // namespace

QString csvNumber(double value) {
  return QString::number(value, 'g', QLocale::FloatingPointShortest);
}

QString csvField(const QString& value) {
  static const QString kSpecial = QStringLiteral(",\"\r\n");
  bool quote = false;
  for (QChar c : value) quote = quote || kSpecial.contains(c);
  if (!quote) return value;
  QString quoted = value;
  quoted.replace(QLatin1Char('"'), QLatin1String("\"\""));
  return QLatin1Char('"') + quoted + QLatin1Char('"');
}

CsvHeader plantCsvHeader(const PlantParams& p, const EncoderParams& encoder) {
  HeaderBuilder h;
  h.add("", p, kPlantLoadFields);
  h.add("", p, kPlantFields);
  h.add(kFrictionPrefix, p.friction, kFrictionFields);
  h.add(kVibrationPrefix, p.vibration, kVibrationFields);
  h.add(kFrictionVariationPrefix, p.frictionVariation, kFrictionVariationFields);
  h.add(kEncoderPrefix, encoder, kEncoderFields);
  return h.take();
}

std::pair<QString, QString> driveTimeoutHeaderEntry(const SerialSettings& serial) {
  if (!serial.drive.driveTimeout) return {QStringLiteral("drive_timeout"), QStringLiteral("off")};
  return {QStringLiteral("drive_timeout_ms"), QString::number(serial.drive.driveTimeoutMs)};
}

CsvHeader settingsCsvHeader(const Scenario& scenario, const CsvLogInfo& info) {
  HeaderBuilder h;
  h.add("app",
        QString::fromLatin1(kAppName) + QLatin1Char(' ') + QString::fromStdString(versionText()));
  h.add("start_time_utc", info.startUtc.toUTC().toString(Qt::ISODateWithMs));
  if (!info.command.isEmpty()) h.add("command", info.command);
  for (const auto& [key, value] : info.rig) h.add(key, value);
  addController(h, scenario.controller);
  if (info.rig.empty()) {
    addPlant(h, scenario);
  } else {
    // A real shaft: the simulated plant's parameters do not apply; the rig says what ran.
    h.add(info.rig);
    h.add("encoder_count_deg", kCountDeg);
  }
  addRun(h, scenario);
  return h.take();
}

CsvHeader runCsvHeader(const Scenario& scenario, const Metrics& metrics, const CsvLogInfo& info) {
  CsvHeader header = settingsCsvHeader(scenario, info);
  HeaderBuilder h;
  addMetrics(h, metrics);
  if (!info.rig.empty()) addFault(h, info.fault);
  for (auto& entry : h.take()) header.push_back(std::move(entry));
  return header;
}

void appendCsvHeader(QByteArray& out, const CsvHeader& header) {
  for (const auto& [key, value] : header) {
    out += "# " + key.toUtf8() + ": " + headerValue(value).toUtf8();
    out += kLineEnd;
  }
  out += kCsvColumns;
  out += kLineEnd;
}

void appendCsvRow(QByteArray& out, const Sample& s) {
  const double values[] = {s.tS,          s.thetaTrueDeg, s.thetaMeasDeg, s.omegaMeasDegS,
                           s.setpointDeg, s.phiA,         s.sigmaAPerS,   s.currentA};
  for (double v : values) {
    out += csvNumber(v).toLatin1();
    out += ',';
  }
  out += QByteArray::number(s.mode);
  out += kLineEnd;
}

QString checkWritable(const QString& path) {
  if (QString why = pathProblem(path); !why.isEmpty()) return why;
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) return cannotWrite(path, file.errorString());
  file.cancelWriting();  // the destructor removes the temporary file
  return {};
}

CsvWriteResult writeRunCsv(const QString& path, const Scenario& scenario, const RunResult& result,
                           const CsvLogInfo& info) {
  if (QString why = pathProblem(path); !why.isEmpty()) return {false, why};
  const QByteArray bytes = render(scenario, result, info);
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) return {false, cannotWrite(path, file.errorString())};
  if (file.write(bytes) != bytes.size()) {
    const QString why = file.errorString();
    file.cancelWriting();
    return {false, cannotWrite(path, why)};
  }
  if (!file.commit()) return {false, cannotWrite(path, file.errorString())};
  return {true, {}};
}

}  // namespace ps
