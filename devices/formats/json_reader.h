#pragma once
// The one strict reader of the JSON files (the preset catalog, experiment configurations):
// typed access in which the first problem wins and names its key path, and the parameter
// tables of experiment/param_schema.h read and written as loops.
#include <QJsonObject>
#include <QString>
#include <type_traits>
#include <variant>
#include <vector>

#include "experiment/param_schema.h"

namespace ps {

class JsonReader {
 public:
  explicit JsonReader(QString* error) : m_error(error) {}
  [[nodiscard]] bool ok() const { return m_error->isEmpty(); }
  void fail(const QString& where, const QString& why);

  // o itself: every key in `keys` must be there, those in `optional` may be, no other key may.
  QJsonObject object(const QJsonObject& o, const QString& where,
                     const std::vector<const char*>& keys,
                     const std::vector<const char*>& optional = {});
  // The object at o[key], checked as object() does; {} when it is missing (reported by the
  // caller's object()) or not an object.
  QJsonObject child(const QJsonObject& o, const char* key, const QString& where,
                    const std::vector<const char*>& keys,
                    const std::vector<const char*>& optional = {});
  // The value at o[key]; a missing key reads as 0 / false / "" (object() reports it).
  double number(const QJsonObject& o, const char* key, const QString& where);
  int integer(const QJsonObject& o, const char* key, const QString& where, int lo, int hi);
  bool boolean(const QJsonObject& o, const char* key, const QString& where);
  QString text(const QJsonObject& o, const char* key, const QString& where);
  static QString join(const QString& where, const QString& key);

 private:
  QString* m_error;
};

template <class S, std::size_t N>
std::vector<const char*> fieldKeys(const std::array<ParamField<S>, N>& fields) {
  std::vector<const char*> keys;
  for (const ParamField<S>& f : fields) keys.push_back(f.key);
  return keys;
}

// Reads the fields o holds into *out (a missing one keeps its value; object() reports it).
template <class S, std::size_t N>
void readFields(JsonReader& r, const QJsonObject& o, const QString& where,
                const std::array<ParamField<S>, N>& fields, S* out) {
  for (const ParamField<S>& f : fields) {
    if (!o.contains(QLatin1String(f.key))) continue;
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(out->*member)>;
          if constexpr (std::is_same_v<T, bool>)
            out->*member = r.boolean(o, f.key, where);
          else if constexpr (std::is_same_v<T, int>)
            out->*member = r.integer(o, f.key, where, static_cast<int>(f.range.min),
                                     static_cast<int>(f.range.max));
          else
            out->*member = r.number(o, f.key, where);
        },
        f.member);
  }
}

// The object at o[key], holding exactly the fields, read over `value`.
template <class S, std::size_t N>
S readFieldObject(JsonReader& r, const QJsonObject& o, const char* key, const QString& where,
                  const std::array<ParamField<S>, N>& fields, S value = {}) {
  readFields(r, r.child(o, key, where, fieldKeys(fields)),
             JsonReader::join(where, QLatin1String(key)), fields, &value);
  return value;
}

template <class S, std::size_t N>
QJsonObject fieldsJson(const S& s, const std::array<ParamField<S>, N>& fields, QJsonObject o = {}) {
  for (const ParamField<S>& f : fields)
    std::visit([&](auto member) { o[QLatin1String(f.key)] = s.*member; }, f.member);
  return o;
}

}  // namespace ps
