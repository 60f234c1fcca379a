#include "presets.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include "friction_fields.h"

namespace ps {

namespace {

// Reads numbers strictly: a missing or non-numeric field is an error, not a silent zero.
class Reader {
 public:
  explicit Reader(QString* error) : m_error(error) {}
  double number(const QJsonObject& o, const char* key, const QString& where) {
    const QJsonValue v = o.value(QLatin1String(key));
    if (!v.isDouble()) fail(where + QLatin1Char('.') + QLatin1String(key) + " must be a number");
    return v.toDouble();
  }
  bool boolean(const QJsonObject& o, const char* key, const QString& where) {
    const QJsonValue v = o.value(QLatin1String(key));
    if (!v.isBool()) fail(where + QLatin1Char('.') + QLatin1String(key) + " must be true or false");
    return v.toBool();
  }
  QJsonObject object(const QJsonObject& o, const char* key, const QString& where) {
    const QJsonValue v = o.value(QLatin1String(key));
    if (!v.isObject()) fail(where + QLatin1Char('.') + QLatin1String(key) + " must be an object");
    return v.toObject();
  }
  void fail(const QString& why) {
    if (m_error->isEmpty()) *m_error = why;
  }
  [[nodiscard]] bool ok() const { return m_error->isEmpty(); }

 private:
  QString* m_error;
};

PlantPreset readPlant(Reader& r, const QJsonObject& o, const QString& where) {
  PlantPreset p;
  p.description = o.value("description").toString().toStdString();
  PlantParams& pl = p.plant;
  pl.inertiaAPerDegS2 = r.number(o, "inertia_a_per_deg_s2", where);
  const QJsonObject f = r.object(o, "friction", where);
  const QString fw = where + ".friction";
  for (const FrictionField& field : kFrictionFields)
    pl.friction.*field.member = r.number(f, field.key, fw);
  pl.velocityLimitDegS = r.number(o, "velocity_limit_deg_s", where);
  const QJsonObject v = r.object(o, "vibration", where);
  pl.vibration.enabled = r.boolean(v, "enabled", where + ".vibration");
  pl.vibration.amplitudeA = r.number(v, "amplitude_a", where + ".vibration");
  pl.vibration.wavelengthDeg = r.number(v, "wavelength_deg", where + ".vibration");
  const QJsonObject d = r.object(o, "friction_variation", where);
  pl.frictionVariation.enabled = r.boolean(d, "enabled", where + ".friction_variation");
  pl.frictionVariation.relativeStd = r.number(d, "relative_std", where + ".friction_variation");
  pl.frictionVariation.correlationTimeS =
      r.number(d, "correlation_time_s", where + ".friction_variation");
  const QJsonObject e = r.object(o, "encoder", where);
  p.encoder.noiseEnabled = r.boolean(e, "noise_enabled", where + ".encoder");
  p.encoder.standstillStdDeg = r.number(e, "standstill_std_deg", where + ".encoder");
  pl.substepsPerSample = static_cast<int>(r.number(o, "substeps_per_sample", where));
  if (r.ok()) {
    if (std::string why = pl.validate(); !why.empty())
      r.fail(where + ": " + QString::fromStdString(why));
    if (std::string why = p.encoder.validate(); !why.empty())
      r.fail(where + ": " + QString::fromStdString(why));
  }
  return p;
}

PidGains readGains(Reader& r, const QJsonObject& o, const QString& where) {
  return {r.number(o, "kp", where), r.number(o, "ki", where), r.number(o, "kd", where)};
}

}  // namespace

PaperSetup PresetCatalog::paperSetup(const std::string& plantPreset) const {
  PaperSetup setup;
  const PlantPreset& preset = plants.at(plantPreset);
  setup.plantPreset = plantPreset;
  setup.plant = preset.plant;
  setup.encoder = preset.encoder;
  setup.payloads = payloads;
  setup.gains = gains;
  setup.cascade = cascade;
  setup.resetTunings = resetTunings;
  return setup;
}

PresetLoadResult loadPresetsFromJson(const QByteArray& json) {
  PresetLoadResult result;
  QJsonParseError parseError;
  const QJsonDocument doc = QJsonDocument::fromJson(json, &parseError);
  if (doc.isNull() || !doc.isObject()) {
    result.error = "presets: not a JSON object (" + parseError.errorString() + ")";
    return result;
  }
  Reader r(&result.error);
  const QJsonObject root = doc.object();
  PresetCatalog& c = result.catalog;
  const QJsonObject plants = r.object(root, "plants", "presets");
  for (auto it = plants.begin(); it != plants.end() && r.ok(); ++it)
    c.plants[it.key().toStdString()] = readPlant(r, it.value().toObject(), "plants." + it.key());
  const QJsonArray payloads = root.value("payloads").toArray();
  for (const QJsonValue& v : payloads) {
    const QJsonObject o = v.toObject();
    c.payloads.push_back({r.number(o, "payload_nm", "payloads"),
                          r.number(o, "gravity_a", "payloads"),
                          r.number(o, "friction_scale", "payloads")});
    c.payloadNames.push_back(o.value("name").toString().toStdString());
  }
  if (r.ok()) {
    if (std::string why = validatePayloadCalibration(c.payloads); !why.empty())
      r.fail("payloads: " + QString::fromStdString(why));
  }
  const QJsonObject gains = r.object(root, "gains", "presets");
  c.gains = readGains(r, r.object(gains, "pid", "gains"), "gains.pid");
  c.cascade.position =
      readGains(r, r.object(gains, "cascade_position", "gains"), "gains.cascade_position");
  c.cascade.velocity =
      readGains(r, r.object(gains, "cascade_velocity", "gains"), "gains.cascade_velocity");
  for (const QJsonValue& v : root.value("reset_tunings").toArray()) {
    const QJsonObject o = v.toObject();
    const double number = r.number(o, "tuning", "reset_tunings");
    const int tuning = static_cast<int>(number);
    if (number != tuning || tuning < 1 || tuning > 4) r.fail("reset_tunings: tuning must be 1..4");
    const ResetParams params{r.number(o, "static_friction_estimate_a", "reset_tunings"),
                             r.number(o, "dwell_time_s", "reset_tunings")};
    if (r.ok()) {
      if (std::string why = params.validate(); !why.empty())
        r.fail("reset_tunings: " + QString::fromStdString(why));
    }
    c.resetTunings[tuning] = params;
  }
  if (r.ok() && c.resetTunings.size() != 4) r.fail("reset_tunings: needs tunings 1, 2, 3 and 4");
  if (r.ok() && c.plants.empty()) r.fail("presets: no plant preset");
  if (r.ok()) {
    if (std::string why = c.gains.validateAssumption1(); !why.empty())
      r.fail("gains.pid: " + QString::fromStdString(why));
    else if (std::string whyCascade = c.cascade.validate(); !whyCascade.empty())
      r.fail("gains: " + QString::fromStdString(whyCascade));
  }
  return result;
}

PresetLoadResult loadBuiltinPresets() {
  QFile file(":/presets/presets.json");
  if (!file.open(QIODevice::ReadOnly)) {
    PresetLoadResult result;
    result.error = "presets: the built-in catalog is missing from the binary";
    return result;
  }
  return loadPresetsFromJson(file.readAll());
}

}  // namespace ps
