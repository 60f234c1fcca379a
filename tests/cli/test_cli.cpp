// positioner-cli end to end (the real binary, through QProcess): refusals, JSON shape, CSV logs,
// agreement between run and compare, reproducibility by seed.
#include <QDirIterator>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include "process_support.h"
#include "test_support.h"

#include "control/controller.h"
#include "version/version.h"

namespace {

using CliResult = ps::test::ProcessResult;
using ps::test::csvLines;
using ps::test::isFiniteNumber;

CliResult cli(const QStringList& args) {
  return ps::test::runProcess(QStringLiteral(POSITIONER_CLI), args);
}

QJsonArray jsonRuns(const QStringList& args) {
  const CliResult r = cli(args + QStringList{"--json"});
  if (r.exitCode != 0) qWarning("%s", qPrintable(r.err));
  QJsonParseError error;
  const QJsonDocument doc = QJsonDocument::fromJson(r.out.toUtf8(), &error);
  if (error.error != QJsonParseError::NoError) qWarning("%s", qPrintable(error.errorString()));
  return doc.object().value("runs").toArray();
}

QStringList filesUnder(const QString& dir) {
  QStringList files;
  QDirIterator it(dir, QDir::Files | QDir::Hidden | QDir::System, QDirIterator::Subdirectories);
  while (it.hasNext()) files << it.next();
  return files;
}

QStringList entriesIn(const QString& dir) {
  return QDir(dir).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden);
}

bool isInteger(const QJsonValue& v) {
  return isFiniteNumber(v) && v.toDouble() == std::floor(v.toDouble());
}

// Every documented field with its JSON type; an empty string when all are right.
QString shapeProblem(const QJsonObject& run) {
  for (const char* key : {"controller", "plant"})
    if (!run.value(key).isString()) return QString("%1 is not a string").arg(key);
  for (const char* key : {"payload_nm", "theta0_deg", "duration_s", "final_error_counts",
                          "iae_deg_s", "peak_current_a"})
    if (!isFiniteNumber(run.value(key))) return QString("%1 is not a number").arg(key);
  for (const char* key : {"seed", "jumps"})
    if (!isInteger(run.value(key))) return QString("%1 is not an integer").arg(key);
  for (const char* key : {"settled", "hunting", "on_target", "settled_true"})
    if (!run.value(key).isBool()) return QString("%1 is not a bool").arg(key);
  if (!isInteger(run.value("final_error_true_counts")))
    return "final_error_true_counts is not a whole number of counts";
  if (!isInteger(run.value("final_error_counts")))
    return "final_error_counts is not a whole number of counts";
  if (run.value("on_target").toBool() != (run.value("final_error_counts").toDouble() == 0.0))
    return "on_target must say the final error is 0 counts";
  const QJsonValue settling = run.value("settling_time_s");
  if (!run.contains("settling_time_s") || !(settling.isNull() || isFiniteNumber(settling)))
    return "settling_time_s is neither a number nor null";
  if (run.value("settled").toBool() == settling.isNull())
    return "settling_time_s must be a number exactly when settled";
  const QJsonValue tuning = run.value("tuning");
  if (!run.contains("tuning") || !(tuning.isNull() || isInteger(tuning)))
    return "tuning is neither an integer nor null";
  return {};
}

QJsonObject metricsOf(QJsonObject run) {
  for (const char* key : {"name", "csv"}) run.remove(key);
  return run;
}

}  // namespace

class TestCli : public QObject {
  Q_OBJECT

 private slots:
  void badInputIsRefused_data();
  void badInputIsRefused();
  void tuningMessageIsExact();
  void assumption1MessageComesFromTheGains();
  void noCommandPrintsUsage();
  void versionIsOneLine();
  void helpWorks_data();
  void helpWorks();
  void runJsonHasEveryField_data();
  void runJsonHasEveryField();
  void compareJsonHasEveryField();
  void compareScenarios_data();
  void compareScenarios();
  void runOverridesReachTheScenario();
  void textTableByDefault();
  void exitZeroWhenNotSettled();
  void runCsvHeaderAndRows();
  void runCsvRowCountFollowsDuration_data();
  void runCsvRowCountFollowsDuration();
  void runCsvCarriesControllerSettings_data();
  void runCsvCarriesControllerSettings();
  void compareCsvDirHoldsOneLogPerRun_data();
  void compareCsvDirHoldsOneLogPerRun();
  void runMatchesCompare_data();
  void runMatchesCompare();
  void sameSeedSameResult();
  void differentSeedsDiffer();
};

void TestCli::badInputIsRefused_data() {
  QTest::addColumn<QStringList>("args");  // @ stands for a fresh temporary folder
  const QStringList csv{"--csv", "@/out.csv"};
  const QStringList sw{"run", "--controller", "switching", "--duration", "1"};
  const QStringList cmp{"compare", "--scenario", "fig8", "--duration", "1", "--csv-dir", "@/logs"};
  QTest::newRow("unknown controller") << QStringList{"run", "--controller", "nosuch"} + csv;
  QTest::newRow("missing controller") << QStringList{"run", "--duration", "1"} + csv;
  QTest::newRow("missing value") << QStringList{"run", "--csv", "@/out.csv", "--controller"};
  for (const char* tuning : {"5", "0", "-1", "two", "1.5"})
    QTest::newRow(qPrintable(QString("tuning %1").arg(tuning)))
        << QStringList{"run", "--controller", "reset", "--duration", "1", "--tuning", tuning} + csv;
  QTest::newRow("tuning on switching") << sw + QStringList{"--tuning", "2"} + csv;
  QTest::newRow("tuning on pid") << QStringList{"run", "--controller", "pid", "--tuning",
                                                "1",   "--duration",   "1"} +
                                        csv;
  for (const char* option : {"--theta0", "--setpoint", "--payload", "--kp", "--ki", "--kd"})
    for (const char* value : {"nan", "inf", "-inf", "abc", "1e999", "1,5"})
      QTest::newRow(qPrintable(QString("%1 %2").arg(option, value)))
          << sw + QStringList{option, value} + csv;
  for (const char* value : {"-3", "0", "abc", "nan", "inf", "0.001", "100000"})
    QTest::newRow(qPrintable(QString("duration %1").arg(value)))
        << QStringList{"run", "--controller", "switching", "--duration", value} + csv;
  for (const char* value : {"-1", "1.5", "abc", "99999999999999999999", "1e3"})
    QTest::newRow(qPrintable(QString("seed %1").arg(value)))
        << sw + QStringList{"--seed", value} + csv;
  QTest::newRow("assumption 1 pid")
      << QStringList{"run", "--controller", "pid", "--kp", "1", "--ki", "10", "--kd", "0.1"} + csv;
  QTest::newRow("assumption 1 kp zero") << sw + QStringList{"--kp", "0"} + csv;
  QTest::newRow("assumption 1 ki negative")
      << QStringList{"run", "--controller", "reset", "--ki", "-1", "--duration", "1"} + csv;
  QTest::newRow("assumption 1 cascade")
      << QStringList{"run", "--controller", "cascade", "--kd", "0.01", "--duration", "1"} + csv;
  QTest::newRow("csv under proc") << sw + QStringList{"--csv", "/proc/nope/x.csv"};
  QTest::newRow("csv in a missing folder") << sw + QStringList{"--csv", "@/missing/x.csv"};
  QTest::newRow("csv is a folder") << sw + QStringList{"--csv", "@"};
  QTest::newRow("csv empty") << sw + QStringList{"--csv", ""};
  QTest::newRow("unknown scenario")
      << QStringList{"compare", "--scenario", "fig99", "--csv-dir", "@/logs"};
  QTest::newRow("missing scenario") << QStringList{"compare", "--csv-dir", "@/logs"};
  QTest::newRow("unknown plant run") << sw + QStringList{"--plant", "nosuch"} + csv;
  QTest::newRow("unknown plant compare") << cmp + QStringList{"--plant", "nosuch"};
  QTest::newRow("payload zero") << sw + QStringList{"--payload", "0"} + csv;
  QTest::newRow("payload negative") << sw + QStringList{"--payload", "-200"} + csv;
  QTest::newRow("theta0 beyond 90") << sw + QStringList{"--theta0", "95"} + csv;
  QTest::newRow("unknown option run") << sw + QStringList{"--bogus"} + csv;
  QTest::newRow("unknown option compare") << cmp + QStringList{"--controller", "pid"};
  QTest::newRow("stray argument run") << sw + QStringList{"extra"} + csv;
  QTest::newRow("stray argument compare") << cmp + QStringList{"fig9"};
  QTest::newRow("repeated option") << sw + QStringList{"--seed", "1", "--seed", "2"} + csv;
  QTest::newRow("unknown command") << QStringList{"identify-all", "--csv", "@/out.csv"};
  QTest::newRow("compare duration") << cmp + QStringList{"--duration", "-1"};
  QTest::newRow("compare seed") << cmp + QStringList{"--seed", "-1"};
  QTest::newRow("compare theta0") << cmp + QStringList{"--theta0", "nan"};
  QTest::newRow("compare csv-dir under proc") << QStringList{
      "compare", "--scenario", "fig8", "--duration", "1", "--csv-dir", "/proc/nope/d"};
}

void TestCli::badInputIsRefused() {
  QFETCH(QStringList, args);
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  for (QString& a : args) a.replace('@', dir.path());
  const CliResult r = cli(args);
  QCOMPARE(r.exitCode, 2);
  QVERIFY2(r.err.startsWith("positioner-cli: "), qPrintable(r.err));
  QVERIFY2(r.err.endsWith('\n') && r.err.count('\n') == 1, qPrintable(r.err));
  QVERIFY(r.err.trimmed().size() > QString("positioner-cli:").size());
  QVERIFY2(r.out.isEmpty(), qPrintable(r.out));
  QVERIFY2(filesUnder(dir.path()).isEmpty(), qPrintable(filesUnder(dir.path()).join(' ')));
  QVERIFY2(entriesIn(dir.path()).isEmpty(), qPrintable(entriesIn(dir.path()).join(' ')));
}

void TestCli::tuningMessageIsExact() {
  const CliResult r = cli({"run", "--controller", "reset", "--tuning", "5"});
  QCOMPARE(r.exitCode, 2);
  QCOMPARE(r.err, QStringLiteral("positioner-cli: --tuning must be 1..4 (got 5)\n"));
}

void TestCli::assumption1MessageComesFromTheGains() {
  const CliResult r = cli({"run", "--controller", "pid", "--kp", "1", "--ki", "10", "--kd", "0.1"});
  QCOMPARE(r.exitCode, 2);
  const std::string why = ps::PidGains{1.0, 10.0, 0.1}.validateAssumption1();
  QVERIFY(!why.empty());
  QCOMPARE(r.err, "positioner-cli: " + QString::fromStdString(why) + "\n");
}

void TestCli::noCommandPrintsUsage() {
  const CliResult r = cli({});
  QCOMPARE(r.exitCode, 2);
  QVERIFY(r.out.isEmpty());
  QVERIFY2(r.err.contains("Usage: positioner-cli"), qPrintable(r.err));
  QVERIFY(r.err.contains("run") && r.err.contains("compare"));
}

// `--version`: "positioner-cli 0.1.0 (git …)" on stdout, exit 0; the emulator's the same way.
void TestCli::versionIsOneLine() {
  const std::pair<const char*, const char*> programs[] = {
      {POSITIONER_CLI, "positioner-cli"}, {POSITIONER_EMULATOR, "positioner-emulator"}};
  for (const auto& [path, name] : programs) {
    const CliResult r = ps::test::runProcess(QString::fromLocal8Bit(path), {"--version"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.err.isEmpty());
    QCOMPARE(r.out, QString::fromStdString(ps::versionLine(name)));
  }
  const CliResult help = cli({"--help"});
  QVERIFY(help.out.contains("--version"));
}

void TestCli::helpWorks_data() {
  QTest::addColumn<QStringList>("args");
  QTest::addColumn<QStringList>("mentions");
  QTest::newRow("general") << QStringList{"--help"} << QStringList{"run", "compare"};
  QTest::newRow("run") << QStringList{"run", "--help"}
                       << QStringList{"--controller", "--tuning", "--csv", "--json", "--seed"};
  QTest::newRow("compare") << QStringList{"compare", "--help"}
                           << QStringList{"--scenario", "--csv-dir", "--json", "fig11"};
}

void TestCli::helpWorks() {
  QFETCH(QStringList, args);
  QFETCH(QStringList, mentions);
  const CliResult r = cli(args);
  QCOMPARE(r.exitCode, 0);
  QVERIFY(r.err.isEmpty());
  for (const QString& m : mentions) QVERIFY2(r.out.contains(m), qPrintable(m));
}

void TestCli::runJsonHasEveryField_data() {
  QTest::addColumn<QStringList>("args");
  QTest::addColumn<QString>("controller");
  QTest::addColumn<int>("tuning");  // 0: null
  for (const char* c : {"pid", "cascade", "switching", "switching-exact", "switching-plus"})
    QTest::newRow(c) << QStringList{"--controller", c} << QString(c) << 0;
  QTest::newRow("reset default") << QStringList{"--controller", "reset"} << "reset" << 1;
  QTest::newRow("reset 3") << QStringList{"--controller", "reset", "--tuning", "3"} << "reset" << 3;
}

void TestCli::runJsonHasEveryField() {
  QFETCH(QStringList, args);
  QFETCH(QString, controller);
  QFETCH(int, tuning);
  const QJsonArray runs = jsonRuns(QStringList{"run", "--duration", "5"} + args);
  QCOMPARE(runs.size(), 1);
  const QJsonObject run = runs[0].toObject();
  QCOMPARE(shapeProblem(run), QString());
  QCOMPARE(run.value("controller").toString(), controller);
  if (tuning == 0)
    QVERIFY(run.value("tuning").isNull());
  else
    QCOMPARE(run.value("tuning").toInt(), tuning);
  QCOMPARE(run.value("plant").toString(), QStringLiteral("paper-rig"));
  QCOMPARE(run.value("payload_nm").toDouble(), 411.85);
  QCOMPARE(run.value("theta0_deg").toDouble(), 0.01);
  QCOMPARE(run.value("seed").toInt(), 1);
  QCOMPARE(run.value("duration_s").toDouble(), 5.0);
}

void TestCli::compareJsonHasEveryField() {
  const QJsonArray runs = jsonRuns({"compare", "--scenario", "fig8", "--duration", "5"});
  QCOMPARE(runs.size(), 5);
  QStringList controllers;
  for (const QJsonValue& v : runs) {
    QCOMPARE(shapeProblem(v.toObject()), QString());
    controllers << v.toObject().value("controller").toString();
  }
  QCOMPARE(controllers, (QStringList{"pid", "cascade", "reset", "switching", "switching-plus"}));
  QCOMPARE(runs[2].toObject().value("tuning").toInt(), 1);
  QVERIFY(runs[3].toObject().value("tuning").isNull());
}

void TestCli::compareScenarios_data() {
  QTest::addColumn<QString>("figure");
  QTest::addColumn<QStringList>("controllers");
  QTest::addColumn<QList<int>>("tunings");  // 0: null
  QTest::addColumn<QList<double>>("payloadsNm");
  QTest::addColumn<double>("theta0Deg");
  const double nominal = 411.85;
  QTest::newRow("fig9") << "fig9" << QStringList(4, "reset") << QList<int>{1, 2, 3, 4}
                        << QList<double>(4, nominal) << 0.01;
  // After the paper's cases, switching-plus (our extension) at the same payloads.
  QTest::newRow("fig10") << "fig10"
                         << (QStringList(3, "switching") + QStringList(3, "switching-plus"))
                         << QList<int>(6, 0)
                         << QList<double>{nominal, 200.0, 100.0, nominal, 200.0, 100.0} << 0.01;
  QTest::newRow("fig11") << "fig11" << QStringList{"switching", "switching-plus"}
                         << QList<int>{0, 0} << QList<double>{200.0, 200.0} << 0.5;
}

void TestCli::compareScenarios() {
  QFETCH(QString, figure);
  QFETCH(QStringList, controllers);
  QFETCH(QList<int>, tunings);
  QFETCH(QList<double>, payloadsNm);
  QFETCH(double, theta0Deg);
  const QJsonArray runs = jsonRuns({"compare", "--scenario", figure, "--duration", "2"});
  QCOMPARE(runs.size(), controllers.size());
  for (qsizetype i = 0; i < runs.size(); ++i) {
    const QJsonObject run = runs[i].toObject();
    QCOMPARE(shapeProblem(run), QString());
    QCOMPARE(run.value("controller").toString(), controllers[i]);
    QCOMPARE(run.value("tuning").toInt(0), tunings[i]);
    QCOMPARE(run.value("payload_nm").toDouble(), payloadsNm[i]);
    QCOMPARE(run.value("theta0_deg").toDouble(), theta0Deg);
  }
}

void TestCli::runOverridesReachTheScenario() {
  const QJsonArray runs =
      jsonRuns({"run", "--controller", "pid",           "--kp",       "30",    "--ki",
                "5",   "--kd",         "0.3",           "--setpoint", "0.001", "--payload",
                "300", "--theta0",     "-0.02",         "--seed",     "9",     "--duration",
                "2",   "--plant",      "ideal-stribeck"});
  QCOMPARE(runs.size(), 1);
  const QJsonObject run = runs[0].toObject();
  const QJsonObject gains = run.value("gains").toObject();
  QCOMPARE(gains.value("kp").toDouble(), 30.0);
  QCOMPARE(gains.value("ki").toDouble(), 5.0);
  QCOMPARE(gains.value("kd").toDouble(), 0.3);
  QCOMPARE(run.value("setpoint_deg").toDouble(), 0.001);
  QCOMPARE(run.value("payload_nm").toDouble(), 300.0);
  QCOMPARE(run.value("theta0_deg").toDouble(), -0.02);
  QCOMPARE(run.value("seed").toInt(), 9);
  QCOMPARE(run.value("duration_s").toDouble(), 2.0);
  QCOMPARE(run.value("plant").toString(), QStringLiteral("ideal-stribeck"));
}

void TestCli::textTableByDefault() {
  const CliResult r = cli({"run", "--controller", "switching", "--duration", "2"});
  QCOMPARE(r.exitCode, 0);
  QVERIFY(r.err.isEmpty());
  for (const char* header :
       {"controller", "tuning", "payload [Nm]", "theta0 [deg]", "seed", "settled",
        "settling time [s]", "settled (true)", "on target", "final error [counts]",
        "true final error [counts]", "hunting", "jumps", "IAE [deg·s]", "peak current [A]"})
    QVERIFY2(r.out.contains(QString::fromUtf8(header)), header);
  QVERIFY(r.out.contains("switching"));
}

void TestCli::exitZeroWhenNotSettled() {
  const QJsonArray runs = jsonRuns({"run", "--controller", "pid", "--duration", "0.5"});
  QCOMPARE(runs.size(), 1);  // jsonRuns warns on a non-zero exit; the run must be there
  QCOMPARE(runs[0].toObject().value("settled").toBool(), false);
  QCOMPARE(cli({"run", "--controller", "pid", "--duration", "0.5"}).exitCode, 0);
}

void TestCli::runCsvHeaderAndRows() {
  QTemporaryDir dir;
  const QString path = dir.filePath("run.csv");
  const CliResult r = cli({"run", "--controller", "switching", "--duration", "3", "--csv", path});
  QCOMPARE(r.exitCode, 0);
  const QStringList lines = csvLines(path);
  QVERIFY(lines.contains("# controller: switching"));
  QStringList keys;
  qsizetype columnRow = -1;
  for (qsizetype i = 0; i < lines.size() && columnRow < 0; ++i) {
    if (lines[i].startsWith("# "))
      keys << lines[i].mid(2, lines[i].indexOf(": ") - 2);
    else
      columnRow = i;
  }
  for (const char* key : ps::test::kCsvHeaderKeys) QVERIFY2(keys.contains(key), key);
  QVERIFY(columnRow > 0);
  QCOMPARE(lines[columnRow], QStringLiteral("t_s,theta_true_deg,theta_meas_deg,omega_meas_deg_s,"
                                            "theta_d_deg,phi_a,sigma_a_per_s,u_a,s"));
  QCOMPARE(lines.size() - columnRow - 1, qsizetype{300});
  QCOMPARE(entriesIn(dir.path()), QStringList{"run.csv"});  // no temporary file left over
}

void TestCli::runCsvRowCountFollowsDuration_data() {
  QTest::addColumn<QString>("duration");
  QTest::addColumn<int>("rows");
  QTest::newRow("1 s") << "1" << 100;
  QTest::newRow("2.5 s") << "2.5" << 250;
  QTest::newRow("one period") << "0.01" << 1;
}

void TestCli::runCsvRowCountFollowsDuration() {
  QFETCH(QString, duration);
  QFETCH(int, rows);
  QTemporaryDir dir;
  const QString path = dir.filePath("run.csv");
  QCOMPARE(cli({"run", "--controller", "pid", "--duration", duration, "--csv", path}).exitCode, 0);
  const QStringList lines = csvLines(path);
  const qsizetype columnRow = lines.indexOf(QRegularExpression("^t_s,.*"));
  QVERIFY(columnRow > 0);
  QCOMPARE(lines.size() - columnRow - 1, qsizetype{rows});
}

void TestCli::runCsvCarriesControllerSettings_data() {
  QTest::addColumn<QStringList>("args");
  QTest::addColumn<QStringList>("lines");
  QTest::newRow("reset tuning 2") << QStringList{"--controller", "reset", "--tuning", "2"}
                                  << QStringList{"# tuning: 2",
                                                 "# reset_static_friction_estimate_a: 0.3",
                                                 "# reset_dwell_time_s: 0.05"};
  QTest::newRow("reset custom gains")
      << QStringList{"--controller", "reset", "--tuning", "4", "--kp", "30"}
      << QStringList{"# kp: 30", "# tuning: 4", "# reset_dwell_time_s: 0.1"};
  QTest::newRow("cascade position loop") << QStringList{"--controller", "cascade", "--kp", "40"}
                                         << QStringList{"# kp: 40", "# cascade_velocity_kp: 0.5"};
  QTest::newRow("payload and seed")
      << QStringList{"--controller", "switching", "--payload", "200", "--seed", "17"}
      << QStringList{"# payload_nm: 200", "# seed: 17", "# plant_preset: paper-rig"};
}

void TestCli::runCsvCarriesControllerSettings() {
  QFETCH(QStringList, args);
  QFETCH(QStringList, lines);
  QTemporaryDir dir;
  const QString path = dir.filePath("run.csv");
  QCOMPARE(cli(QStringList{"run", "--duration", "1", "--csv", path} + args).exitCode, 0);
  const QStringList written = csvLines(path);
  for (const QString& line : lines) QVERIFY2(written.contains(line), qPrintable(line));
}

void TestCli::compareCsvDirHoldsOneLogPerRun_data() {
  QTest::addColumn<QString>("figure");
  QTest::addColumn<QStringList>("files");
  QTest::newRow("fig8") << "fig8"
                        << QStringList{"fig8-cascade.csv", "fig8-pid.csv", "fig8-reset-t1.csv",
                                       "fig8-switching-plus.csv", "fig8-switching.csv"};
  QTest::newRow("fig9") << "fig9"
                        << QStringList{"fig9-reset-t1.csv", "fig9-reset-t2.csv",
                                       "fig9-reset-t3.csv", "fig9-reset-t4.csv"};
  QTest::newRow("fig10") << "fig10" << QStringList{"fig10-switching-100Nm.csv",
                                                   "fig10-switching-200Nm.csv",
                                                   "fig10-switching-411.85Nm.csv",
                                                   "fig10-switching-plus-100Nm.csv",
                                                   "fig10-switching-plus-200Nm.csv",
                                                   "fig10-switching-plus-411.85Nm.csv"};
  QTest::newRow("fig11") << "fig11"
                         << QStringList{"fig11-switching-200Nm.csv",
                                        "fig11-switching-plus-200Nm.csv"};
}

void TestCli::compareCsvDirHoldsOneLogPerRun() {
  QFETCH(QString, figure);
  QFETCH(QStringList, files);
  QTemporaryDir dir;
  const QString logs = dir.filePath("new/logs");  // created by the CLI
  const CliResult r =
      cli({"compare", "--scenario", figure, "--duration", "1.5", "--csv-dir", logs});
  QCOMPARE(r.exitCode, 0);
  QCOMPARE(QDir(logs).entryList(QDir::Files, QDir::Name), files);
  for (const QString& f : files) {
    const QStringList lines = csvLines(QDir(logs).filePath(f));
    const qsizetype columnRow = lines.indexOf(QRegularExpression("^t_s,.*"));
    QVERIFY(columnRow > 0);
    QCOMPARE(lines.size() - columnRow - 1, qsizetype{150});
  }
}

void TestCli::runMatchesCompare_data() {
  QTest::addColumn<int>("index");
  QTest::addColumn<QStringList>("args");
  QTest::newRow("pid") << 0 << QStringList{"--controller", "pid"};
  QTest::newRow("cascade") << 1 << QStringList{"--controller", "cascade"};
  QTest::newRow("reset") << 2 << QStringList{"--controller", "reset", "--tuning", "1"};
  QTest::newRow("switching") << 3 << QStringList{"--controller", "switching"};
}

void TestCli::runMatchesCompare() {
  QFETCH(int, index);
  QFETCH(QStringList, args);
  const QStringList common{"--seed", "7", "--duration", "20", "--theta0", "-0.02"};
  const QJsonArray compared = jsonRuns(QStringList{"compare", "--scenario", "fig8"} + common);
  const QJsonArray ran = jsonRuns(QStringList{"run"} + args + common);
  QCOMPARE(compared.size(), 5);
  QCOMPARE(ran.size(), 1);
  QCOMPARE(metricsOf(ran[0].toObject()), metricsOf(compared[index].toObject()));
}

void TestCli::sameSeedSameResult() {
  const QStringList args{"run", "--controller", "switching", "--duration",
                         "10",  "--seed",       "5",         "--json"};
  const CliResult a = cli(args);
  const CliResult b = cli(args);
  QCOMPARE(a.exitCode, 0);
  QVERIFY(!a.out.isEmpty());
  QCOMPARE(a.out, b.out);
}

void TestCli::differentSeedsDiffer() {
  const QStringList args{"run", "--controller", "switching", "--duration", "10"};
  const QJsonObject a = jsonRuns(args + QStringList{"--seed", "1"})[0].toObject();
  const QJsonObject b = jsonRuns(args + QStringList{"--seed", "2"})[0].toObject();
  const bool differ =
      a.value("jumps") != b.value("jumps") || a.value("iae_deg_s") != b.value("iae_deg_s");
  QVERIFY2(differ, "seeds 1 and 2 gave the same jumps and IAE");
}

QTEST_GUILESS_MAIN(TestCli)
#include "test_cli.moc"
