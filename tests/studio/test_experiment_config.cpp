// Experiment configuration files (app/studio/experiment_config.h): an exact JSON round trip of
// SessionSettings, and one clear error per malformed file with nothing applied.
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

#include "studio/experiment_config.h"
#include "test_support.h"

namespace {

ps::SessionSettings unusualSettings() {
  ps::SessionSettings s;
  ps::Scenario& sc = s.scenario;
  sc.controller.kind = ps::ControllerKind::kReset;
  sc.controller.gains = {26.5, 4.25, 0.35};
  sc.controller.cascade.position = {31.0, 2.5, 0.125};
  sc.controller.cascade.velocity = {0.55, 1.1, 0.01};
  sc.controller.cascade.velocityCommandLimitDegS = 0.9;
  sc.controller.reset = {0.35, 0.075};
  sc.controller.resetTuning = 0;
  sc.controller.pidOptions = {true, 1.5};
  sc.plantPreset = "ideal-stribeck";
  sc.plant.inertiaAPerDegS2 = 0.29;
  sc.plant.gravityA = 0.41;
  sc.plant.frictionScale = 1.1;
  sc.plant.friction.coulombA = 0.27;
  sc.plant.friction.staticA = 0.33;
  sc.plant.friction.viscousAPerDegS = 0.071;
  sc.plant.friction.stribeckVelocityDegS = 0.12;
  sc.plant.friction.stribeckExponent = 3.0;
  sc.plant.friction.dwellStaticForwardA = 0.43;
  sc.plant.friction.dwellStaticBackwardA = 0.37;
  sc.plant.friction.dwellTimeConstantS = 1.5;
  sc.plant.velocityLimitDegS = 1.0;
  sc.plant.vibration = {true, 0.015, 1.0};
  sc.plant.frictionVariation = {true, 0.03, 20.0};
  sc.plant.substepsPerSample = 12;
  sc.encoder.noiseEnabled = false;
  sc.encoder.standstillStdDeg = 0.0003;
  sc.encoder.offsetDeg = 0.0001;
  sc.encoder.flickerHoldS = 0.2;
  sc.payloadNm = 200.0;
  sc.compensationA = 0.4;
  sc.theta0Deg = -0.02;
  sc.omega0DegS = 0.01;
  sc.phi0A = -0.3;
  sc.setpointDeg = 1.5;
  sc.durationS = 75.5;
  sc.seed = 123456789;
  s.limits = {-5.0, 12.5};
  s.runDurationS = 42.0;
  s.pacing = ps::Pacing::kTimes10;
  s.busyWaitMs = 0.0;
  return s;
}

// Sets (or, with an undefined value, removes) the value at a dotted path.
void setPath(QJsonObject& o, const QStringList& path, const QJsonValue& value) {
  if (path.size() == 1) {
    if (value.isUndefined())
      o.remove(path.front());
    else
      o[path.front()] = value;
    return;
  }
  QJsonObject child = o[path.front()].toObject();
  setPath(child, path.mid(1), value);
  o[path.front()] = child;
}

}  // namespace

class TestExperimentConfig : public QObject {
  Q_OBJECT

 private slots:
  void roundTripKeepsEverySetting() {
    const ps::SessionSettings in = unusualSettings();
    QTemporaryDir dir;
    const QString path = dir.filePath("experiment.json");
    QCOMPARE(ps::saveExperimentConfig(path, in), QString());
    const ps::ExperimentConfigResult out = ps::loadExperimentConfig(path);
    QVERIFY2(out.ok(), qPrintable(out.error));
    const ps::Scenario& a = out.settings.scenario;
    const ps::Scenario& b = in.scenario;
    QCOMPARE(a.controller.kind, b.controller.kind);
    QCOMPARE(a.controller.gains.kd, b.controller.gains.kd);
    QCOMPARE(a.controller.cascade.velocity.kd, b.controller.cascade.velocity.kd);
    QCOMPARE(a.controller.cascade.velocityCommandLimitDegS,
             b.controller.cascade.velocityCommandLimitDegS);
    QCOMPARE(a.controller.reset.dwellTimeS, b.controller.reset.dwellTimeS);
    QCOMPARE(a.controller.resetTuning, 0);
    QCOMPARE(a.controller.pidOptions.antiWindup, true);
    QCOMPARE(a.controller.pidOptions.currentLimitA, 1.5);
    QCOMPARE(a.plantPreset, b.plantPreset);
    QCOMPARE(a.plant.friction.dwellStaticBackwardA, b.plant.friction.dwellStaticBackwardA);
    QCOMPARE(a.plant.frictionVariation.correlationTimeS, 20.0);
    QCOMPARE(a.plant.substepsPerSample, 12);
    QCOMPARE(a.encoder.noiseEnabled, false);
    QCOMPARE(a.encoder.flickerHoldS, 0.2);
    QCOMPARE(a.payloadNm, 200.0);
    QCOMPARE(a.phi0A.value_or(0.0), -0.3);
    QCOMPARE(a.setpointDeg, 1.5);
    QCOMPARE(a.seed, std::uint64_t(123456789));
    QCOMPARE(out.settings.limits.minDeg, -5.0);
    QCOMPARE(out.settings.limits.maxDeg, 12.5);
    QCOMPARE(out.settings.runDurationS, 42.0);
    QCOMPARE(out.settings.pacing, ps::Pacing::kTimes10);
    QCOMPARE(out.settings.busyWaitMs, 0.0);
    // Everything else too: the JSON of what came back is the JSON that went in.
    QCOMPARE(ps::experimentConfigToJson(out.settings), ps::experimentConfigToJson(in));
  }

  void defaultsRoundTrip() {
    const ps::SessionSettings in;
    const ps::ExperimentConfigResult out =
        ps::experimentConfigFromJson(ps::experimentConfigToJson(in));
    QVERIFY2(out.ok(), qPrintable(out.error));
    QVERIFY(!out.settings.scenario.phi0A);
    QCOMPARE(ps::experimentConfigToJson(out.settings), ps::experimentConfigToJson(in));
  }

  // Configurations saved before the busy-wait setting existed load with the default.
  void configWithoutBusyWaitLoadsTheDefault() {
    ps::SessionSettings in;
    in.busyWaitMs = 0.0;
    QJsonObject root = QJsonDocument::fromJson(ps::experimentConfigToJson(in)).object();
    QVERIFY(root.contains("busy_wait_ms"));
    root.remove("busy_wait_ms");
    const ps::ExperimentConfigResult out =
        ps::experimentConfigFromJson(QJsonDocument(root).toJson());
    QVERIFY2(out.ok(), qPrintable(out.error));
    QCOMPARE(out.settings.busyWaitMs, ps::kDefaultBusyWaitMs);
  }

  void hugeSeedIsWrittenAsText() {
    ps::SessionSettings in;
    in.scenario.seed = 18446744073709551557ull;
    const QByteArray json = ps::experimentConfigToJson(in);
    QVERIFY(json.contains("\"18446744073709551557\""));
    const ps::ExperimentConfigResult out = ps::experimentConfigFromJson(json);
    QVERIFY2(out.ok(), qPrintable(out.error));
    QCOMPARE(out.settings.scenario.seed, in.scenario.seed);
  }

  void malformedConfigIsRefused_data() {
    QTest::addColumn<QString>("path");
    QTest::addColumn<QJsonValue>("value");  // undefined: remove the key
    QTest::addColumn<QString>("expected");
    QTest::newRow("unknown controller")
        << "controller.kind" << QJsonValue("fuzzy")
        << "controller.kind: unknown controller 'fuzzy' (expected pid, cascade";
    QTest::newRow("gain as text") << "controller.gains.kp" << QJsonValue("25")
                                  << "controller.gains.kp: must be a finite number";
    QTest::newRow("gain null (NaN)")
        << "controller.gains.kd" << QJsonValue() << "controller.gains.kd: must be a finite number";
    QTest::newRow("Assumption 1") << "controller.gains.kd" << QJsonValue(0.1)
                                  << "controller.gains: Assumption 1 needs k_p*k_d > k_i";
    QTest::newRow("negative kp") << "controller.gains.kp" << QJsonValue(-1.0)
                                 << "controller.gains: k_p must be > 0";
    QTest::newRow("cascade gains")
        << "controller.cascade.velocity.kp" << QJsonValue(0.0) << "controller.cascade: ";
    QTest::newRow("reset tuning") << "controller.reset_tuning" << QJsonValue(5)
                                  << "controller.reset_tuning: must be an integer 0..4";
    QTest::newRow("bool as number") << "encoder.noise_enabled" << QJsonValue(1)
                                    << "encoder.noise_enabled: must be true or false";
    QTest::newRow("object as number")
        << "plant.friction" << QJsonValue(0.3) << "plant.friction: must be an object";
    QTest::newRow("unknown key") << "plant.frictoin_scale" << QJsonValue(1.0)
                                 << "plant.frictoin_scale: unknown key";
    QTest::newRow("missing key") << "limits.max_deg" << QJsonValue(QJsonValue::Undefined)
                                 << "limits.max_deg: missing";
    QTest::newRow("limits min >= max") << "limits.min_deg" << QJsonValue(10.0)
                                       << "limits: min_deg must be < max_deg (got 10 ≥ 10)";
    QTest::newRow("setpoint outside limits")
        << "setpoint_deg" << QJsonValue(11.0) << "setpoint_deg: 11 is outside the soft limits";
    QTest::newRow("unknown plant preset") << "plant.preset" << QJsonValue("moon-rig")
                                          << "plant.preset: unknown plant preset 'moon-rig'";
    QTest::newRow("physically impossible plant")
        << "plant.inertia_a_per_deg_s2" << QJsonValue(-1.0) << "scenario: ";
    QTest::newRow("negative seed") << "seed" << QJsonValue(-3) << "seed: must be a non-negative";
    QTest::newRow("fractional seed")
        << "seed" << QJsonValue(2.5) << "seed: must be a non-negative integer";
    QTest::newRow("unknown pacing")
        << "pacing" << QJsonValue("warp") << "pacing: unknown pacing 'warp'";
    QTest::newRow("run duration") << "run_duration_s" << QJsonValue(0.0)
                                  << "run_duration_s: must be 0.01 .. 3600 s";
    QTest::newRow("busy-wait beyond half a period")
        << "busy_wait_ms" << QJsonValue(6.0)
        << "settings: the busy-wait before each deadline must be between 0 and 5 ms";
    QTest::newRow("negative busy-wait")
        << "busy_wait_ms" << QJsonValue(-0.5) << "settings: the busy-wait before each deadline";
    QTest::newRow("busy-wait as text")
        << "busy_wait_ms" << QJsonValue("1.5") << "busy_wait_ms: must be a finite number";
    QTest::newRow("other version")
        << "version" << QJsonValue(2) << "version: 2 is not supported (expected 1)";
    QTest::newRow("other format") << "format" << QJsonValue("presets")
                                  << "format: not a Positioner Studio experiment";
  }
  void malformedConfigIsRefused() {
    QFETCH(QString, path);
    QFETCH(QJsonValue, value);
    QFETCH(QString, expected);
    QJsonObject root = QJsonDocument::fromJson(ps::experimentConfigToJson({})).object();
    setPath(root, path.split(QLatin1Char('.')), value);
    const ps::ExperimentConfigResult out =
        ps::experimentConfigFromJson(QJsonDocument(root).toJson());
    QVERIFY(!out.ok());
    QVERIFY2(out.error.startsWith(expected), qPrintable(out.error));
    QVERIFY(!out.error.contains(QLatin1Char('\n')));
    // Nothing applied: what comes back is the defaults, not a half-read file.
    QCOMPARE(ps::experimentConfigToJson(out.settings), ps::experimentConfigToJson({}));
  }

  void notJsonIsRefused_data() {
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<QString>("expected");
    QTest::newRow("garbage") << QByteArray("controller = pid") << "not valid JSON at offset";
    QTest::newRow("NaN literal") << QByteArray("{\"seed\": NaN}") << "not valid JSON at offset";
    QTest::newRow("array") << QByteArray("[1, 2]") << "not a JSON object";
    QTest::newRow("empty") << QByteArray() << "not valid JSON";
  }
  void notJsonIsRefused() {
    QFETCH(QByteArray, text);
    QFETCH(QString, expected);
    const ps::ExperimentConfigResult out = ps::experimentConfigFromJson(text);
    QVERIFY2(out.error.startsWith(expected), qPrintable(out.error));
  }

  void overflowingNumberIsRefused() {
    QByteArray json = ps::experimentConfigToJson({});
    const qsizetype at = json.indexOf("\"payload_nm\": ") + 14;
    json.replace(at, json.indexOf(',', at) - at, "1e999");
    const ps::ExperimentConfigResult out = ps::experimentConfigFromJson(json);
    QVERIFY(!out.ok());
    QVERIFY2(out.error.contains("payload_nm: must be a finite number") ||
                 out.error.startsWith("not valid JSON"),
             qPrintable(out.error));
  }

  void loadNamesTheFile() {
    QTemporaryDir dir;
    const QString path = dir.filePath("bad.json");
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write("{}");
    file.close();
    const ps::ExperimentConfigResult out = ps::loadExperimentConfig(path);
    QVERIFY2(out.error.startsWith(path + ": format:"), qPrintable(out.error));
    QVERIFY(ps::loadExperimentConfig(dir.filePath("none.json")).error.startsWith("cannot read"));
  }

  void failedSaveLeavesNoFile() {
    QTemporaryDir dir;
    const QString path = dir.filePath("missing-folder/experiment.json");
    QVERIFY(ps::saveExperimentConfig(path, {}).startsWith("cannot write"));
    QVERIFY(!QFile::exists(path));
  }
};

QTEST_MAIN(TestExperimentConfig)
#include "test_experiment_config.moc"
