// The velocity sweep through the live session on the simulated rig (unpaced): its refusals, its
// end reasons (completed, cancelled, emergency stop), the hold after it, its progress.
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "devices/formats/presets.h"
#include "devices/simulated_rig.h"
#include "session/session.h"

namespace {

ps::SweepPlan shortPlan() {
  ps::SweepPlan plan;
  plan.velocitiesDegS = {0.5, -0.5, 0.9, -0.9};
  plan.settleS = 0.5;
  plan.windowMinS = 1.0;
  plan.windowTravelDeg = 0.0;  // windows of exactly 1 s
  return plan;
}

struct Fixture {
  Fixture() {
    const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
    const ps::PaperSetup setup = presets.catalog.paperSetup();
    settings.scenario = ps::makeScenario(setup, ps::ControllerKind::kSwitching, 0,
                                         ps::kNominalPayloadNm, setup.theta0Deg);
    settings.scenario.encoder.noiseEnabled = false;  // determinism
    settings.pacing = ps::Pacing::kAsFastAsPossible;
    settings.limits = {-20.0, 20.0};
    settings.liveLogPath = dir.filePath(QStringLiteral("live.csv"));
    QObject::connect(&session, &ps::Session::message,
                     [this](const QString& level, const QString& text) {
                       if (level == QLatin1String("error")) errors << text;
                     });
    const ps::Scenario s = settings.scenario;
    session.start([s] { return std::make_unique<ps::SimulatedRig>(s); }, settings);
  }
  [[nodiscard]] bool connected() const {
    return session.status().rigState == ps::RigState::kDisabled;
  }
  [[nodiscard]] bool enabled() const { return session.status().rigState == ps::RigState::kEnabled; }
  void enableAndSweep(const ps::SweepPlan& plan) {
    session.applyTogether([&] {
      session.enable();
      session.startSweep(plan);
    });
  }

  QTemporaryDir dir;
  ps::SessionSettings settings;
  ps::Session session;
  QStringList errors;
};

ps::SweepOutcome outcomeOf(const QSignalSpy& spy) {
  return spy.isEmpty() ? ps::SweepOutcome{} : spy.first().first().value<ps::SweepOutcome>();
}

}  // namespace

class TestSessionSweep : public QObject {
  Q_OBJECT

 private slots:
  void refusedWhileDisabled() {
    Fixture f;
    QTRY_VERIFY(f.connected());
    QSignalSpy finished(&f.session, &ps::Session::sweepFinished);
    f.session.startSweep(shortPlan());
    QTRY_VERIFY(!f.errors.isEmpty());
    QVERIFY2(f.errors.last().contains("sweep refused: the motor is off"),
             qPrintable(f.errors.last()));
    QTest::qWait(50);
    QVERIFY(!f.session.status().sweep.active);
    QCOMPARE(finished.size(), 0);
  }

  void invalidPlanIsRefused() {
    Fixture f;
    QTRY_VERIFY(f.connected());
    ps::SweepPlan plan = shortPlan();
    plan.velocitiesDegS = {0.2, 0.4};
    f.session.startSweep(plan);
    QCOMPARE(f.errors.size(), 1);  // at once, on the caller's thread
    QVERIFY2(f.errors.first().contains("sweep refused: ") &&
                 f.errors.first().contains("both directions"),
             qPrintable(f.errors.first()));
  }

  void pathOutsideTheSoftLimitsIsRefused() {
    Fixture f;
    QTRY_VERIFY(f.connected());
    ps::SessionSettings narrow = f.settings;
    narrow.limits = {-0.5, 0.5};
    f.session.setSettings(narrow);
    QSignalSpy finished(&f.session, &ps::Session::sweepFinished);
    f.enableAndSweep(shortPlan());  // 0.5 deg/s for 1.5 s: 0.75 deg out
    QTRY_VERIFY(!f.errors.isEmpty());
    QVERIFY2(f.errors.last().contains("outside the soft limits"), qPrintable(f.errors.last()));
    QVERIFY(f.enabled());
    QCOMPARE(finished.size(), 0);
  }

  void completesWithEveryPoint() {
    Fixture f;
    QTRY_VERIFY(f.connected());
    QSignalSpy finished(&f.session, &ps::Session::sweepFinished);
    f.enableAndSweep(shortPlan());
    QTRY_COMPARE_WITH_TIMEOUT(finished.size(), 1, 10000);
    const ps::SweepOutcome outcome = outcomeOf(finished);
    QCOMPARE(outcome.endReason, QString("completed"));
    QVERIFY2(f.errors.isEmpty(), qPrintable(f.errors.join('\n')));
    QCOMPARE(outcome.points.size(), std::size_t{4});
    for (const ps::SweepPoint& p : outcome.points) {
      QVERIFY2(
          std::abs(p.meanOmegaDegS - p.omegaTargetDegS) < 0.1 * std::abs(p.omegaTargetDegS),
          qPrintable(QString("target %1 mean %2").arg(p.omegaTargetDegS).arg(p.meanOmegaDegS)));
      QCOMPARE(p.samples.size(), std::size_t{150});  // 0.5 s settle + 1 s window at 100 Hz
    }
  }

  void holdsPositionAfterCompletion() {
    Fixture f;
    QTRY_VERIFY(f.connected());
    QSignalSpy finished(&f.session, &ps::Session::sweepFinished);
    f.enableAndSweep(shortPlan());
    QTRY_COMPARE_WITH_TIMEOUT(finished.size(), 1, 10000);
    const double endDeg = outcomeOf(finished).points.back().samples.back().thetaMeasDeg;
    const double startS = f.session.status().timeS;
    QTRY_VERIFY(f.session.status().timeS > startS + 5.0);  // five simulated seconds on
    const ps::LoopStatus s = f.session.status();
    QVERIFY(f.enabled());
    QVERIFY(!s.sweep.active);
    // The setpoint is where the sweep left the shaft (within its last period's travel) and
    // the position controller holds it there.
    QVERIFY2(std::abs(s.setpointDeg - endDeg) < 0.02, qPrintable(QString::number(s.setpointDeg)));
    QVERIFY2(std::abs(s.thetaMeasDeg - s.setpointDeg) < 0.05,
             qPrintable(QString("theta %1 setpoint %2").arg(s.thetaMeasDeg).arg(s.setpointDeg)));
  }

  void cancelEndsItWithTheFinishedPoints() {
    Fixture f;
    f.settings.pacing = ps::Pacing::kTimes10;
    f.session.setSettings(f.settings);
    QTRY_VERIFY(f.connected());
    QSignalSpy finished(&f.session, &ps::Session::sweepFinished);
    f.enableAndSweep(shortPlan());
    QTRY_VERIFY_WITH_TIMEOUT(f.session.status().sweep.point >= 1, 5000);
    QCOMPARE(f.session.status().sweep.points, std::size_t{4});
    QVERIFY(f.session.status().sweep.active);
    f.session.cancelSweep();
    QTRY_COMPARE(finished.size(), 1);
    const ps::SweepOutcome outcome = outcomeOf(finished);
    QCOMPARE(outcome.endReason, QString("cancelled"));
    QVERIFY(!outcome.points.empty() && outcome.points.size() < 4);
    QVERIFY(f.enabled());  // the motor stays on, holding
    QTRY_VERIFY(!f.session.status().sweep.active);
  }

  void movesAreRefusedWhileItRuns() {
    Fixture f;
    f.settings.pacing = ps::Pacing::kTimes10;
    f.session.setSettings(f.settings);
    QTRY_VERIFY(f.connected());
    f.enableAndSweep(shortPlan());
    QTRY_VERIFY(f.session.status().sweep.active);
    f.session.moveTo(1.0);
    QTRY_VERIFY(!f.errors.isEmpty());
    QVERIFY2(f.errors.last().contains("a velocity sweep is running"), qPrintable(f.errors.last()));
    QVERIFY(f.session.status().sweep.active);
    QCOMPARE(f.session.status().activeRunId, 0);
  }

  void emergencyStopOrDisableEndsIt_data() {
    QTest::addColumn<bool>("emergency");
    QTest::addColumn<QString>("reason");
    QTest::newRow("emergency stop") << true << "emergency stop";
    QTest::newRow("disable") << false << "motor disabled";
  }
  void emergencyStopOrDisableEndsIt() {
    QFETCH(bool, emergency);
    QFETCH(QString, reason);
    Fixture f;
    f.settings.pacing = ps::Pacing::kTimes10;
    f.session.setSettings(f.settings);
    QTRY_VERIFY(f.connected());
    QSignalSpy finished(&f.session, &ps::Session::sweepFinished);
    f.enableAndSweep(shortPlan());
    QTRY_VERIFY(f.session.status().sweep.active);
    if (emergency)
      f.session.emergencyStop();
    else
      f.session.disable();
    QTRY_COMPARE(finished.size(), 1);
    QCOMPARE(outcomeOf(finished).endReason, reason);
    QTRY_VERIFY(!f.enabled());
  }
};

QTEST_MAIN(TestSessionSweep)
#include "test_session_sweep.moc"
