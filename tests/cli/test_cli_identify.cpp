// positioner-cli identify end to end (the real binary, through QProcess): the JSON shape, the
// CSV folder, the refusals of bad input (exit 2, nothing written) and of data the fit cannot
// use (exit 1).
#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "process_support.h"
#include "test_support.h"

namespace {

using CliResult = ps::test::ProcessResult;
using ps::test::csvLines;
using ps::test::isFiniteNumber;

CliResult cli(const QStringList& args) {
  return ps::test::runProcess(QStringLiteral(POSITIONER_CLI), QStringList{"identify"} + args,
                              120000);
}

// Twelve points, four below v_s per direction: a quick sweep the fit accepts on the drift-free
// ideal-stribeck preset (on paper-rig the friction drift leaves delta undetermined from so few).
const QString kShortList = "0.03,-0.03,0.05,-0.05,0.08,-0.08,0.12,-0.12,0.2,-0.2,0.5,-0.5";

}  // namespace

class TestCliIdentify : public QObject {
  Q_OBJECT

 private slots:
  void jsonHasTheDocumentedShape() {
    const CliResult r = cli({"--json"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.err.isEmpty());
    // "parameters" then "residual_rms_a" lead, parameters in the order of (22).
    QVERIFY2(r.out.startsWith(R"({"parameters":{"k_g":{"value":)"), qPrintable(r.out.left(80)));
    QVERIFY(r.out.indexOf(R"("residual_rms_a":)") < r.out.indexOf(R"("rig":)"));
    QJsonParseError error;
    const QJsonObject root = QJsonDocument::fromJson(r.out.toUtf8(), &error).object();
    QCOMPARE(error.error, QJsonParseError::NoError);
    const QString shape = ps::test::identificationShapeProblem(root);
    QVERIFY2(shape.isEmpty(), qPrintable(shape));
    const QJsonObject parameters = root.value("parameters").toObject();
    QCOMPARE(root.value("points").toArray().size(), 36);
    for (const QJsonValue& p : root.value("points").toArray())
      QCOMPARE(p.toObject().value("attempts").toInt(), 1);  // nothing saturates on the sim rig
    // The paper rig's gravity and static friction, (22).
    PS_NEAR(parameters.value("k_g").toObject().value("value").toDouble(), 0.4186, 0.05 * 0.4186);
    PS_NEAR(parameters.value("F_s").toObject().value("value").toDouble(), 0.3222, 0.05 * 0.3222);
  }

  void tableByDefault() {
    const CliResult r = cli({"--plant", "ideal-stribeck", "--velocities", kShortList});
    QCOMPARE(r.exitCode, 0);
    for (const char* text : {"k_g", "F_c", "F_s", "F_v", "v_s", "delta", "residual RMS"})
      QVERIFY2(r.out.contains(QLatin1String(text)), text);
  }

  void csvFolderHoldsEveryPointAndASummary() {
    QTemporaryDir tmp;
    const QString dir = tmp.filePath("out");
    const CliResult r = cli(
        {"--plant", "ideal-stribeck", "--velocities", kShortList, "--csv-dir", dir, "--seed", "4"});
    QCOMPARE(r.exitCode, 0);
    const QStringList files = QDir(dir).entryList(QDir::Files, QDir::Name);
    QCOMPARE(files.size(), 13);
    QCOMPARE(files.first(), QString("point-01.csv"));
    QCOMPARE(files.last(), QString("summary.csv"));
    const QStringList point = csvLines(QDir(dir).filePath("point-02.csv"));
    for (const char* key : {"# app: ", "# plant_preset: ideal-stribeck", "# seed: 4",
                            "# gravity_a: ", "# friction_static_a: ", "# velocity_pid_kp: ",
                            "# sweep_settle_s: ", "# omega_target_deg_s: -0.03", "# window_s: ",
                            "# sweep_saturation_repeats: 2", "# attempts: 1", "# discarded_s: 0"})
      QVERIFY2(point.filter(QLatin1String(key)).size() == 1, key);
    const qsizetype columns = point.indexOf("t_s,theta_meas_deg,omega_meas_deg_s,u_a");
    QVERIFY(columns > 0);
    QVERIFY(point.size() - columns - 1 > 1000);  // settle + window at 100 Hz
    QCOMPARE(point[columns + 1].split(',').size(), 4);
    const QStringList summary = csvLines(QDir(dir).filePath("summary.csv"));
    QCOMPARE(summary.filter("# fit_ok: true").size(), 1);
    QCOMPARE(summary.filter("# k_g_ci95_low: ").size(), 1);
    const qsizetype header = summary.indexOf(QRegularExpression("^point,omega_target_deg_s,.*"));
    QVERIFY(header > 0);
    QCOMPARE(summary.size() - header - 1, 12);
  }

  void badInputIsRefused_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("reason");
    QTest::newRow("unknown preset") << QStringList{"--plant", "nope"} << "unknown plant preset";
    QTest::newRow("non-numeric list") << QStringList{"--velocities", "0.1,abc,-0.1"} << "abc";
    QTest::newRow("empty list") << QStringList{"--velocities", ""} << "needs a list";
    QTest::newRow("empty entry") << QStringList{"--velocities", "0.1,,-0.1"} << "empty entry";
    QTest::newRow("zero velocity") << QStringList{"--velocities", "0.1,0,-0.1"} << "zero";
    QTest::newRow("beyond the limit")
        << QStringList{"--velocities", "1.2,-0.1"} << "velocity limit";
    QTest::newRow("NaN") << QStringList{"--velocities", "nan,-0.1"} << "finite number";
    QTest::newRow("one direction")
        << QStringList{"--velocities", "0.1,0.2,0.3"} << "both directions";
    QTest::newRow("serial rig") << QStringList{"--rig", "serial"} << "needs --drive-port PATH";
    QTest::newRow("unknown rig") << QStringList{"--rig", "usb"} << "unknown rig";
    QTest::newRow("negative payload") << QStringList{"--payload=-5"} << "--payload";
    QTest::newRow("bad seed") << QStringList{"--seed", "x"} << "--seed";
    QTest::newRow("negative repeats")
        << QStringList{"--saturation-repeats", "-1"} << "--saturation-repeats must be a whole";
    QTest::newRow("too many repeats")
        << QStringList{"--saturation-repeats", "9"} << "repeats of a saturated point must be 0..5";
    QTest::newRow("unknown option") << QStringList{"--controller", "pid"} << "controller";
    QTest::newRow("repeated option")
        << QStringList{"--seed", "1", "--seed", "2"} << "more than once";
  }
  void badInputIsRefused() {
    QFETCH(QStringList, args);
    QFETCH(QString, reason);
    QTemporaryDir tmp;
    const QString dir = tmp.filePath("out");
    const CliResult r = cli(args + QStringList{"--csv-dir", dir});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.out.isEmpty());
    QVERIFY2(r.err.startsWith("positioner-cli: ") && r.err.count('\n') == 1, qPrintable(r.err));
    QVERIFY2(r.err.contains(reason), qPrintable(r.err));
    QVERIFY(!QFileInfo::exists(dir));
  }

  void unwritableFolderIsRefused() {
    QTemporaryDir tmp;
    const QString file = tmp.filePath("a-file");
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.close();
    const CliResult r = cli({"--velocities", kShortList, "--csv-dir", file});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("not a folder"), qPrintable(r.err));
    QCOMPARE(QDir(tmp.path()).entryList(QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot).size(), 1);
  }

  void dataTheFitCannotUseExitsWith1() {
    // All points far above v_s: the Stribeck region is not sampled.
    const CliResult r =
        cli({"--velocities", "0.3,-0.3,0.4,-0.4,0.5,-0.5,0.7,-0.7,0.9,-0.9", "--json"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.out.isEmpty());
    QVERIFY2(r.err.startsWith("positioner-cli: identification failed: "), qPrintable(r.err));
    QVERIFY2(r.err.contains("Stribeck"), qPrintable(r.err));
  }

  void helpListsTheOptions() {
    const CliResult r = cli({"--help"});
    QCOMPARE(r.exitCode, 0);
    for (const char* option : {"--rig", "--plant", "--payload", "--seed", "--velocities", "--json",
                               "--csv-dir", "Exit codes"})
      QVERIFY2(r.out.contains(QLatin1String(option)), option);
  }
};

QTEST_GUILESS_MAIN(TestCliIdentify)
#include "test_cli_identify.moc"
