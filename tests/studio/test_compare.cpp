// Controller comparisons (app/studio/compare_job.h, compare_view.h): the background job gives the
// CLI's metrics for the same seed, reports progress, cancels, and the view shows one panel and
// one table row per run.
#include <qcustomplot.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QSignalSpy>
#include <QTableView>
#include <QTemporaryDir>
#include <QtTest>

#include "devices/formats/presets.h"
#include "studio/compare_job.h"
#include "studio/compare_view.h"
#include "studio/run_store.h"
#include "test_support.h"

namespace {

QJsonArray cliCompareRuns(const QStringList& args) {
  QProcess p;
  p.start(QStringLiteral(POSITIONER_CLI), QStringList{"compare", "--json"} + args);
  if (!p.waitForFinished(120000) || p.exitCode() != 0) return {};
  return QJsonDocument::fromJson(p.readAllStandardOutput()).object().value("runs").toArray();
}

ps::CompareOutcome runJob(std::vector<ps::CompareRun> runs) {
  ps::CompareJob job;
  ps::CompareOutcome outcome;
  bool done = false;
  QObject::connect(&job, &ps::CompareJob::finished, [&](const ps::CompareOutcome& o) {
    outcome = o;
    done = true;
  });
  if (job.start(QStringLiteral("test"), std::move(runs)))
    done = QTest::qWaitFor([&] { return done; }, 60000);
  return outcome;
}

std::vector<ps::CompareRun> fig8(std::uint64_t seed, double durationS) {
  std::vector<ps::CompareRun> runs;
  const QString error = ps::paperCompareRuns(ps::loadBuiltinPresets().catalog,
                                             QStringLiteral("fig8"), seed, durationS, &runs);
  return error.isEmpty() ? runs : std::vector<ps::CompareRun>{};
}

ps::Scenario quietTemplate() {
  ps::Scenario s = ps::makeScenario(ps::loadBuiltinPresets().catalog.paperSetup(),
                                    ps::ControllerKind::kSwitching, 0, ps::kNominalPayloadNm, 0.01);
  s.encoder.noiseEnabled = false;
  s.durationS = 20.0;
  return s;
}

}  // namespace

class TestCompare : public QObject {
  Q_OBJECT

 private slots:
  void fig8MetricsEqualTheClis_data() {
    QTest::addColumn<quint64>("seed");
    QTest::addColumn<double>("durationS");
    QTest::newRow("seed 3, 150 s") << quint64(3) << 150.0;
    QTest::newRow("seed 11, 40 s") << quint64(11) << 40.0;
  }
  void fig8MetricsEqualTheClis() {
    QFETCH(quint64, seed);
    QFETCH(double, durationS);
    const QJsonArray cli = cliCompareRuns({"--scenario", "fig8", "--seed", QString::number(seed),
                                           "--duration", QString::number(durationS)});
    QVERIFY2(cli.size() == 5, "positioner-cli compare --json gave no 5 runs (is it built?)");
    const ps::CompareOutcome outcome = runJob(fig8(seed, durationS));
    QCOMPARE(outcome.results.size(), std::size_t(5));
    QVERIFY(!outcome.cancelled);
    for (int i = 0; i < 5; ++i) {
      const QJsonObject c = cli[i].toObject();
      const ps::Scenario& s = outcome.runs[size_t(i)].scenario;
      const ps::Metrics& m = outcome.results[size_t(i)].metrics;
      QCOMPARE(QString::fromStdString(ps::controllerName(s.controller.kind)),
               c["controller"].toString());
      QCOMPARE(s.seed, seed);
      QCOMPARE(m.settled, c["settled"].toBool());
      QCOMPARE(m.settlingTimeS.has_value(), !c["settling_time_s"].isNull());
      if (m.settlingTimeS) QCOMPARE(*m.settlingTimeS, c["settling_time_s"].toDouble());
      QCOMPARE(m.finalErrorCounts, c["final_error_counts"].toDouble());
      QCOMPARE(m.hunting, c["hunting"].toBool());
      QCOMPARE(m.jumps, c["jumps"].toInt());
      QCOMPARE(m.iaeDegS, c["iae_deg_s"].toDouble());
      QCOMPARE(m.peakCurrentA, c["peak_current_a"].toDouble());
      QCOMPARE(outcome.results[size_t(i)].log.size(), std::size_t(std::llround(durationS * 100)));
    }
  }

  void paperFiguresHaveThePapersRuns_data() {
    QTest::addColumn<QString>("figure");
    QTest::addColumn<QStringList>("labels");
    QTest::newRow("fig8") << "fig8"
                          << QStringList{"pid", "cascade", "reset t1", "switching",
                                         "switching-plus"};
    QTest::newRow("fig9") << "fig9" << QStringList{"reset t1", "reset t2", "reset t3", "reset t4"};
    QTest::newRow("fig10") << "fig10"
                           << QStringList{"switching 411.85 Nm",   "switching 200 Nm",
                                          "switching 100 Nm",      "switching-plus 411.85 Nm",
                                          "switching-plus 200 Nm", "switching-plus 100 Nm"};
    QTest::newRow("fig11") << "fig11" << QStringList{"switching 200 Nm", "switching-plus 200 Nm"};
  }
  void paperFiguresHaveThePapersRuns() {
    QFETCH(QString, figure);
    QFETCH(QStringList, labels);
    std::vector<ps::CompareRun> runs;
    QCOMPARE(ps::paperCompareRuns(ps::loadBuiltinPresets().catalog, figure, 5, 30.0, &runs),
             QString());
    QStringList got;
    for (const ps::CompareRun& r : runs) {
      got << r.label;
      QCOMPARE(r.scenario.seed, std::uint64_t(5));
      QCOMPARE(r.scenario.durationS, 30.0);
    }
    QCOMPARE(got, labels);
  }

  void unknownFigureIsRefused() {
    std::vector<ps::CompareRun> runs;
    const QString error =
        ps::paperCompareRuns(ps::loadBuiltinPresets().catalog, "fig12", 1, 10.0, &runs);
    QVERIFY2(error.startsWith("unknown scenario 'fig12'"), qPrintable(error));
    QVERIFY(runs.empty());
  }

  void currentSettingsVaryOnlyTheController() {
    ps::Scenario base = quietTemplate();
    base.controller.gains.kp = 27.0;
    base.payloadNm = 200.0;
    std::vector<ps::CompareRun> runs;
    QCOMPARE(ps::currentSettingsRuns(
                 base, {ps::ControllerKind::kPid, ps::ControllerKind::kSwitchingExact}, &runs),
             QString());
    QCOMPARE(runs.size(), std::size_t(2));
    QCOMPARE(runs[0].label, QStringLiteral("pid"));
    QCOMPARE(runs[1].label, QStringLiteral("switching-exact"));
    QCOMPARE(runs[1].scenario.controller.kind, ps::ControllerKind::kSwitchingExact);
    QCOMPARE(runs[0].scenario.controller.gains.kp, 27.0);
    QCOMPARE(runs[0].scenario.payloadNm, 200.0);
    QCOMPARE(runs[0].scenario.encoder.noiseEnabled, false);
  }

  void currentSettingsRefuseInvalidGains() {
    ps::Scenario base = quietTemplate();
    base.controller.gains.kd = 0.1;  // k_p·k_d = 2.5 < k_i = 4.5
    std::vector<ps::CompareRun> runs;
    const QString error = ps::currentSettingsRuns(base, {ps::ControllerKind::kSwitching}, &runs);
    QVERIFY2(error.startsWith("switching: Assumption 1"), qPrintable(error));
    QVERIFY(ps::currentSettingsRuns(base, {}, &runs).contains("at least one controller"));
    QVERIFY(runs.empty());
  }

  void progressCountsEveryRun() {
    ps::CompareJob job;
    QSignalSpy progress(&job, &ps::CompareJob::progress);
    QSignalSpy finished(&job, &ps::CompareJob::finished);
    QVERIFY(job.start("fig8", fig8(1, 10.0)));
    QVERIFY(job.isRunning());
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 30000);
    QVERIFY(!job.isRunning());
    QCOMPARE(progress.count(), 6);  // 0 of 5 at the start, then one per finished run
    QCOMPARE(progress.first().at(0).toInt(), 0);
    QCOMPARE(progress.last().at(0).toInt(), 5);
    QCOMPARE(progress.last().at(1).toInt(), 5);
  }

  void startIsRefusedWhileRunning() {
    ps::CompareJob job;
    QSignalSpy finished(&job, &ps::CompareJob::finished);
    QVERIFY(job.start("fig8", fig8(1, 10.0)));
    QVERIFY(!job.start("fig8", fig8(1, 10.0)));
    QVERIFY(!ps::CompareJob().start("none", {}));
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 30000);
    QVERIFY(job.start("fig8", fig8(1, 10.0)));  // and allowed again afterwards
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 2, 30000);
  }

  void cancelStopsEarly() {
    const double durationS = 3600.0;
    ps::CompareJob job;
    ps::CompareOutcome outcome;
    QSignalSpy finished(&job, &ps::CompareJob::finished);
    connect(&job, &ps::CompareJob::finished, this,
            [&](const ps::CompareOutcome& o) { outcome = o; });
    QVERIFY(job.start("fig8", fig8(1, durationS)));
    job.cancel();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 30000);
    QVERIFY(outcome.cancelled);
    QCOMPARE(outcome.results.size(), std::size_t(5));
    for (const ps::RunResult& r : outcome.results)
      QVERIFY(r.log.size() < std::size_t(durationS * 100));
  }

  void destroyingARunningJobCancelsAndJoins() {
    int finishedCount = 0;
    {
      ps::CompareJob job;
      connect(&job, &ps::CompareJob::finished, this, [&] { ++finishedCount; });
      QVERIFY(job.start("fig8", fig8(1, 3600.0)));
    }  // the destructor cancels and joins
    QTest::qWait(50);
    QCOMPARE(finishedCount, 0);  // nothing arrives from a destroyed job
  }

  void viewShowsOnePanelAndRowPerRun() {
    ps::CompareView view;
    view.resize(1200, 900);
    view.setSeed(3);
    QSignalSpy finished(&view, &ps::CompareView::finished);
    QCOMPARE(view.run("fig8"), QString());
    QVERIFY(view.isRunning());
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 60000);
    QVERIFY(!view.isRunning());
    QCOMPARE(view.panelCount(), 5);
    QCOMPARE(view.figure()->axisRectCount(), 5);
    QCOMPARE(view.store()->rowCount(), 5);
    const QStringList names{"fig8 pid", "fig8 cascade", "fig8 reset t1", "fig8 switching",
                            "fig8 switching-plus"};
    const ps::CompareOutcome direct = runJob(fig8(3, 150.0));
    QCOMPARE(direct.results.size(), std::size_t(5));
    for (int row = 0; row < 5; ++row) {
      const ps::StoredRun& r = view.store()->at(row);
      QCOMPARE(r.name, names[row]);
      QVERIFY(r.hasLog());
      QCOMPARE(r.metrics.iaeDegS, direct.results[size_t(row)].metrics.iaeDegS);
      QCOMPARE(r.metrics.settled, direct.results[size_t(row)].metrics.settled);
    }
    auto* table = view.findChild<QTableView*>();
    QVERIFY(table && table->model() == view.store());
  }

  void viewComparesCurrentSettingsForCheckedControllers() {
    ps::CompareView view;
    view.setCurrentScenario(quietTemplate());
    view.setControllers({ps::ControllerKind::kPid, ps::ControllerKind::kSwitching});
    view.setDurationS(20.0);
    QSignalSpy finished(&view, &ps::CompareView::finished);
    QCOMPARE(view.run(ps::kCurrentSettingsName), QString());
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 60000);
    QCOMPARE(view.panelCount(), 2);
    QCOMPARE(view.store()->at(0).name, QStringLiteral("current pid"));
    QCOMPARE(view.store()->at(1).scenario.controller.kind, ps::ControllerKind::kSwitching);
    QCOMPARE(view.store()->at(1).scenario.durationS, 20.0);
    QCOMPARE(view.store()->at(1).scenario.encoder.noiseEnabled, false);
  }

  void viewRefusesBadInput_data() {
    QTest::addColumn<QString>("scenario");
    QTest::addColumn<QString>("seed");
    QTest::addColumn<QString>("expected");
    QTest::newRow("unknown scenario") << "fig12"
                                      << "1"
                                      << "unknown scenario 'fig12'";
    QTest::newRow("seed text") << "fig8"
                               << "abc"
                               << "seed must be an integer 0..";
    QTest::newRow("negative seed") << "fig8"
                                   << "-1"
                                   << "seed must be an integer 0..";
    QTest::newRow("seed too big") << "fig8"
                                  << "9007199254740992"
                                  << "seed must be an integer";
  }
  void viewRefusesBadInput() {
    QFETCH(QString, scenario);
    QFETCH(QString, seed);
    QFETCH(QString, expected);
    ps::CompareView view;
    view.findChild<QLineEdit*>()->setText(seed);
    QSignalSpy message(&view, &ps::CompareView::message);
    const QString error = view.run(scenario);
    QVERIFY2(error.startsWith(expected), qPrintable(error));
    QVERIFY(!view.isRunning());
    QCOMPARE(message.count(), 1);
    QCOMPARE(view.panelCount(), 0);
  }

  void exportFigureWritesAPicture() {
    ps::CompareView view;
    view.resize(1200, 900);
    QTemporaryDir dir;
    QVERIFY(view.exportFigure(dir.filePath("none.png")).startsWith("nothing to export"));
    view.setDurationS(10.0);
    QSignalSpy finished(&view, &ps::CompareView::finished);
    QCOMPARE(view.run("fig9"), QString());
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 60000);
    for (const char* name : {"fig9.png", "fig9.pdf", "fig9.svg"})
      QCOMPARE(view.exportFigure(dir.filePath(name)), QString());
    const QImage image(dir.filePath("fig9.png"));
    QVERIFY(image.width() >= 600 && image.height() >= 300);
    QSet<QRgb> colours;
    for (int y = 0; y < image.height(); y += 7)
      for (int x = 0; x < image.width(); x += 7) colours.insert(image.pixel(x, y));
    QVERIFY(colours.size() > 3);  // axes, traces and text, not a blank page
    QVERIFY(QFileInfo(dir.filePath("fig9.pdf")).size() > 1000);
    QVERIFY(QFileInfo(dir.filePath("fig9.svg")).size() > 1000);
  }
};

QTEST_MAIN(TestCompare)
#include "test_compare.moc"
