// RunStore (app/studio/run_store.h): rows and columns of runs, sorting, the bound on kept logs.
#include <qcustomplot.h>

#include <QItemSelectionModel>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "devices/formats/csv_read.h"
#include "devices/formats/presets.h"
#include "studio/run_list_panel.h"
#include "studio/run_store.h"
#include "test_support.h"

namespace {

ps::StoredRun makeRun(const QString& name, double settlingS, double iae, std::size_t samples,
                      ps::ControllerKind kind = ps::ControllerKind::kSwitching) {
  ps::StoredRun r;
  r.name = name;
  r.source = QStringLiteral("compare fig8");
  r.endReason = QStringLiteral("completed");
  r.scenario.controller.kind = kind;
  r.scenario.theta0Deg = 0.01;
  r.metrics.settled = settlingS >= 0;
  if (settlingS >= 0) r.metrics.settlingTimeS = settlingS;
  r.metrics.iaeDegS = iae;
  r.metrics.finalErrorCounts = -1.0;
  r.metrics.settledTrue = settlingS >= 0;
  r.metrics.jumps = 12;
  r.metrics.peakCurrentA = 1.234;
  if (samples > 0) {
    auto log = std::make_shared<std::vector<ps::Sample>>();
    for (std::size_t k = 0; k < samples; ++k)
      log->push_back({double(k) * ps::kSampleTimeS, 0, 0, 0, 0, 0, 0, 0, 1});
    r.log = log;
  }
  return r;
}

QString cell(const ps::RunStore& store, int row, int column) {
  return store.data(store.index(row, column), Qt::DisplayRole).toString();
}

QStringList columnTexts(const ps::RunStore& store, int col) {
  QStringList out;
  for (int r = 0; r < store.rowCount(); ++r) out << cell(store, r, col);
  return out;
}

// A real run of the simulated rig, as a comparison would store it.
ps::StoredRun simulatedRun(const QString& name, ps::ControllerKind kind) {
  ps::StoredRun r;
  r.name = name;
  r.source = QStringLiteral("compare current");
  r.endReason = QStringLiteral("completed");
  r.scenario = ps::makeScenario(ps::loadBuiltinPresets().catalog.paperSetup(), kind, 0,
                                ps::kNominalPayloadNm, 0.01);
  r.scenario.durationS = 15.0;
  r.scenario.seed = 4;
  ps::RunResult result = ps::runScenario(r.scenario);
  r.metrics = result.metrics;
  r.log = std::make_shared<std::vector<ps::Sample>>(std::move(result.log));
  return r;
}

}  // namespace

class TestRunStore : public QObject {
  Q_OBJECT

 private slots:
  void rowsAndColumnsShowTheMetrics() {
    ps::RunStore store;
    QSignalSpy inserted(&store, &QAbstractItemModel::rowsInserted);
    const int id = store.add(makeRun("fig8 switching", 17.25, 0.0123, 10));
    store.add(makeRun("fig8 pid", -1, 0.5, 10, ps::ControllerKind::kPid));
    QCOMPARE(inserted.count(), 2);
    QCOMPARE(store.rowCount(), 2);
    QCOMPARE(store.columnCount(), int(ps::RunStore::kColumnCount));
    QCOMPARE(store.columnCount(), 15);
    QCOMPARE(store.data(store.index(0, 0), ps::RunStore::kRunIdRole).toInt(), id);
    QCOMPARE(cell(store, 0, ps::RunStore::kRun), QStringLiteral("fig8 switching"));
    QCOMPARE(cell(store, 0, ps::RunStore::kController), QStringLiteral("switching"));
    QCOMPARE(cell(store, 0, ps::RunStore::kPayload), QStringLiteral("411.85"));
    QCOMPARE(cell(store, 0, ps::RunStore::kTheta0), QStringLiteral("0.0100"));
    QCOMPARE(cell(store, 0, ps::RunStore::kSettled), QStringLiteral("yes"));
    QCOMPARE(cell(store, 0, ps::RunStore::kSettlingTime), QStringLiteral("17.25"));
    QCOMPARE(cell(store, 0, ps::RunStore::kSettledTrue), QStringLiteral("yes"));
    QCOMPARE(cell(store, 0, ps::RunStore::kOnTarget), QStringLiteral("no"));
    QCOMPARE(cell(store, 0, ps::RunStore::kFinalError), QStringLiteral("-1"));
    QCOMPARE(cell(store, 0, ps::RunStore::kJumps), QStringLiteral("12"));
    QCOMPARE(cell(store, 0, ps::RunStore::kIae), QStringLiteral("0.0123"));
    QCOMPARE(cell(store, 0, ps::RunStore::kPeakCurrent), QStringLiteral("1.234"));
    QCOMPARE(cell(store, 0, ps::RunStore::kEndReason), QStringLiteral("compare fig8: completed"));
    QCOMPARE(cell(store, 1, ps::RunStore::kSettled), QStringLiteral("no"));
    QCOMPARE(cell(store, 1, ps::RunStore::kSettlingTime), QStringLiteral("–"));
  }

  void headersCarryUnits_data() {
    QTest::addColumn<int>("column");
    QTest::addColumn<QString>("title");
    QTest::newRow("payload") << int(ps::RunStore::kPayload) << "Payload (Nm)";
    QTest::newRow("theta0") << int(ps::RunStore::kTheta0) << "θ₀ (deg)";
    QTest::newRow("setpoint") << int(ps::RunStore::kSetpoint) << "θ_d (deg)";
    QTest::newRow("settling") << int(ps::RunStore::kSettlingTime) << "Settling time (s)";
    QTest::newRow("final error") << int(ps::RunStore::kFinalError) << "Final error (counts)";
    QTest::newRow("iae") << int(ps::RunStore::kIae) << "IAE (deg·s)";
    QTest::newRow("peak") << int(ps::RunStore::kPeakCurrent) << "Peak current (A)";
  }
  void headersCarryUnits() {
    QFETCH(int, column);
    QFETCH(QString, title);
    ps::RunStore store;
    QCOMPARE(store.headerData(column, Qt::Horizontal, Qt::DisplayRole).toString().simplified(),
             title);
  }

  void sessionRunBecomesARow() {
    ps::SessionRun run;
    run.id = 7;
    run.scenario.controller.kind = ps::ControllerKind::kReset;
    run.scenario.controller.resetTuning = 3;
    run.scenario.setpointDeg = 0.5;
    run.endReason = QStringLiteral("superseded by run 8");
    run.result.log.resize(42);
    run.result.metrics.hunting = true;
    ps::RunStore store;
    const int id = store.addSessionRun(run);
    const ps::StoredRun* stored = store.find(id);
    QVERIFY(stored);
    QCOMPARE(stored->log->size(), std::size_t(42));
    QCOMPARE(cell(store, 0, ps::RunStore::kRun), QStringLiteral("run 7"));
    QCOMPARE(cell(store, 0, ps::RunStore::kController), QStringLiteral("reset t3"));
    QCOMPARE(cell(store, 0, ps::RunStore::kSetpoint), QStringLiteral("0.5000"));
    QCOMPARE(cell(store, 0, ps::RunStore::kHunting), QStringLiteral("yes"));
    QCOMPARE(cell(store, 0, ps::RunStore::kEndReason), QStringLiteral("superseded by run 8"));
  }

  void sortsByColumn_data() {
    QTest::addColumn<int>("column");
    QTest::addColumn<int>("order");
    QTest::addColumn<QStringList>("names");
    QTest::newRow("settling ascending, unsettled last")
        << int(ps::RunStore::kSettlingTime) << int(Qt::AscendingOrder)
        << QStringList{"b", "c", "a"};
    QTest::newRow("settling descending") << int(ps::RunStore::kSettlingTime)
                                         << int(Qt::DescendingOrder) << QStringList{"a", "c", "b"};
    QTest::newRow("iae ascending")
        << int(ps::RunStore::kIae) << int(Qt::AscendingOrder) << QStringList{"c", "a", "b"};
    QTest::newRow("controller by name")
        << int(ps::RunStore::kController) << int(Qt::AscendingOrder) << QStringList{"c", "a", "b"};
    QTest::newRow("run id descending")
        << int(ps::RunStore::kRun) << int(Qt::DescendingOrder) << QStringList{"c", "b", "a"};
  }
  void sortsByColumn() {
    QFETCH(int, column);
    QFETCH(int, order);
    QFETCH(QStringList, names);
    ps::RunStore store;
    store.add(makeRun("a", -1, 0.2, 0, ps::ControllerKind::kPid));
    store.add(makeRun("b", 9.5, 0.3, 0, ps::ControllerKind::kSwitching));
    store.add(makeRun("c", 40.0, 0.1, 0, ps::ControllerKind::kCascade));
    store.sort(column, static_cast<Qt::SortOrder>(order));
    QCOMPARE(columnTexts(store, ps::RunStore::kRun), names);
  }

  void selectionFollowsSortedRows() {
    ps::RunStore store;
    store.add(makeRun("a", 30.0, 0.2, 0));
    const int idB = store.add(makeRun("b", 10.0, 0.3, 0));
    store.add(makeRun("c", 20.0, 0.1, 0));
    QItemSelectionModel selection(&store);
    selection.select(store.index(1, 0), QItemSelectionModel::Select | QItemSelectionModel::Rows);
    store.sort(ps::RunStore::kSettlingTime, Qt::AscendingOrder);
    const QModelIndexList rows = selection.selectedRows();
    QCOMPARE(rows.size(), 1);
    QCOMPARE(rows.front().row(), 0);
    QCOMPARE(store.data(rows.front(), ps::RunStore::kRunIdRole).toInt(), idB);
  }

  void keepsTheLogsOfTheNewestRunsOnly() {
    ps::RunStore store(3, 1'000'000, 100);
    QList<int> ids;
    for (int i = 0; i < 5; ++i) ids << store.add(makeRun(QString::number(i), 1.0 + i, 0.1, 100));
    QCOMPARE(store.size(), 5);
    QCOMPARE(store.logsKept(), 3);
    QCOMPARE(store.logSamplesKept(), std::size_t(300));
    QVERIFY(!store.find(ids[0])->log && !store.find(ids[1])->log);
    for (int i = 2; i < 5; ++i) QVERIFY(store.find(ids[i])->hasLog());
    QCOMPARE(*store.find(ids[0])->metrics.settlingTimeS, 1.0);  // metrics stay
    QVERIFY(store.data(store.index(0, 0), Qt::ToolTipRole).toString().contains("metrics only"));
  }

  void keepsTheLogSampleBudget() {
    ps::RunStore store(20, 250, 100);
    store.add(makeRun("a", 1, 0.1, 100));
    store.add(makeRun("b", 1, 0.1, 100));
    QCOMPARE(store.logsKept(), 2);
    store.add(makeRun("c", 1, 0.1, 100));
    QCOMPARE(store.logsKept(), 2);
    QCOMPARE(store.logSamplesKept(), std::size_t(200));
    const int big = store.add(makeRun("d", 1, 0.1, 1000));  // the newest keeps its log anyway
    QCOMPARE(store.logsKept(), 1);
    QVERIFY(store.find(big)->hasLog());
  }

  void droppedLogsAreStillReadableByTheirHolders() {
    ps::RunStore store(1, 1'000'000, 100);
    const int first = store.add(makeRun("a", 1, 0.1, 50));
    const ps::SharedLog held = store.find(first)->log;
    store.add(makeRun("b", 1, 0.1, 50));
    QVERIFY(!store.find(first)->log);
    QCOMPARE(held->size(), std::size_t(50));
  }

  void removesTheOldestRowsBeyondTheRowBound() {
    ps::RunStore store(20, 1'000'000, 4);
    for (int i = 0; i < 6; ++i) store.add(makeRun(QString::number(i), 1.0, 0.1, 0));
    QCOMPARE(store.size(), 4);
    QCOMPARE(columnTexts(store, ps::RunStore::kRun), (QStringList{"2", "3", "4", "5"}));
  }

  void panelExportsTheSelectedRunAsCsv() {
    ps::RunStore store;
    ps::RunListPanel panel(&store);
    const ps::StoredRun run = simulatedRun("run 1", ps::ControllerKind::kSwitching);
    const int id = store.add(run);
    panel.selectRuns({id});
    QCOMPARE(panel.selectedRunIds(), QList<int>{id});
    QTemporaryDir dir;
    const QString path = dir.filePath("run1.csv");
    QCOMPARE(panel.exportSelectedCsv(path), QString());
    const ps::CsvReadResult read = ps::readRunCsv(path);
    QVERIFY2(read.ok(), qPrintable(read.error));
    for (const char* key : ps::test::kCsvHeaderKeys)
      QVERIFY2(read.value(QLatin1String(key)).has_value(), key);
    QCOMPARE(read.value("controller").value_or(QString()), QStringLiteral("switching"));
    QCOMPARE(read.value("seed").value_or(QString()), QStringLiteral("4"));
    QCOMPARE(read.samples.size(), run.log->size());
    QCOMPARE(read.samples.back().thetaMeasDeg, run.log->back().thetaMeasDeg);
    QCOMPARE(read.metrics.iaeDegS, run.metrics.iaeDegS);
    QCOMPARE(read.metrics.settled, run.metrics.settled);
  }

  void panelRefusesExportWithoutOneRunWithALog() {
    ps::RunStore store(1, 1'000'000, 100);
    ps::RunListPanel panel(&store);
    const int a = store.add(makeRun("a", 1.0, 0.1, 10));
    const int b = store.add(makeRun("b", 1.0, 0.1, 10));  // a's log is dropped
    QTemporaryDir dir;
    QSignalSpy message(&panel, &ps::RunListPanel::message);
    QVERIFY(panel.exportSelectedCsv(dir.filePath("x.csv")).contains("exactly one"));
    panel.selectRuns({a, b});
    QVERIFY(panel.exportSelectedCsv(dir.filePath("x.csv")).contains("exactly one"));
    panel.selectRuns({a});
    QVERIFY(panel.exportSelectedCsv(dir.filePath("x.csv")).contains("metrics only"));
    panel.selectRuns({b});
    QVERIFY(!panel.exportSelectedCsv(dir.filePath("no/such/folder/x.csv")).isEmpty());
    QVERIFY(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden).isEmpty());  // nothing written
    QCOMPARE(message.count(), 4);
    QCOMPARE(message.last().at(0).toString(), QStringLiteral("error"));
  }

  void panelLoadsACsvBackAsARun() {
    QTemporaryDir dir;
    const ps::StoredRun run = simulatedRun("run 1", ps::ControllerKind::kPid);
    ps::RunResult result{run.metrics, *run.log};
    QVERIFY(ps::writeRunCsv(dir.filePath("pid.csv"), run.scenario, result).ok);
    ps::RunStore store;
    ps::RunListPanel panel(&store);
    QCOMPARE(panel.loadCsv(dir.filePath("pid.csv")), QString());
    QCOMPARE(store.size(), 1);
    const ps::StoredRun& loaded = store.at(0);
    QCOMPARE(loaded.name, QStringLiteral("pid.csv"));
    QCOMPARE(loaded.scenario.controller.kind, ps::ControllerKind::kPid);
    QCOMPARE(loaded.metrics.iaeDegS, run.metrics.iaeDegS);
    QCOMPARE(loaded.metrics.settlingTimeS, run.metrics.settlingTimeS);
    QCOMPARE(loaded.log->size(), run.log->size());
    QVERIFY(cell(store, 0, ps::RunStore::kEndReason).startsWith("file: "));
    QCOMPARE(panel.selectedRunIds(), QList<int>{loaded.id});  // selected, ready to overlay
  }

  void panelLoadsNothingFromAMalformedCsv() {
    QTemporaryDir dir;
    QFile file(dir.filePath("bad.csv"));
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write("# controller: pid\r\nt_s,theta\r\n0,1\r\n");
    file.close();
    ps::RunStore store;
    ps::RunListPanel panel(&store);
    const QString error = panel.loadCsv(file.fileName());
    QVERIFY2(error.contains("line 2: column 2 is 'theta'"), qPrintable(error));
    QCOMPARE(store.size(), 0);
  }

  void panelOverlaysTheSelectedRunsWithLogs() {
    ps::RunStore store(2, 1'000'000, 100);
    ps::RunListPanel panel(&store);
    const int a = store.add(makeRun("a", 1.0, 0.1, 10));  // its log gets dropped
    const int b = store.add(simulatedRun("b", ps::ControllerKind::kPid));
    const int c = store.add(simulatedRun("c", ps::ControllerKind::kSwitching));
    QVERIFY(panel.overlaySelected().contains("select one or more"));
    panel.selectRuns({a});
    QVERIFY(panel.overlaySelected().contains("metrics only"));
    panel.selectRuns({a, b, c});
    QCOMPARE(panel.overlaySelected(), QString());
    QCOMPARE(panel.overlaidRunIds(), (QList<int>{b, c}));
    int legendRuns = 0;
    for (int i = 0; i < panel.overlayPlot()->graphCount(); ++i)
      legendRuns += panel.overlayPlot()->graph(i)->name().startsWith("b ·") ||
                    panel.overlayPlot()->graph(i)->name().startsWith("c ·");
    QCOMPARE(legendRuns, 2);
  }

  void clearEmptiesTheStore() {
    ps::RunStore store;
    store.add(makeRun("a", 1, 0.1, 10));
    store.clear();
    QCOMPARE(store.rowCount(), 0);
    QCOMPARE(store.logsKept(), 0);
  }
};

QTEST_MAIN(TestRunStore)
#include "test_run_store.moc"
