// Reading run CSVs back (devices/csv_read.h): exact round trip against writeRunCsv, the metrics
// recomputed as the runner computes them, and one clear error per malformed file.
#include <QTemporaryDir>
#include <QtTest>

#include "devices/formats/csv_log.h"
#include "devices/formats/csv_read.h"
#include "devices/formats/presets.h"
#include "experiment/paper_scenarios.h"
#include "test_support.h"

namespace {

using ps::test::compareMetrics;

ps::Scenario shortScenario(ps::ControllerKind kind) {
  const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
  ps::Scenario s =
      ps::makeScenario(presets.catalog.paperSetup(), kind,
                       kind == ps::ControllerKind::kReset ? 2 : 0, ps::kNominalPayloadNm, 0.01);
  s.durationS = 20.0;
  s.seed = 7;
  return s;
}

// A small valid file, as writeRunCsv lays it out, to corrupt one line at a time.
QByteArray validFile() {
  const ps::Scenario s = shortScenario(ps::ControllerKind::kSwitching);
  ps::RunResult r;
  r.log = {{0.0, 0.01, 0.01, 0.0, 0.0, 0.25, -0.04, 0.2, 1},
           {0.01, 0.0099, 0.0099, -0.01, 0.0, 0.24, -0.04, 0.19, 1},
           {0.02, 0.0098, 0.0098, -0.01, 0.0, 0.23, -0.04, 0.18, -1}};
  QByteArray out;
  for (const auto& [key, value] : ps::runCsvHeader(s, r.metrics))
    out += "# " + key.toUtf8() + ": " + ps::csvField(value).toUtf8() + "\r\n";
  out += QByteArray(ps::kCsvColumns) + "\r\n";
  out += "0,0.01,0.01,0,0,0.25,-0.04,0.2,1\r\n";
  out += "0.01,0.0099,0.0099,-0.01,0,0.24,-0.04,0.19,1\r\n";
  out += "0.02,0.0098,0.0098,-0.01,0,0.23,-0.04,0.18,-1\r\n";
  return out;
}

int columnRowLine(const QByteArray& file) {
  return static_cast<int>(file.left(file.indexOf(ps::kCsvColumns)).count('\n')) + 1;
}

}  // namespace

class TestCsvRead : public QObject {
  Q_OBJECT

 private slots:
  // theta_true_deg = nan is a real rig's "not known", read as NaN; in a simulated log it is
  // corruption and refused.
  // A live log's event lines among the rows are kept, in order, and the rows around them read.
  void eventLinesAmongTheRowsAreKept() {
    QByteArray file = validFile();
    file.replace("0.02,0.0098,",
                 "# event: t_s=0.01 fault drive no_reply: drive: no reply\r\n0.02,0.0098,");
    const ps::CsvReadResult read = ps::parseRunCsv(file, QStringLiteral("live.csv"));
    QVERIFY2(read.ok(), qPrintable(read.error));
    QCOMPARE(read.samples.size(), std::size_t{3});
    QCOMPARE(read.events.size(), std::size_t{1});
    QCOMPARE(read.events.front(),
             QStringLiteral("event: t_s=0.01 fault drive no_reply: drive: no reply"));
  }

  void unknownTrueAngleOnlyInASerialLog() {
    QByteArray sim = validFile();
    sim.replace("0.01,0.0099,0.0099,", "0.01,nan,0.0099,");
    const ps::CsvReadResult refused = ps::parseRunCsv(sim, QStringLiteral("sim.csv"));
    QVERIFY(!refused.ok());
    QVERIFY2(refused.error.contains(QLatin1String("theta_true_deg = 'nan' is not finite")),
             qPrintable(refused.error));
    QByteArray serial = sim;
    serial.prepend("# rig: serial\r\n");
    const ps::CsvReadResult read = ps::parseRunCsv(serial, QStringLiteral("serial.csv"));
    QVERIFY2(read.ok(), qPrintable(read.error));
    QCOMPARE(read.samples.size(), std::size_t{3});
    QVERIFY(std::isnan(read.samples[1].thetaTrueDeg));
    QCOMPARE(read.samples[1].thetaMeasDeg, 0.0099);
  }

  void roundTripIsExact_data() {
    QTest::addColumn<int>("kind");
    QTest::newRow("switching") << int(ps::ControllerKind::kSwitching);
    QTest::newRow("pid") << int(ps::ControllerKind::kPid);
    QTest::newRow("cascade") << int(ps::ControllerKind::kCascade);
    QTest::newRow("reset") << int(ps::ControllerKind::kReset);
  }
  void roundTripIsExact() {
    QFETCH(int, kind);
    const ps::Scenario s = shortScenario(static_cast<ps::ControllerKind>(kind));
    const ps::RunResult run = ps::runScenario(s);
    QTemporaryDir dir;
    const QString path = dir.filePath("run.csv");
    const ps::CsvLogInfo info{
        QDateTime::currentDateTimeUtc(), QStringLiteral("cli run, \"x\""), {}, {}};
    QVERIFY(ps::writeRunCsv(path, s, run, info).ok);

    const ps::CsvReadResult read = ps::readRunCsv(path);
    QVERIFY2(read.ok(), qPrintable(read.error));
    QCOMPARE(read.header, ps::runCsvHeader(s, run.metrics, info));
    QCOMPARE(read.value("command").value_or(QString()), info.command);
    QCOMPARE(read.samples.size(), run.log.size());
    for (std::size_t i = 0; i < run.log.size(); ++i) {
      const ps::Sample& a = read.samples[i];
      const ps::Sample& b = run.log[i];
      QVERIFY(a.tS == b.tS && a.thetaTrueDeg == b.thetaTrueDeg &&
              a.thetaMeasDeg == b.thetaMeasDeg && a.omegaMeasDegS == b.omegaMeasDegS &&
              a.setpointDeg == b.setpointDeg && a.phiA == b.phiA && a.sigmaAPerS == b.sigmaAPerS &&
              a.currentA == b.currentA && a.mode == b.mode);
    }
    compareMetrics(read.metrics, run.metrics);
  }

  void scenarioComesBackFromTheHeader() {
    ps::Scenario s = shortScenario(ps::ControllerKind::kReset);
    s.setpointDeg = 0.002;
    s.payloadNm = 200.0;
    s.phi0A = 0.125;
    s.seed = 18446744073709551557ull;
    s.controller.gains.kd = 0.3;
    const ps::RunResult run = ps::runScenario(s);
    QTemporaryDir dir;
    QVERIFY(ps::writeRunCsv(dir.filePath("r.csv"), s, run).ok);
    const ps::CsvReadResult read = ps::readRunCsv(dir.filePath("r.csv"));
    QVERIFY2(read.ok(), qPrintable(read.error));
    const ps::Scenario& g = read.scenario;
    QCOMPARE(g.controller.kind, ps::ControllerKind::kReset);
    QCOMPARE(g.controller.resetTuning, 2);
    QCOMPARE(g.controller.reset.staticFrictionEstimateA,
             s.controller.reset.staticFrictionEstimateA);
    QCOMPARE(g.controller.gains.kd, 0.3);
    QCOMPARE(g.payloadNm, 200.0);
    QCOMPARE(g.setpointDeg, 0.002);
    QCOMPARE(g.phi0A.value_or(0.0), 0.125);
    QCOMPARE(g.seed, s.seed);
    QCOMPARE(g.plant.gravityA, s.plant.gravityA);
    QCOMPARE(g.plant.friction.dwellStaticForwardA, s.plant.friction.dwellStaticForwardA);
    QCOMPARE(g.encoder.noiseEnabled, s.encoder.noiseEnabled);
    QCOMPARE(g.durationS, s.durationS);
  }

  void liveLogFormatIsRead() {
    // The session's streamed log: the settings header without metrics, then the rows.
    const ps::Scenario s = shortScenario(ps::ControllerKind::kSwitching);
    const ps::RunResult run = ps::runScenario(s);
    QByteArray bytes;
    ps::appendCsvHeader(bytes, ps::settingsCsvHeader(s));
    for (const ps::Sample& x : run.log) ps::appendCsvRow(bytes, x);
    const ps::CsvReadResult read = ps::parseRunCsv(bytes, QStringLiteral("live.csv"));
    QVERIFY2(read.ok(), qPrintable(read.error));
    QVERIFY(!read.value("settled"));
    QCOMPARE(read.samples.size(), run.log.size());
    compareMetrics(read.metrics, run.metrics);  // jumps counted from s
  }

  void tornLastLineIsLeftOut() {
    // A live log killed in the middle of a write: the last row cut short, without its line end.
    QByteArray torn = validFile();
    torn.chop(7);
    const ps::CsvReadResult read = ps::parseRunCsv(torn);
    QVERIFY2(read.ok(), qPrintable(read.error));
    QVERIFY(read.tornLastLine);
    QCOMPARE(read.samples.size(), std::size_t(2));
    // With its line end the same short row is an error, as before.
    const ps::CsvReadResult ended = ps::parseRunCsv(torn + "\r\n");
    QVERIFY(!ended.ok());
    QVERIFY(!ps::parseRunCsv(validFile()).tornLastLine);
  }

  void lfLineEndsAndNoFinalBreakAreAccepted() {
    QByteArray lf = validFile().replace("\r\n", "\n");
    lf.chop(1);
    const ps::CsvReadResult read = ps::parseRunCsv(lf);
    QVERIFY2(read.ok(), qPrintable(read.error));
    QCOMPARE(read.samples.size(), std::size_t(3));
    QCOMPARE(read.samples[2].mode, -1);
    QCOMPARE(read.metrics.jumps, 0);  // the header's count wins over the s column
  }

  void jumpsCountedFromModeWithoutHeaderCount() {
    QByteArray file = validFile();
    const qsizetype at = file.indexOf("# jumps:");
    file.remove(at, file.indexOf('\n', at) - at + 1);
    const ps::CsvReadResult read = ps::parseRunCsv(file);
    QVERIFY2(read.ok(), qPrintable(read.error));
    QCOMPARE(read.metrics.jumps, 1);
  }

  void switchingJumpsAreTheChangesOfS() {
    const ps::Scenario s = shortScenario(ps::ControllerKind::kSwitching);
    const ps::RunResult run = ps::runScenario(s);
    QVERIFY(run.metrics.jumps > 0);
    QTemporaryDir dir;
    QVERIFY(ps::writeRunCsv(dir.filePath("s.csv"), s, run).ok);
    QFile file(dir.filePath("s.csv"));
    QVERIFY(file.open(QIODevice::ReadOnly));
    QByteArray bytes = file.readAll();
    const qsizetype at = bytes.indexOf("# jumps:");
    bytes.remove(at, bytes.indexOf('\n', at) - at + 1);
    const ps::CsvReadResult read = ps::parseRunCsv(bytes);
    QVERIFY2(read.ok(), qPrintable(read.error));
    QCOMPARE(read.metrics.jumps, run.metrics.jumps);
  }

  void quotedFieldsAreUnquoted() {
    QByteArray file = validFile();
    file.replace("\r\n0.01,0.0099,", "\r\n\"0.01\",0.0099,");
    const ps::CsvReadResult read = ps::parseRunCsv(file);
    QVERIFY2(read.ok(), qPrintable(read.error));
    QCOMPARE(read.samples[1].tS, 0.01);
  }

  void malformedFileIsRefused_data() {
    QTest::addColumn<QByteArray>("from");
    QTest::addColumn<QByteArray>("to");
    QTest::addColumn<int>("lineFromColumnRow");  // 0: the column row, 1: the first data row…
    QTest::addColumn<QString>("expected");
    const QByteArray cols(ps::kCsvColumns);
    QTest::newRow("missing column row") << cols + "\r\n"
                                        << QByteArray() << 0 << "missing column row";
    QTest::newRow("wrong column name")
        << QByteArray("theta_meas_deg,") << QByteArray("theta_measured_deg,") << 0
        << "column 3 is 'theta_measured_deg', expected 'theta_meas_deg'";
    QTest::newRow("missing column")
        << QByteArray(",s\r\n") << QByteArray("\r\n") << 0 << "column 9 is '', expected 's'";
    QTest::newRow("non-numeric field") << QByteArray("0.0099,0.0099,") << QByteArray("0.0099,abc,")
                                       << 2 << "theta_meas_deg = 'abc' is not a number";
    QTest::newRow("decimal comma")
        << QByteArray("0,0.01,0.01,0,0,0.25") << QByteArray("0,0.01,\"0,01\",0,0,0.25") << 1
        << "theta_meas_deg = '0,01' is not a number";
    QTest::newRow("too few fields")
        << QByteArray("0.18,-1") << QByteArray("0.18") << 3 << "8 fields, expected 9";
    QTest::newRow("too many fields")
        << QByteArray("0.19,1") << QByteArray("0.19,1,7") << 2 << "10 fields, expected 9";
    QTest::newRow("time not increasing") << QByteArray("0.02,0.0098") << QByteArray("0.01,0.0098")
                                         << 3 << "t_s = 0.01 does not increase (previous 0.01)";
    QTest::newRow("NaN") << QByteArray("0.25,-0.04,0.2,1") << QByteArray("nan,-0.04,0.2,1") << 1
                         << "phi_a = 'nan' is not finite";
    QTest::newRow("infinity") << QByteArray("0.23,-0.04") << QByteArray("0.23,inf") << 3
                              << "sigma_a_per_s = 'inf' is not finite";
    QTest::newRow("non-integer mode")
        << QByteArray("0.18,-1") << QByteArray("0.18,-1.5") << 3 << "s = '-1.5' is not an integer";
    QTest::newRow("unterminated quote")
        << QByteArray("0.18,-1") << QByteArray("0.18,\"-1") << 3 << "unterminated quoted field";
    QTest::newRow("empty line") << QByteArray("0.19,1\r\n") << QByteArray("0.19,1\r\n\r\n") << 3
                                << "empty line";
  }
  void malformedFileIsRefused() {
    QFETCH(QByteArray, from);
    QFETCH(QByteArray, to);
    QFETCH(int, lineFromColumnRow);
    QFETCH(QString, expected);
    QByteArray file = validFile();
    const int columnLine = columnRowLine(file);
    QVERIFY(file.contains(from));
    file.replace(file.indexOf(from), from.size(), to);
    const ps::CsvReadResult read = ps::parseRunCsv(file, QStringLiteral("x.csv"));
    QVERIFY(!read.ok());
    QVERIFY2(read.error.startsWith(
                 QStringLiteral("x.csv line %1: ").arg(columnLine + lineFromColumnRow)),
             qPrintable(read.error));
    QVERIFY2(read.error.contains(expected), qPrintable(read.error));
    QVERIFY(!read.error.contains('\n'));
    QVERIFY(read.samples.empty() && read.header.empty());
  }

  void malformedHeaderIsRefused_data() {
    QTest::addColumn<QByteArray>("from");
    QTest::addColumn<QByteArray>("to");
    QTest::addColumn<QString>("expected");
    QTest::newRow("unknown controller")
        << QByteArray("# controller: switching") << QByteArray("# controller: fuzzy")
        << "header controller: expected pid, cascade";
    QTest::newRow("non-numeric gain") << QByteArray("# kd: 0.2") << QByteArray("# kd: 0.2x")
                                      << "header kd: expected a finite number, got '0.2x'";
    QTest::newRow("no colon") << QByteArray("# seed: 7") << QByteArray("# seed 7")
                              << "header line has no ':'";
    QTest::newRow("bad boolean") << QByteArray("# vibration_enabled: true")
                                 << QByteArray("# vibration_enabled: yes")
                                 << "header vibration_enabled: expected true or false";
    QTest::newRow("other sample time")
        << QByteArray("# sample_time_s: 0.01") << QByteArray("# sample_time_s: 0.001")
        << "header sample_time_s: expected 0.01 (T_s)";
  }
  void malformedHeaderIsRefused() {
    QFETCH(QByteArray, from);
    QFETCH(QByteArray, to);
    QFETCH(QString, expected);
    QByteArray file = validFile();
    const qsizetype at = file.indexOf(from);
    QVERIFY(at >= 0);
    const int line = static_cast<int>(file.left(at).count('\n')) + 1;
    file.replace(at, from.size(), to);
    const ps::CsvReadResult read = ps::parseRunCsv(file, QStringLiteral("h.csv"));
    QVERIFY(!read.ok());
    QVERIFY2(read.error.startsWith(QStringLiteral("h.csv line %1: ").arg(line)),
             qPrintable(read.error));
    QVERIFY2(read.error.contains(expected), qPrintable(read.error));
    QVERIFY(read.samples.empty());
  }

  void headerOnlyFileHasNoRows() {
    QByteArray file = validFile();
    file.truncate(file.indexOf(ps::kCsvColumns) + qsizetype(qstrlen(ps::kCsvColumns)) + 2);
    const ps::CsvReadResult read = ps::parseRunCsv(file);
    QVERIFY2(read.error.contains("no data rows"), qPrintable(read.error));
  }

  void emptyFileHasNoColumnRow() {
    const ps::CsvReadResult read = ps::parseRunCsv(QByteArray());
    QVERIFY2(read.error.contains("line 1: missing column row"), qPrintable(read.error));
  }

  void missingFileIsReported() {
    const ps::CsvReadResult read = ps::readRunCsv(QStringLiteral("/nonexistent/run.csv"));
    QVERIFY2(read.error.startsWith("cannot read /nonexistent/run.csv"), qPrintable(read.error));
  }
};

QTEST_GUILESS_MAIN(TestCsvRead)
#include "test_csv_read.moc"
