#include "devices/formats/presets.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include "devices/formats/json_reader.h"

namespace ps {

namespace {

PlantPreset readPlant(JsonReader& r, const QJsonObject& plant, const QString& where) {
  std::vector<const char*> keys = fieldKeys(kPlantFields);
  keys.insert(keys.end(), {"friction", "vibration", "friction_variation", "encoder"});
  const QJsonObject o = r.object(plant, where, keys, {"description"});
  PlantPreset p;
  p.description = o.value("description").toString().toStdString();
  PlantParams& pl = p.plant;
  readFields(r, o, where, kPlantFields, &pl);
  pl.friction = readFieldObject(r, o, "friction", where, kFrictionFields);
  pl.vibration = readFieldObject(r, o, "vibration", where, kVibrationFields);
  pl.frictionVariation =
      readFieldObject(r, o, "friction_variation", where, kFrictionVariationFields);
  // A preset names the encoder's noise; the offset and the flicker's hold are test settings.
  readFields(r,
             r.child(o, "encoder", where, {"noise_enabled", "standstill_std_deg"},
                     {"offset_deg", "flicker_hold_s"}),
             where + ".encoder", kEncoderFields, &p.encoder);
  if (r.ok()) {
    if (std::string why = pl.validate(); !why.empty()) r.fail(where, QString::fromStdString(why));
    if (std::string why = p.encoder.validate(); !why.empty())
      r.fail(where, QString::fromStdString(why));
  }
  return p;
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
  JsonReader r(&result.error);
  const QString where = QStringLiteral("presets");
  const QJsonObject root =
      r.object(doc.object(), where, {"plants", "payloads", "gains", "reset_tunings"}, {"about"});
  PresetCatalog& c = result.catalog;
  const QJsonObject plants = root.value("plants").toObject();
  for (auto it = plants.begin(); it != plants.end() && r.ok(); ++it)
    c.plants[it.key().toStdString()] = readPlant(r, it.value().toObject(), "plants." + it.key());
  const QString payloadsWhere = QStringLiteral("payloads");
  for (const QJsonValue& v : root.value("payloads").toArray()) {
    const QJsonObject o = r.object(v.toObject(), payloadsWhere,
                                   {"payload_nm", "gravity_a", "friction_scale"}, {"name"});
    c.payloads.push_back({r.number(o, "payload_nm", payloadsWhere),
                          r.number(o, "gravity_a", payloadsWhere),
                          r.number(o, "friction_scale", payloadsWhere)});
    c.payloadNames.push_back(o.value("name").toString().toStdString());
  }
  if (r.ok()) {
    if (std::string why = validatePayloadCalibration(c.payloads); !why.empty())
      r.fail(payloadsWhere, QString::fromStdString(why));
  }
  const QString gainsWhere = QStringLiteral("gains");
  const QJsonObject gains =
      r.child(root, "gains", where, {"pid", "cascade_position", "cascade_velocity"});
  c.gains = readFieldObject(r, gains, "pid", gainsWhere, kGainFields);
  c.cascade.position = readFieldObject(r, gains, "cascade_position", gainsWhere, kGainFields);
  c.cascade.velocity = readFieldObject(r, gains, "cascade_velocity", gainsWhere, kGainFields);
  const QString tuningsWhere = QStringLiteral("reset_tunings");
  std::vector<const char*> tuningKeys = fieldKeys(kResetFields);
  tuningKeys.push_back("tuning");
  for (const QJsonValue& v : root.value("reset_tunings").toArray()) {
    const QJsonObject o = r.object(v.toObject(), tuningsWhere, tuningKeys);
    const int tuning = r.integer(o, "tuning", tuningsWhere, 1, 4);
    ResetParams params;
    readFields(r, o, tuningsWhere, kResetFields, &params);
    if (r.ok()) {
      if (std::string why = params.validate(); !why.empty())
        r.fail(tuningsWhere, QString::fromStdString(why));
    }
    c.resetTunings[tuning] = params;
  }
  if (r.ok() && c.resetTunings.size() != 4)
    r.fail(tuningsWhere, QStringLiteral("needs tunings 1, 2, 3 and 4"));
  if (r.ok() && c.plants.empty()) r.fail(where, QStringLiteral("no plant preset"));
  if (r.ok()) {
    if (std::string why = c.gains.validateAssumption1(); !why.empty())
      r.fail(QStringLiteral("gains.pid"), QString::fromStdString(why));
    else if (std::string whyCascade = c.cascade.validate(); !whyCascade.empty())
      r.fail(gainsWhere, QString::fromStdString(whyCascade));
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
