#include "devices/formats/json_reader.h"

#include <cmath>

namespace ps {

void JsonReader::fail(const QString& where, const QString& why) {
  if (ok()) *m_error = where + QStringLiteral(": ") + why;
}

QJsonObject JsonReader::object(const QJsonObject& o, const QString& where,
                               const std::vector<const char*>& keys,
                               const std::vector<const char*>& optional) {
  for (auto it = o.begin(); it != o.end(); ++it) {
    bool known = false;
    for (const char* k : keys) known = known || it.key() == QLatin1String(k);
    for (const char* k : optional) known = known || it.key() == QLatin1String(k);
    if (!known) fail(join(where, it.key()), QStringLiteral("unknown key"));
  }
  for (const char* k : keys)
    if (!o.contains(QLatin1String(k)))
      fail(join(where, QLatin1String(k)), QStringLiteral("missing"));
  return o;
}

QJsonObject JsonReader::child(const QJsonObject& o, const char* key, const QString& where,
                              const std::vector<const char*>& keys,
                              const std::vector<const char*>& optional) {
  const QJsonValue v = o.value(QLatin1String(key));
  const QString path = join(where, QLatin1String(key));
  if (!v.isObject()) {
    if (o.contains(QLatin1String(key))) fail(path, QStringLiteral("must be an object"));
    return {};
  }
  return object(v.toObject(), path, keys, optional);
}

double JsonReader::number(const QJsonObject& o, const char* key, const QString& where) {
  const QJsonValue v = o.value(QLatin1String(key));
  if (!o.contains(QLatin1String(key))) return 0.0;
  if (!v.isDouble() || !std::isfinite(v.toDouble())) {
    fail(join(where, QLatin1String(key)), QStringLiteral("must be a finite number"));
    return 0.0;
  }
  return v.toDouble();
}

int JsonReader::integer(const QJsonObject& o, const char* key, const QString& where, int lo,
                        int hi) {
  const double v = number(o, key, where);
  if (ok() && (v != std::floor(v) || v < lo || v > hi))
    fail(join(where, QLatin1String(key)),
         QStringLiteral("must be an integer %1..%2").arg(lo).arg(hi));
  return ok() ? static_cast<int>(v) : 0;
}

bool JsonReader::boolean(const QJsonObject& o, const char* key, const QString& where) {
  const QJsonValue v = o.value(QLatin1String(key));
  if (o.contains(QLatin1String(key)) && !v.isBool())
    fail(join(where, QLatin1String(key)), QStringLiteral("must be true or false"));
  return v.toBool();
}

QString JsonReader::text(const QJsonObject& o, const char* key, const QString& where) {
  const QJsonValue v = o.value(QLatin1String(key));
  if (o.contains(QLatin1String(key)) && !v.isString())
    fail(join(where, QLatin1String(key)), QStringLiteral("must be a string"));
  return v.toString();
}

QString JsonReader::join(const QString& where, const QString& key) {
  return where.isEmpty() ? key : where + QLatin1Char('.') + key;
}

}  // namespace ps
