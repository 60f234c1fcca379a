#include "devices/formats/csv_read.h"

#include <QFile>
#include <QHash>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>

#include <string>
#include <variant>

#include "experiment/param_schema.h"

namespace ps {

namespace {

constexpr int kSampleColumns = 9;

// Splits one line into RFC 4180 fields: quoted fields may hold commas and doubled quotes; a
// quote elsewhere, text after a closing quote or an unterminated quote is an error.
QString splitFields(QByteArrayView line, std::vector<QByteArray>* fields) {
  fields->clear();
  qsizetype i = 0;
  const qsizetype n = line.size();
  while (true) {
    QByteArray field;
    if (i < n && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= n) return QStringLiteral("unterminated quoted field");
        if (line[i] == '"') {
          if (i + 1 < n && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += line[i++];
      }
      if (i < n && line[i] != ',') return QStringLiteral("text after a closing quote");
    } else {
      const qsizetype start = i;
      while (i < n && line[i] != ',') {
        if (line[i] == '"') return QStringLiteral("quote inside an unquoted field");
        ++i;
      }
      field = line.sliced(start, i - start).toByteArray();
    }
    fields->push_back(std::move(field));
    if (i >= n) return {};
    ++i;  // the comma; a trailing comma makes one more (empty) field
    if (i == n) {
      fields->emplace_back();
      return {};
    }
  }
}

bool parseDouble(const QByteArray& text, double* out) {
  bool ok = false;
  *out = text.toDouble(&ok);
  return ok;
}

QStringList expectedColumns() { return QString::fromLatin1(kCsvColumns).split(QLatin1Char(',')); }

// Applies header values to a scenario; the first malformed value is kept in `error`.
class HeaderApplier {
 public:
  HeaderApplier(const QHash<QString, QString>& values, QString* error)
      : m_values(values), m_error(error) {}
  [[nodiscard]] const QString& failedKey() const { return m_failedKey; }

  void value(const char* key, double* out) {
    const auto it = m_values.find(QLatin1String(key));
    if (it == m_values.end()) return;
    bool ok = false;
    const double v = it->toDouble(&ok);
    if (!ok || !std::isfinite(v)) return fail(key, QStringLiteral("a finite number"), *it);
    *out = v;
  }
  void value(const char* key, int* out) {
    const auto it = m_values.find(QLatin1String(key));
    if (it == m_values.end()) return;
    bool ok = false;
    const int v = it->toInt(&ok);
    if (!ok) return fail(key, QStringLiteral("an integer"), *it);
    *out = v;
  }
  void value(const char* key, bool* out) {
    const auto it = m_values.find(QLatin1String(key));
    if (it == m_values.end()) return;
    if (*it == QLatin1String("true"))
      *out = true;
    else if (*it == QLatin1String("false"))
      *out = false;
    else
      fail(key, QStringLiteral("true or false"), *it);
  }
  // A parameter table's fields, keyed prefix + key.
  template <class S, std::size_t N>
  void values(const char* prefix, const std::array<ParamField<S>, N>& fields, S* out) {
    for (const ParamField<S>& f : fields) {
      const std::string key = std::string(prefix) + f.key;
      std::visit([&](auto member) { value(key.c_str(), &(out->*member)); }, f.member);
    }
  }
  void custom(const char* key, const QString& expected,
              const std::function<bool(const QString&)>& apply) {
    const auto it = m_values.find(QLatin1String(key));
    if (it != m_values.end() && !apply(*it)) fail(key, expected, *it);
  }
  void fail(const char* key, const QString& expected, const QString& got) {
    if (!m_error->isEmpty()) return;
    m_failedKey = QLatin1String(key);
    *m_error = QStringLiteral("header %1: expected %2, got '%3'").arg(m_failedKey, expected, got);
  }

 private:
  const QHash<QString, QString>& m_values;
  QString* m_error;
  QString m_failedKey;
};

QHash<QString, QString> headerMap(const CsvHeader& header) {
  QHash<QString, QString> values;
  for (const auto& [key, value] : header) values.insert(key, value);
  return values;
}

void applyController(HeaderApplier& h, const QHash<QString, QString>& values, Scenario* s) {
  ControllerSpec& c = s->controller;
  h.custom("controller",
           QStringLiteral("pid, cascade, reset, switching, switching-exact or switching-plus"),
           [&](const QString& v) {
             const auto kind = controllerFromName(v.toStdString());
             if (kind) c.kind = *kind;
             return kind.has_value();
           });
  h.custom("tuning", QStringLiteral("none, custom or 1..4"), [&](const QString& v) {
    if (v == QLatin1String("none") || v == QLatin1String("custom")) {
      c.resetTuning = 0;
      return true;
    }
    bool ok = false;
    c.resetTuning = v.toInt(&ok);
    return ok && c.resetTuning >= 1 && c.resetTuning <= 4;
  });
  if (!values.contains(QStringLiteral("tuning")) && c.kind != ControllerKind::kReset)
    c.resetTuning = 0;
  h.values("", kGainFields, c.kind == ControllerKind::kCascade ? &c.cascade.position : &c.gains);
  h.values(kCascadeVelocityPrefix, kGainFields, &c.cascade.velocity);
  h.value("cascade_velocity_command_limit_deg_s", &c.cascade.velocityCommandLimitDegS);
  h.values(kResetPrefix, kResetFields, &c.reset);
  h.values(kPidOptionsPrefix, kPidOptionFields, &c.pidOptions);
}

void applyPlant(HeaderApplier& h, Scenario* s) {
  PlantParams& p = s->plant;
  h.custom("plant_preset", QStringLiteral("a preset name"), [&](const QString& v) {
    s->plantPreset = v.toStdString();
    return !v.isEmpty();
  });
  h.values("", kPlantLoadFields, &p);
  h.values("", kPlantFields, &p);
  h.values(kFrictionPrefix, kFrictionFields, &p.friction);
  h.values(kVibrationPrefix, kVibrationFields, &p.vibration);
  h.values(kFrictionVariationPrefix, kFrictionVariationFields, &p.frictionVariation);
  h.values(kEncoderPrefix, kEncoderFields, &s->encoder);
}

void applyRun(HeaderApplier& h, Scenario* s) {
  h.values("", kScenarioFields, s);
  h.values("", kInitialFields, s);
  h.custom("phi0_a", QStringLiteral("default or a finite number"), [&](const QString& v) {
    if (v == QLatin1String("default")) {
      s->phi0A.reset();
      return true;
    }
    bool ok = false;
    const double phi = v.toDouble(&ok);
    if (ok && std::isfinite(phi)) s->phi0A = phi;
    return ok && std::isfinite(phi);
  });
  h.custom("seed", QStringLiteral("a non-negative integer"), [&](const QString& v) {
    bool ok = false;
    s->seed = v.toULongLong(&ok);
    return ok;
  });
  h.custom("sample_time_s", QStringLiteral("0.01 (T_s)"), [](const QString& v) {
    bool ok = false;
    return v.toDouble(&ok) == kSampleTimeS && ok;
  });
}

struct HeaderLine {
  QString error;
  QString key;
  QString value;
};

HeaderLine parseHeaderLine(QByteArrayView line) {
  // "# key: value"; the value is one CSV field.
  if (!line.startsWith("# ")) return {QStringLiteral("header line must start with '# '"), {}, {}};
  const qsizetype colon = line.indexOf(':');
  if (colon < 0) return {QStringLiteral("header line has no ':'"), {}, {}};
  const QByteArrayView key = line.sliced(2, colon - 2);
  if (key.isEmpty()) return {QStringLiteral("header line has an empty key"), {}, {}};
  for (char c : key)
    if (!(std::islower(static_cast<unsigned char>(c)) ||
          std::isdigit(static_cast<unsigned char>(c)) || c == '_'))
      return {
          QStringLiteral("header key '%1' is not [a-z0-9_]").arg(QString::fromUtf8(key)), {}, {}};
  QByteArrayView rest = line.sliced(colon + 1);
  if (rest.startsWith(' ')) rest = rest.sliced(1);
  std::vector<QByteArray> fields;
  if (rest.startsWith('"')) {
    if (QString why = splitFields(rest, &fields); !why.isEmpty() || fields.size() != 1)
      return {QStringLiteral("header value: ") +
                  (why.isEmpty() ? QStringLiteral("not one field") : why),
              {},
              {}};
  } else {
    fields.push_back(rest.toByteArray());
  }
  return {{}, QString::fromUtf8(key), QString::fromUtf8(fields.front())};
}

Metrics recompute(const std::vector<Sample>& samples, const Scenario& s,
                  const QHash<QString, QString>& values) {
  const double lastEndS = samples.back().tS + kSampleTimeS;
  const bool hasDuration = values.contains(QStringLiteral("duration_s"));
  // A file cut short (a crashed live log) is judged over what it holds.
  const double durationS = hasDuration && lastEndS >= s.durationS - 1e-6 ? s.durationS : lastEndS;
  MetricsAccumulator metrics(durationS);
  int mode = 1;
  for (const Sample& x : samples) {
    const int jumps = x.mode != mode ? 1 : 0;
    mode = x.mode;
    metrics.add(x, driveCurrentA(x.currentA, s.compensationA, x.thetaMeasDeg), jumps);
  }
  Metrics m = metrics.finish();
  bool ok = false;
  const int headerJumps = values.value(QStringLiteral("jumps")).toInt(&ok);
  if (ok && headerJumps >= 0) m.jumps = headerJumps;
  return m;
}

// The scenario of a header; on error, *failedKey names the key.
QString applyHeader(const CsvHeader& header, Scenario* out, QString* failedKey) {
  const QHash<QString, QString> values = headerMap(header);
  QString error;
  HeaderApplier h(values, &error);
  Scenario s;
  applyController(h, values, &s);
  applyPlant(h, &s);
  applyRun(h, &s);
  *failedKey = h.failedKey();
  if (error.isEmpty()) *out = std::move(s);
  return error;
}

qsizetype headerLineOf(const std::vector<std::pair<QString, qsizetype>>& lines,
                       const QString& key) {
  for (const auto& [k, line] : lines)
    if (k == key) return line;
  return 1;
}

}  // namespace

std::optional<QString> CsvReadResult::value(const QString& key) const {
  for (const auto& [k, v] : header)
    if (k == key) return v;
  return std::nullopt;
}

QString scenarioFromCsvHeader(const CsvHeader& header, Scenario* out) {
  QString failedKey;
  return applyHeader(header, out, &failedKey);
}

CsvReadResult parseRunCsv(const QByteArray& bytes, const QString& name) {
  const QString prefix = name.isEmpty() ? QString() : name + QLatin1Char(' ');
  auto failAt = [&](qsizetype lineNo, const QString& why) {
    CsvReadResult r;
    r.error = prefix + QStringLiteral("line %1: %2").arg(lineNo).arg(why);
    return r;
  };
  CsvReadResult result;
  const QStringList columns = expectedColumns();
  qsizetype fieldCount = -1;  // set by the column row
  std::vector<QByteArray> fields;
  std::vector<std::pair<QString, qsizetype>> headerLines;  // key, line number
  qsizetype lineNo = 0;
  bool trueAngleUnknown = false;
  qsizetype pos = 0;
  while (pos < bytes.size()) {
    ++lineNo;
    qsizetype end = bytes.indexOf('\n', pos);
    const bool unterminated = end < 0;
    const qsizetype next = end < 0 ? bytes.size() : end + 1;
    if (end < 0) end = bytes.size();
    QByteArrayView line(bytes.constData() + pos, end - pos);
    pos = next;
    if (line.endsWith('\r')) line.chop(1);
    if (line.isEmpty()) {
      if (pos >= bytes.size()) break;  // a final line break
      return failAt(lineNo, QStringLiteral("empty line"));
    }
    if (fieldCount < 0) {
      if (line.startsWith('#')) {
        HeaderLine h = parseHeaderLine(line);
        if (!h.error.isEmpty()) return failAt(lineNo, h.error);
        headerLines.emplace_back(h.key, lineNo);
        result.header.emplace_back(std::move(h.key), std::move(h.value));
        continue;
      }
      if (QString why = splitFields(line, &fields); !why.isEmpty()) return failAt(lineNo, why);
      if (std::all_of(fields.begin(), fields.end(), [](const QByteArray& f) {
            bool ok = false;
            f.toDouble(&ok);
            return ok;
          }))
        return failAt(
            lineNo,
            QStringLiteral("missing column row (expected %1)").arg(QLatin1String(kCsvColumns)));
      for (int c = 0; c < kSampleColumns; ++c) {
        const QString got =
            c < static_cast<int>(fields.size()) ? QString::fromUtf8(fields[size_t(c)]) : QString();
        if (got != columns[c])
          return failAt(lineNo, QStringLiteral("column %1 is '%2', expected '%3' (columns: %4)")
                                    .arg(c + 1)
                                    .arg(got, columns[c], QLatin1String(kCsvColumns)));
      }
      fieldCount = static_cast<qsizetype>(fields.size());
      // A real rig does not know the shaft's true angle: its logs write theta_true_deg = nan.
      trueAngleUnknown =
          std::any_of(result.header.begin(), result.header.end(), [](const auto& kv) {
            return kv.first == QLatin1String("rig") && kv.second == QLatin1String("serial");
          });
      continue;
    }
    if (line.startsWith("# ")) {  // an event among the rows
      if (!unterminated) result.events.push_back(QString::fromUtf8(line.sliced(2)));
      continue;
    }
    double v[kSampleColumns - 1];
    int mode = 0;
    // One data row into v and mode; why it is malformed, or empty.
    auto parseRow = [&]() -> QString {
      if (QString why = splitFields(line, &fields); !why.isEmpty()) return why;
      if (static_cast<qsizetype>(fields.size()) != fieldCount)
        return QStringLiteral("%1 fields, expected %2").arg(fields.size()).arg(fieldCount);
      for (int c = 0; c < kSampleColumns - 1; ++c) {
        const QByteArray& f = fields[size_t(c)];
        if (!parseDouble(f, &v[c]))
          return QStringLiteral("%1 = '%2' is not a number").arg(columns[c], QString::fromUtf8(f));
        if (!std::isfinite(v[c]) && !(c == 1 && trueAngleUnknown && std::isnan(v[c])))
          return QStringLiteral("%1 = '%2' is not finite").arg(columns[c], QString::fromUtf8(f));
      }
      bool ok = false;
      mode = fields[kSampleColumns - 1].toInt(&ok);
      if (!ok)
        return QStringLiteral("s = '%1' is not an integer")
            .arg(QString::fromUtf8(fields[kSampleColumns - 1]));
      return {};
    };
    if (QString why = parseRow(); !why.isEmpty()) {
      // The last line, without its line end and malformed: a live log cut by a kill in the
      // middle of a write. Tolerated (and reported), every complete row before it kept.
      if (unterminated) {
        result.tornLastLine = true;
        break;
      }
      return failAt(lineNo, why);
    }
    if (!result.samples.empty() && !(v[0] > result.samples.back().tS))
      return failAt(lineNo, QStringLiteral("t_s = %1 does not increase (previous %2)")
                                .arg(csvNumber(v[0]), csvNumber(result.samples.back().tS)));
    result.samples.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], mode});
  }
  if (fieldCount < 0) return failAt(lineNo + 1, QStringLiteral("missing column row (end of file)"));
  if (result.samples.empty()) return failAt(lineNo + 1, QStringLiteral("no data rows"));

  QString failedKey;
  if (QString why = applyHeader(result.header, &result.scenario, &failedKey); !why.isEmpty())
    return failAt(headerLineOf(headerLines, failedKey), why);
  const QHash<QString, QString> values = headerMap(result.header);
  result.metrics = recompute(result.samples, result.scenario, values);
  return result;
}

CsvReadResult readRunCsv(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    CsvReadResult r;
    r.error = QStringLiteral("cannot read ") + path + QStringLiteral(": ") + file.errorString();
    return r;
  }
  return parseRunCsv(file.readAll(), path);
}

}  // namespace ps
