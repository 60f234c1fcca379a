#include "studio/experiment_config.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "devices/formats/json_reader.h"
#include "devices/formats/presets.h"

namespace ps {

namespace {

constexpr double kMaxExactInteger = 9007199254740991.0;  // 2^53 − 1

QJsonObject gainsJson(const PidGains& g) { return fieldsJson(g, kGainFields); }

ControllerSpec readController(JsonReader& r, const QJsonObject& root) {
  const QString w = QStringLiteral("controller");
  const QJsonObject o =
      r.child(root, "controller", {}, {"kind", "gains", "cascade", "reset", "reset_tuning", "pid"});
  ControllerSpec c;
  const QString kind = r.text(o, "kind", w);
  if (r.ok()) {
    if (const auto k = controllerFromName(kind.toStdString()))
      c.kind = *k;
    else
      r.fail(w + QStringLiteral(".kind"),
             QStringLiteral("unknown controller '%1' (expected pid, cascade, reset, switching, "
                            "switching-exact or switching-plus)")
                 .arg(kind));
  }
  c.gains = readFieldObject(r, o, "gains", w, kGainFields);
  const QString cw = w + QStringLiteral(".cascade");
  const QJsonObject cascade =
      r.child(o, "cascade", w, {"position", "velocity", "velocity_command_limit_deg_s"});
  c.cascade.position = readFieldObject(r, cascade, "position", cw, kGainFields);
  c.cascade.velocity = readFieldObject(r, cascade, "velocity", cw, kGainFields);
  c.cascade.velocityCommandLimitDegS = r.number(cascade, "velocity_command_limit_deg_s", cw);
  c.reset = readFieldObject(r, o, "reset", w, kResetFields);
  c.resetTuning = r.integer(o, "reset_tuning", w, 0, 4);
  c.pidOptions = readFieldObject(r, o, "pid", w, kPidOptionFields);
  if (!r.ok()) return c;
  // Every gain set must be usable, not only the selected controller's: the panels show them all.
  if (std::string why = c.gains.validateAssumption1(); !why.empty())
    r.fail(w + QStringLiteral(".gains"), QString::fromStdString(why));
  else if (std::string cwhy = c.cascade.validate(); !cwhy.empty())
    r.fail(cw, QString::fromStdString(cwhy));
  else if (std::string rwhy = c.reset.validate(); !rwhy.empty())
    r.fail(w + QStringLiteral(".reset"), QString::fromStdString(rwhy));
  return c;
}

std::vector<const char*> plantKeys() {
  std::vector<const char*> keys = fieldKeys(kPlantFields);
  for (const char* k : fieldKeys(kPlantLoadFields)) keys.push_back(k);
  keys.insert(keys.end(), {"preset", "friction", "vibration", "friction_variation"});
  return keys;
}

void readPlant(JsonReader& r, const QJsonObject& root, Scenario* s) {
  const QString w = QStringLiteral("plant");
  const QJsonObject o = r.child(root, "plant", {}, plantKeys());
  s->plantPreset = r.text(o, "preset", w).toStdString();
  PlantParams& p = s->plant;
  readFields(r, o, w, kPlantFields, &p);
  readFields(r, o, w, kPlantLoadFields, &p);
  p.friction = readFieldObject(r, o, "friction", w, kFrictionFields);
  p.vibration = readFieldObject(r, o, "vibration", w, kVibrationFields);
  p.frictionVariation = readFieldObject(r, o, "friction_variation", w, kFrictionVariationFields);
}

void readEncoder(JsonReader& r, const QJsonObject& root, EncoderParams* e) {
  *e = readFieldObject(r, root, "encoder", {}, kEncoderFields);
}

std::uint64_t readSeed(JsonReader& r, const QJsonObject& root) {
  const QJsonValue v = root.value(QStringLiteral("seed"));
  if (v.isString()) {  // seeds beyond 2^53 − 1 are written as decimal text
    bool ok = false;
    const QString t = v.toString();
    const qulonglong seed = t.startsWith(QLatin1Char('+')) || t.startsWith(QLatin1Char('-'))
                                ? 0
                                : t.toULongLong(&ok, 10);
    if (!ok) r.fail(QStringLiteral("seed"), QStringLiteral("must be a non-negative integer"));
    return seed;
  }
  const double d = r.number(root, "seed", {});
  if (r.ok() && (d != std::floor(d) || d < 0 || d > kMaxExactInteger))
    r.fail(QStringLiteral("seed"), QStringLiteral("must be a non-negative integer"));
  return r.ok() ? static_cast<std::uint64_t>(d) : 0;
}

void validate(JsonReader& r, const SessionSettings& s) {
  if (!r.ok()) return;
  const PresetLoadResult presets = loadBuiltinPresets();
  if (presets.error.isEmpty() && !presets.catalog.plants.contains(s.scenario.plantPreset))
    return r.fail(QStringLiteral("plant.preset"),
                  QStringLiteral("unknown plant preset '%1'")
                      .arg(QString::fromStdString(s.scenario.plantPreset)));
  if (std::string why = s.scenario.validate(); !why.empty())
    return r.fail(QStringLiteral("scenario"), QString::fromStdString(why));
  if (s.limits.minDeg >= s.limits.maxDeg)
    return r.fail(QStringLiteral("limits"),
                  QStringLiteral("min_deg must be < max_deg (got %1 ≥ %2)")
                      .arg(s.limits.minDeg)
                      .arg(s.limits.maxDeg));
  if (std::abs(s.limits.minDeg) > 90.0 || std::abs(s.limits.maxDeg) > 90.0)
    return r.fail(QStringLiteral("limits"), QStringLiteral("must be within ±90 deg"));
  if (!s.limits.contains(s.scenario.setpointDeg))
    return r.fail(QStringLiteral("setpoint_deg"),
                  QStringLiteral("%1 is outside the soft limits").arg(s.scenario.setpointDeg));
  if (s.runDurationS < kSampleTimeS || s.runDurationS > kMaxRunDurationS)
    return r.fail(QStringLiteral("run_duration_s"),
                  QStringLiteral("must be 0.01 .. %1 s").arg(kMaxRunDurationS));
  // The session's own check last, so the config accepts exactly what the session accepts.
  if (QString why = s.validate(); !why.isEmpty()) r.fail(QStringLiteral("settings"), why);
}

}  // namespace

QString pacingName(Pacing pacing) {
  switch (pacing) {
    case Pacing::kRealTime:
      return QStringLiteral("real-time");
    case Pacing::kTimes10:
      return QStringLiteral("x10");
    case Pacing::kAsFastAsPossible:
      return QStringLiteral("as-fast-as-possible");
  }
  return {};
}

std::optional<Pacing> pacingFromName(const QString& name) {
  for (Pacing p : {Pacing::kRealTime, Pacing::kTimes10, Pacing::kAsFastAsPossible})
    if (pacingName(p) == name) return p;
  return std::nullopt;
}

QByteArray experimentConfigToJson(const SessionSettings& settings) {
  const Scenario& s = settings.scenario;
  const ControllerSpec& c = s.controller;
  const PlantParams& p = s.plant;
  QJsonObject controller{{"kind", QString::fromStdString(controllerName(c.kind))},
                         {"gains", gainsJson(c.gains)},
                         {"cascade", QJsonObject{{"position", gainsJson(c.cascade.position)},
                                                 {"velocity", gainsJson(c.cascade.velocity)},
                                                 {"velocity_command_limit_deg_s",
                                                  c.cascade.velocityCommandLimitDegS}}},
                         {"reset", fieldsJson(c.reset, kResetFields)},
                         {"reset_tuning", c.resetTuning},
                         {"pid", fieldsJson(c.pidOptions, kPidOptionFields)}};
  QJsonObject plant = fieldsJson(p, kPlantLoadFields, fieldsJson(p, kPlantFields));
  plant["preset"] = QString::fromStdString(s.plantPreset);
  plant["friction"] = fieldsJson(p.friction, kFrictionFields);
  plant["vibration"] = fieldsJson(p.vibration, kVibrationFields);
  plant["friction_variation"] = fieldsJson(p.frictionVariation, kFrictionVariationFields);
  const QJsonObject encoder = fieldsJson(s.encoder, kEncoderFields);
  const QJsonValue seed = static_cast<double>(s.seed) <= kMaxExactInteger
                              ? QJsonValue(static_cast<qint64>(s.seed))
                              : QJsonValue(QString::number(s.seed));
  QJsonObject root{
      {"format", QLatin1String(kExperimentConfigFormat)},
      {"version", kExperimentConfigVersion},
      {"controller", controller},
      {"plant", plant},
      {"encoder", encoder},
      {"initial",
       fieldsJson(s, kInitialFields, {{"phi0_a", s.phi0A ? QJsonValue(*s.phi0A) : QJsonValue()}})},
      {"seed", seed},
      {"limits",
       QJsonObject{{"min_deg", settings.limits.minDeg}, {"max_deg", settings.limits.maxDeg}}},
      {"run_duration_s", settings.runDurationS},
      {"pacing", pacingName(settings.pacing)},
      {"busy_wait_ms", settings.busyWaitMs}};
  root = fieldsJson(s, kScenarioFields, root);
  return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

ExperimentConfigResult experimentConfigFromJson(const QByteArray& json) {
  ExperimentConfigResult result;
  QJsonParseError parseError;
  const QJsonDocument doc = QJsonDocument::fromJson(json, &parseError);
  if (parseError.error != QJsonParseError::NoError) {
    result.error = QStringLiteral("not valid JSON at offset %1: %2")
                       .arg(parseError.offset)
                       .arg(parseError.errorString());
    return result;
  }
  if (!doc.isObject()) {
    result.error = QStringLiteral("not a JSON object");
    return result;
  }
  QString error;
  JsonReader r(&error);
  const QJsonObject root = doc.object();
  if (root.value(QStringLiteral("format")).toString() != QLatin1String(kExperimentConfigFormat)) {
    result.error = QStringLiteral("format: not a Positioner Studio experiment (expected \"%1\")")
                       .arg(QLatin1String(kExperimentConfigFormat));
    return result;
  }
  if (root.value(QStringLiteral("version")).toDouble() != kExperimentConfigVersion) {
    result.error = QStringLiteral("version: %1 is not supported (expected %2)")
                       .arg(root.value(QStringLiteral("version")).toVariant().toString())
                       .arg(kExperimentConfigVersion);
    return result;
  }
  r.object(root, {},
           {"format", "version", "controller", "plant", "encoder", "payload_nm", "compensation_a",
            "initial", "setpoint_deg", "duration_s", "seed", "limits", "run_duration_s", "pacing"},
           {"busy_wait_ms"});
  SessionSettings s;
  Scenario& sc = s.scenario;
  sc.controller = readController(r, root);
  readPlant(r, root, &sc);
  readEncoder(r, root, &sc.encoder);
  readFields(r, root, {}, kScenarioFields, &sc);
  const QJsonObject initial =
      r.child(root, "initial", {}, {"theta0_deg", "omega0_deg_s", "phi0_a"});
  readFields(r, initial, QStringLiteral("initial"), kInitialFields, &sc);
  if (!initial.value(QStringLiteral("phi0_a")).isNull())
    sc.phi0A = r.number(initial, "phi0_a", QStringLiteral("initial"));
  sc.seed = readSeed(r, root);
  const QJsonObject limits = r.child(root, "limits", {}, {"min_deg", "max_deg"});
  s.limits.minDeg = r.number(limits, "min_deg", QStringLiteral("limits"));
  s.limits.maxDeg = r.number(limits, "max_deg", QStringLiteral("limits"));
  s.runDurationS = r.number(root, "run_duration_s", {});
  const QString pacing = r.text(root, "pacing", {});
  if (root.contains(QStringLiteral("busy_wait_ms")))  // files saved before it have none
    s.busyWaitMs = r.number(root, "busy_wait_ms", {});
  if (r.ok()) {
    if (const auto p = pacingFromName(pacing))
      s.pacing = *p;
    else
      r.fail(QStringLiteral("pacing"),
             QStringLiteral("unknown pacing '%1' (expected real-time, x10 or as-fast-as-possible)")
                 .arg(pacing));
  }
  validate(r, s);
  if (!error.isEmpty()) {
    result.error = error;
    return result;
  }
  result.settings = std::move(s);
  return result;
}

QString saveExperimentConfig(const QString& path, const SessionSettings& settings) {
  const QByteArray bytes = experimentConfigToJson(settings);
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly))
    return QStringLiteral("cannot write %1: %2").arg(path, file.errorString());
  if (file.write(bytes) != bytes.size()) {
    const QString why = file.errorString();
    file.cancelWriting();
    return QStringLiteral("cannot write %1: %2").arg(path, why);
  }
  if (!file.commit()) return QStringLiteral("cannot write %1: %2").arg(path, file.errorString());
  return {};
}

ExperimentConfigResult loadExperimentConfig(const QString& path) {
  QFile file(path);
  ExperimentConfigResult result;
  if (!file.open(QIODevice::ReadOnly)) {
    result.error = QStringLiteral("cannot read %1: %2").arg(path, file.errorString());
    return result;
  }
  result = experimentConfigFromJson(file.readAll());
  if (!result.ok()) result.error = path + QStringLiteral(": ") + result.error;
  return result;
}

}  // namespace ps
