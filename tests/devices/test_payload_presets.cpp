// The payload mapping and the preset catalog of resources/presets.json: (22), Table III,
// Table IV and the payloads of Fig. 10/11, and the strict loader's refusals.
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

#include <cmath>
#include <limits>
#include <vector>
#include "test_support.h"

#include "devices/formats/presets.h"

using namespace ps;

namespace {
const std::vector<PayloadCalibrationPoint> kPoints{
    {100.0, 0.2, 1.2}, {200.0, 0.3, 1.0}, {400.0, 0.5, 0.8}};

QJsonObject builtinJson() {
  QFile file(":/presets/presets.json");
  if (!file.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(file.readAll()).object();
}

// Sets (or, for an undefined value, removes) the value at a '/'-separated path.
QJsonValue edited(const QJsonValue& node, QStringList path, const QJsonValue& value) {
  const QString key = path.takeFirst();
  if (node.isArray()) {
    QJsonArray array = node.toArray();
    const qsizetype i = key.toInt();
    if (!path.isEmpty())
      array[i] = edited(array.at(i), path, value);
    else if (value.isUndefined())
      array.removeAt(i);
    else
      array[i] = value;
    return array;
  }
  QJsonObject object = node.toObject();
  if (!path.isEmpty())
    object[key] = edited(object.value(key), path, value);
  else if (value.isUndefined())
    object.remove(key);
  else
    object[key] = value;
  return object;
}

QByteArray catalogWith(const QString& path, const QJsonValue& value) {
  const QJsonValue root = edited(builtinJson(), path.split('/'), value);
  return QJsonDocument(root.toObject()).toJson();
}
}  // namespace

class TestPayloadPresets : public QObject {
  Q_OBJECT

 private slots:
  void payloadEffectInterpolatesAndClamps_data() {
    QTest::addColumn<double>("payloadNm");
    QTest::addColumn<double>("gravityA");
    QTest::addColumn<double>("frictionScale");
    QTest::newRow("below the first point") << 50.0 << 0.2 << 1.2;
    QTest::newRow("on the first point") << 100.0 << 0.2 << 1.2;
    QTest::newRow("midway 100-200") << 150.0 << 0.25 << 1.1;
    QTest::newRow("on a middle point") << 200.0 << 0.3 << 1.0;
    QTest::newRow("a quarter 200-400") << 250.0 << 0.35 << 0.95;
    QTest::newRow("on the last point") << 400.0 << 0.5 << 0.8;
    QTest::newRow("above the last point") << 1000.0 << 0.5 << 0.8;
  }
  void payloadEffectInterpolatesAndClamps() {
    QFETCH(double, payloadNm);
    QFETCH(double, gravityA);
    QFETCH(double, frictionScale);
    QVERIFY(validatePayloadCalibration(kPoints).empty());
    const PayloadEffect e = payloadEffect(payloadNm, kPoints);
    PS_NEAR(e.gravityA, gravityA, 1e-12);
    PS_NEAR(e.frictionScale, frictionScale, 1e-12);
  }

  void validatePayloadCalibrationRejects_data() {
    QTest::addColumn<int>("which");
    QTest::addColumn<QString>("messagePart");
    QTest::newRow("empty") << 0 << "at least one";
    QTest::newRow("unsorted") << 1 << "sorted";
    QTest::newRow("duplicate payload") << 2 << "sorted";
    QTest::newRow("NaN gravity") << 3 << "finite";
    QTest::newRow("zero payload") << 4 << "payload > 0";
    QTest::newRow("zero friction scale") << 5 << "friction scale";
  }
  void validatePayloadCalibrationRejects() {
    QFETCH(int, which);
    QFETCH(QString, messagePart);
    std::vector<PayloadCalibrationPoint> points = kPoints;
    if (which == 0) points.clear();
    if (which == 1) std::swap(points[0], points[1]);
    if (which == 2) points[1].payloadNm = points[0].payloadNm;
    if (which == 3) points[2].gravityA = std::numeric_limits<double>::quiet_NaN();
    if (which == 4) points[0].payloadNm = 0.0;
    if (which == 5) points[1].frictionScale = 0.0;
    const QString why = QString::fromStdString(validatePayloadCalibration(points));
    QVERIFY2(why.contains(messagePart), qPrintable(why));
  }

  void builtinCatalogLoads() {
    const PresetLoadResult r = loadBuiltinPresets();
    QVERIFY2(r.error.isEmpty(), qPrintable(r.error));
    QVERIFY(r.catalog.plants.count("paper-rig") == 1);
    QVERIFY(r.catalog.plants.count("ideal-stribeck") == 1);
  }

  void paperRigFrictionIsEquation22() {
    const PresetCatalog c = loadBuiltinPresets().catalog;
    for (const char* name : {"paper-rig", "ideal-stribeck"}) {
      const FrictionParams& f = c.plants.at(name).plant.friction;
      QVERIFY(f.coulombA == 0.2709);
      QVERIFY(f.staticA == 0.3222);
      QVERIFY(f.viscousAPerDegS == 0.0702);
      QVERIFY(f.stribeckVelocityDegS == 0.1112);
      QVERIFY(f.stribeckExponent == 3.1972);
    }
    QVERIFY(c.plants.at("paper-rig").encoder.standstillStdDeg == 0.00029952);  // Table II
    QVERIFY(c.plants.at("paper-rig").encoder.noiseEnabled);
  }

  void idealStribeckHasNoExtraEffects() {
    const PresetCatalog c = loadBuiltinPresets().catalog;
    const PlantPreset& p = c.plants.at("ideal-stribeck");
    QVERIFY(p.plant.friction.dwellStaticForwardA == p.plant.friction.staticA);
    QVERIFY(p.plant.friction.dwellStaticBackwardA == p.plant.friction.staticA);
    QVERIFY(!p.plant.vibration.enabled);
    QVERIFY(!p.plant.frictionVariation.enabled);
    QVERIFY(!p.encoder.noiseEnabled);
  }

  void gainsAreTableIII() {
    const PresetCatalog c = loadBuiltinPresets().catalog;
    QVERIFY(c.gains.kp == 25.0 && c.gains.ki == 4.5 && c.gains.kd == 0.2);
    QVERIFY(c.cascade.position.kp == 30.0 && c.cascade.position.ki == 2.0 &&
            c.cascade.position.kd == 0.1);
    QVERIFY(c.cascade.velocity.kp == 0.5 && c.cascade.velocity.ki == 1.0 &&
            c.cascade.velocity.kd == 0.0);
  }

  void resetTuningsAreTableIV() {
    const PresetCatalog c = loadBuiltinPresets().catalog;
    QCOMPARE(c.resetTunings.size(), std::size_t(4));
    const double estimates[] = {0.2, 0.3, 0.4, 0.2};
    const double dwells[] = {0.05, 0.05, 0.05, 0.1};
    for (int t = 1; t <= 4; ++t) {
      const ResetParams& p = c.resetTunings.at(t);
      QVERIFY(p.staticFrictionEstimateA == estimates[t - 1]);
      QVERIFY(p.dwellTimeS == dwells[t - 1]);
      QVERIFY(p.staticFrictionEstimateA == resetTuning(t).staticFrictionEstimateA);
      QVERIFY(p.dwellTimeS == resetTuning(t).dwellTimeS);
    }
  }

  void payloadPresetsAreThoseOfFig10And11() {
    const PresetCatalog c = loadBuiltinPresets().catalog;
    QCOMPARE(c.payloads.size(), std::size_t(3));
    QVERIFY(c.payloads[0].payloadNm == 100.0);
    QVERIFY(c.payloads[1].payloadNm == 200.0);
    QVERIFY(c.payloads[2].payloadNm == 411.85);  // 70 kg at 0.6 m
    QCOMPARE(c.payloadNames.size(), c.payloads.size());
    // The nominal payload is the one the compensation 0.4186·cos θ was identified on.
    QVERIFY(payloadEffect(kNominalPayloadNm, c.payloads).gravityA == kGravityCompensationA);
  }

  void loaderRejectsBadCatalogs_data() {
    QTest::addColumn<QByteArray>("json");
    QTest::addColumn<QStringList>("messageParts");
    const QJsonValue missing(QJsonValue::Undefined);
    QTest::newRow("malformed JSON") << QByteArray("{\"plants\": {") << QStringList{"JSON"};
    QTest::newRow("not an object") << QByteArray("[1, 2]") << QStringList{"JSON object"};
    QTest::newRow("missing plants")
        << catalogWith("plants", missing) << QStringList{"presets.plants"};
    QTest::newRow("missing friction field")
        << catalogWith("plants/paper-rig/friction/coulomb_a", missing)
        << QStringList{"plants.paper-rig.friction.coulomb_a"};
    QTest::newRow("missing gain") << catalogWith("gains/pid/ki", missing)
                                  << QStringList{"gains.pid.ki"};
    QTest::newRow("string for a number")
        << catalogWith("gains/pid/kp", QJsonValue("25")) << QStringList{"gains.pid.kp", "number"};
    QTest::newRow("string for inertia")
        << catalogWith("plants/ideal-stribeck/inertia_a_per_deg_s2", QJsonValue("0.286"))
        << QStringList{"plants.ideal-stribeck.inertia_a_per_deg_s2"};
    QTest::newRow("number for a boolean")
        << catalogWith("plants/paper-rig/vibration/enabled", QJsonValue(1))
        << QStringList{"vibration.enabled"};
    QTest::newRow("missing payload field")
        << catalogWith("payloads/1/gravity_a", missing) << QStringList{"payloads.gravity_a"};
    QTest::newRow("missing reset tuning field")
        << catalogWith("reset_tunings/3/dwell_time_s", missing)
        << QStringList{"reset_tunings.dwell_time_s"};
    QTest::newRow("gains violate Assumption 1")
        << catalogWith("gains/pid", QJsonObject{{"kp", 1.0}, {"ki", 10.0}, {"kd", 0.1}})
        << QStringList{"gains.pid", "Assumption 1"};
    QTest::newRow("cascade violates Assumption 1")
        << catalogWith("gains/cascade_position/kd", QJsonValue(0.01))
        << QStringList{"cascade position loop", "Assumption 1"};
    QTest::newRow("F_s below F_c")
        << catalogWith("plants/paper-rig/friction/static_a", QJsonValue(0.2))
        << QStringList{"plants.paper-rig", "F_s"};
    QTest::newRow("encoder std outside the ±1 count model")
        << catalogWith("plants/paper-rig/encoder/standstill_std_deg", QJsonValue(0.001))
        << QStringList{"plants.paper-rig", "encoder"};
    QTest::newRow("reset dwell below one period")
        << catalogWith("reset_tunings/0/dwell_time_s", QJsonValue(0.001))
        << QStringList{"reset_tunings", "dwell time"};
    QTest::newRow("reset tuning number out of 1..4")
        << catalogWith("reset_tunings/2/tuning", QJsonValue(7)) << QStringList{"reset_tunings"};
    QTest::newRow("missing reset tunings")
        << catalogWith("reset_tunings", missing) << QStringList{"reset_tunings"};
    QTest::newRow("unsorted payloads") << catalogWith("payloads/0/payload_nm", QJsonValue(300.0))
                                       << QStringList{"payloads", "sorted"};
  }
  void loaderRejectsBadCatalogs() {
    QFETCH(QByteArray, json);
    QFETCH(QStringList, messageParts);
    QVERIFY(!builtinJson().isEmpty());
    const PresetLoadResult r = loadPresetsFromJson(json);
    QVERIFY(!r.error.isEmpty());
    for (const QString& part : messageParts) QVERIFY2(r.error.contains(part), qPrintable(r.error));
  }

  void loaderAcceptsTheBuiltinTextUnchanged() {
    const PresetLoadResult r = loadPresetsFromJson(QJsonDocument(builtinJson()).toJson());
    QVERIFY2(r.error.isEmpty(), qPrintable(r.error));
  }
};

QTEST_GUILESS_MAIN(TestPayloadPresets)
#include "test_payload_presets.moc"
