// The live loop on its own, thread-free: the hold at rest on the shaft's count, moves, jogs, the
// soft limits, bumpless switching, the sweep; and the acceptance test of one closed loop for
// batch and live: the live loop over the simulated rig, unpaced, writes positioner-cli's log.
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "cli/cli_options.h"
#include "devices/formats/csv_log.h"
#include "devices/formats/presets.h"
#include "devices/simulated_rig.h"
#include "experiment/live_loop.h"
#include "experiment/runner.h"
#include "model/encoder.h"
#include "process_support.h"
#include "test_support.h"

namespace {

using ps::CommandContext;
using ps::LiveEvent;
using ps::LiveLoop;
using ps::RigReading;
namespace live = ps::live;

constexpr CommandContext kMotorOn{true, false};
constexpr CommandContext kMotorOff{false, false};
constexpr double kLimitDeg = 0.05;

ps::LiveLoopSettings loopSettings(ps::ControllerKind kind = ps::ControllerKind::kSwitching) {
  ps::LiveLoopSettings s;
  s.controller.kind = kind;
  s.limits = {-kLimitDeg, kLimitDeg};
  return s;
}

RigReading at(double thetaDeg, double omegaDegS = 0.0) {
  return {thetaDeg, omegaDegS, thetaDeg, 0.0};
}

template <class E>
std::vector<E> eventsOf(const std::vector<LiveEvent>& events) {
  std::vector<E> found;
  for (const LiveEvent& e : events)
    if (const E* x = std::get_if<E>(&e)) found.push_back(*x);
  return found;
}

// A loop whose motor came on `restPeriods` after the start with the shaft at `thetaDeg`.
LiveLoop holdingAt(double thetaDeg, int restPeriods = ps::ShaftCountEstimator::kWindow) {
  LiveLoop loop(loopSettings());
  loop.startAt(at(thetaDeg));
  for (int k = 0; k < restPeriods; ++k) (void)loop.period(at(thetaDeg), false);
  (void)loop.apply(live::MotorOn{}, kMotorOn);
  (void)loop.period(at(thetaDeg), true);
  return loop;
}

// The CSV log lines of a file but the two that name the moment and the command line.
QStringList comparableLines(const QString& path) {
  QStringList lines;
  for (const QString& line : ps::test::csvLines(path))
    if (!line.startsWith(QLatin1String("# start_time_utc:")) &&
        !line.startsWith(QLatin1String("# command:")))
      lines << line;
  return lines;
}

}  // namespace

class TestLiveLoop : public QObject {
  Q_OBJECT
 private slots:
  void motorOffCommandsNoCurrent() {
    LiveLoop loop(loopSettings());
    loop.startAt(at(0.01));
    const ps::LivePeriod p = loop.period(at(0.01), false);
    QCOMPARE(p.driveCurrentA, 0.0);
    QCOMPARE(p.sample.currentA, 0.0);
    QCOMPARE(p.sample.setpointDeg, 0.01);
    QCOMPARE(loop.timeS(), ps::kSampleTimeS);
    const auto refused = eventsOf<live::Refused>(loop.apply(live::MoveTo{0.0}, kMotorOff));
    QCOMPARE(refused.size(), std::size_t{1});
    QCOMPARE(refused[0].why, ps::Refusal::kMotorOff);
  }

  // With a count of flicker either side, the motor comes on holding the count the shaft rests
  // at, not the last reading.
  void motorOnHoldsTheShaftsCount() {
    const double restDeg = ps::degFromCounts(29);
    LiveLoop loop(loopSettings());
    loop.startAt(at(restDeg));
    const int flicker[] = {0, 1, 0, -1, 0, 1};
    for (int k = 0; k < ps::ShaftCountEstimator::kWindow; ++k)
      (void)loop.period(at(restDeg + ps::degFromCounts(flicker[k % 6])), false);
    (void)loop.apply(live::MotorOn{}, kMotorOn);
    const double readingDeg = restDeg + ps::degFromCounts(1);
    const ps::LivePeriod p = loop.period(at(readingDeg), true);
    QCOMPARE(loop.setpointDeg(), restDeg);
    QCOMPARE(p.sample.setpointDeg, restDeg);
    // The controller restarted on this reading and the held count: as a fresh one would.
    auto fresh = ps::makeController(loopSettings().controller);
    fresh->reset({readingDeg, 0.0, restDeg}, std::nullopt);
    const ps::ControlOutput out = fresh->step({readingDeg, 0.0, restDeg});
    QCOMPARE(p.sample.currentA, out.currentA);
    QCOMPARE(p.driveCurrentA,
             ps::driveCurrentA(out.currentA, ps::kGravityCompensationA, readingDeg));
  }

  // Before the window is full there is no rest estimate: the hold takes the reading.
  void motorOnEarlyHoldsTheReading() {
    const LiveLoop loop = holdingAt(ps::degFromCounts(10), 3);
    QCOMPARE(loop.setpointDeg(), ps::degFromCounts(10));
  }

  void moveStartsAtTheNextReading() {
    LiveLoop loop = holdingAt(0.01);
    QVERIFY(loop.apply(live::MoveTo{0.002}, kMotorOn).empty());
    QCOMPARE(loop.setpointDeg(), 0.01);  // not before the reading
    const ps::LivePeriod p = loop.period(at(0.0101, 0.02), true);
    const auto started = eventsOf<live::MoveStarted>(p.events);
    QCOMPARE(started.size(), std::size_t{1});
    QCOMPARE(started[0].setpointDeg, 0.002);
    QVERIFY(!started[0].phi0A.has_value());
    QCOMPARE(started[0].reading.thetaMeasDeg, 0.0101);
    QCOMPARE(p.sample.setpointDeg, 0.002);
    auto fresh = ps::makeController(loopSettings().controller);
    fresh->reset({0.0101, 0.02, 0.002}, std::nullopt);
    QCOMPARE(p.sample.currentA, fresh->step({0.0101, 0.02, 0.002}).currentA);
  }

  // Relative moves count from a move not yet started: they add up within one period.
  void relativeMovesAddUp() {
    LiveLoop loop = holdingAt(0.01);
    (void)loop.apply(live::MoveTo{0.01}, kMotorOn);
    (void)loop.apply(live::MoveBy{0.005}, kMotorOn);
    (void)loop.apply(live::StepJog{3}, kMotorOn);
    const auto started = eventsOf<live::MoveStarted>(loop.period(at(0.01), true).events);
    QCOMPARE(started.size(), std::size_t{1});
    QCOMPARE(started[0].setpointDeg, 0.01 + 0.005 + ps::degFromCounts(3));
  }

  void targetsOutsideTheSoftLimitsAreRefused_data() {
    QTest::addColumn<double>("targetDeg");
    QTest::newRow("above") << 0.2;
    QTest::newRow("below") << -0.0500001;
    QTest::newRow("nan") << std::nan("");
  }
  void targetsOutsideTheSoftLimitsAreRefused() {
    QFETCH(double, targetDeg);
    LiveLoop loop = holdingAt(0.01);
    const auto refused = eventsOf<live::Refused>(loop.apply(live::MoveTo{targetDeg}, kMotorOn));
    QCOMPARE(refused.size(), std::size_t{1});
    QCOMPARE(refused[0].why, ps::Refusal::kTargetOutsideLimits);
    QCOMPARE(refused[0].limits.maxDeg, kLimitDeg);
    QVERIFY(refused[0].targetDeg == targetDeg || std::isnan(targetDeg));
    QVERIFY(eventsOf<live::MoveStarted>(loop.period(at(0.01), true).events).empty());
    QCOMPARE(loop.setpointDeg(), 0.01);
  }

  // The setpoint ramps by v·T_s a period, stops at the limit and the jog ends in a hold there
  // that starts from the jog's last φ.
  void jogRampsAndStopsAtTheSoftLimit() {
    LiveLoop loop = holdingAt(0.0);
    const auto ends = eventsOf<live::RunEnds>(loop.apply(live::Jog{0.5}, kMotorOn));
    QCOMPARE(ends.size(), std::size_t{1});
    QCOMPARE(ends[0].reason, ps::RunEndReason::kSupersededByJog);
    double expectedDeg = 0.0;
    double lastPhiA = 0.0;
    for (int k = 0; k < 10; ++k) {
      expectedDeg += 0.5 * ps::kSampleTimeS;
      const ps::LivePeriod p = loop.period(at(0.0), true);
      QCOMPARE(p.sample.setpointDeg, expectedDeg);
      QVERIFY(p.events.empty());
      lastPhiA = p.sample.phiA;
    }
    QVERIFY(std::abs(expectedDeg - kLimitDeg) < 1e-12);
    const ps::LivePeriod p = loop.period(at(0.0), true);
    const auto stopped = eventsOf<live::JogStoppedAtLimit>(p.events);
    QCOMPARE(stopped.size(), std::size_t{1});
    QCOMPARE(stopped[0].setpointDeg, std::max(expectedDeg, kLimitDeg));
    const auto started = eventsOf<live::MoveStarted>(p.events);
    QCOMPARE(started.size(), std::size_t{1});
    QCOMPARE(started[0].setpointDeg, std::max(expectedDeg, kLimitDeg));
    QVERIFY(started[0].phi0A.has_value());
    QCOMPARE(*started[0].phi0A, lastPhiA);
    QCOMPARE(loop.period(at(0.0), true).sample.setpointDeg, std::max(expectedDeg, kLimitDeg));
  }

  void jogBeyondTheVelocityLimitIsRefused() {
    LiveLoop loop = holdingAt(0.0);
    const auto refused = eventsOf<live::Refused>(loop.apply(live::Jog{1.2}, kMotorOn));
    QCOMPARE(refused.size(), std::size_t{1});
    QCOMPARE(refused[0].why, ps::Refusal::kJogTooFast);
    QCOMPARE(refused[0].speedLimitDegS, ps::kVelocityLimitDegS);
    QCOMPARE(loop.period(at(0.0), true).sample.setpointDeg, 0.0);
  }

  void jogReleasedHoldsWhereTheSetpointIs() {
    LiveLoop loop = holdingAt(0.0);
    (void)loop.apply(live::Jog{-0.3}, kMotorOn);
    double phiA = 0.0;
    for (int k = 0; k < 4; ++k) phiA = loop.period(at(0.0), true).sample.phiA;
    const double heldDeg = loop.setpointDeg();
    QCOMPARE(heldDeg, -0.3 * ps::kSampleTimeS * 4);
    QVERIFY(loop.apply(live::Jog{0.0}, kMotorOn).empty());
    const auto started = eventsOf<live::MoveStarted>(loop.period(at(0.0), true).events);
    QCOMPARE(started.size(), std::size_t{1});
    QCOMPARE(started[0].setpointDeg, heldDeg);
    QVERIFY(started[0].phi0A.has_value());
    QCOMPARE(*started[0].phi0A, phiA);
  }

  // Bumpless: the new controller starts from the old one's φ, so u does not step.
  void bumplessSwitchContinuesFromTheLastPhi() {
    LiveLoop loop = holdingAt(0.0);
    (void)loop.apply(live::MoveTo{0.001}, kMotorOn);
    ps::LivePeriod p;
    for (int k = 0; k < 200; ++k) p = loop.period(at(0.0), true);
    const double lastPhiA = p.sample.phiA;
    QVERIFY(lastPhiA > 0.01);  // the integral has built up towards the target
    ps::ControllerSpec pid;
    pid.kind = ps::ControllerKind::kPid;
    const auto events = loop.apply(live::SetController{pid, ps::GainsApply::kBumpless}, kMotorOn);
    QCOMPARE(eventsOf<live::ControllerSwitched>(events).size(), std::size_t{1});
    QCOMPARE(loop.controllerSpec().kind, ps::ControllerKind::kPid);
    const ps::LivePeriod after = loop.period(at(0.0), true);
    auto fresh = ps::makeController(pid);
    fresh->reset({0.0, 0.0, 0.001}, lastPhiA);
    const ps::ControlOutput expected = fresh->step({0.0, 0.0, 0.001});
    QCOMPARE(after.sample.currentA, expected.currentA);
    QCOMPARE(after.sample.phiA, expected.phiA);
    QVERIFY(std::abs(after.sample.currentA - p.sample.currentA) < 0.01);
  }

  // The next-move switch waits for a move, which then names the controller it replaced.
  void nextMoveSwitchWaitsForTheMove() {
    LiveLoop loop = holdingAt(0.0);
    ps::ControllerSpec pid;
    pid.kind = ps::ControllerKind::kPid;
    const auto queued = eventsOf<live::ControllerQueued>(
        loop.apply(live::SetController{pid, ps::GainsApply::kNextMove}, kMotorOn));
    QCOMPARE(queued.size(), std::size_t{1});
    QCOMPARE(loop.controllerSpec().kind, ps::ControllerKind::kSwitching);
    (void)loop.apply(live::MoveTo{0.0}, kMotorOn);
    const auto started = eventsOf<live::MoveStarted>(loop.period(at(0.0), true).events);
    QCOMPARE(started.size(), std::size_t{1});
    QVERIFY(started[0].replacedSpec.has_value());
    QCOMPARE(started[0].replacedSpec->kind, ps::ControllerKind::kSwitching);
    QCOMPARE(loop.controllerSpec().kind, ps::ControllerKind::kPid);
  }

  void haltDropsPendingMotion() {
    LiveLoop loop = holdingAt(0.0);
    (void)loop.apply(live::MoveTo{0.01}, kMotorOn);
    (void)loop.apply(live::Halt{}, kMotorOff);
    QVERIFY(loop.period(at(0.0), false).events.empty());
    QCOMPARE(loop.setpointDeg(), 0.0);
    // An e-stop also drops a hold not yet taken: the setpoint stays where it was.
    (void)loop.apply(live::MotorOn{}, kMotorOn);
    (void)loop.apply(live::Halt{true}, kMotorOff);
    (void)loop.period(at(0.004), false);
    QCOMPARE(loop.setpointDeg(), 0.0);
  }

  void stopHoldsWhereTheShaftStands() {
    LiveLoop loop = holdingAt(0.0);
    (void)loop.apply(live::MoveTo{0.04}, kMotorOn);
    (void)loop.period(at(0.0), true);
    const double shaftDeg = ps::degFromCounts(20);
    const int flicker[] = {0, 1, 0, -1};
    for (int k = 0; k < ps::ShaftCountEstimator::kWindow; ++k)
      (void)loop.period(at(shaftDeg + ps::degFromCounts(flicker[k % 4])), true);
    const auto ends = eventsOf<live::RunEnds>(loop.apply(live::Hold{}, kMotorOn));
    QCOMPARE(ends.size(), std::size_t{1});
    QCOMPARE(ends[0].reason, ps::RunEndReason::kStop);
    (void)loop.period(at(shaftDeg), true);
    QCOMPARE(loop.setpointDeg(), shaftDeg);
  }

  // While a sweep runs its current is commanded as is, moves are refused, and leaving the soft
  // limits ends it with the position controller holding there.
  void sweepDrivesAsIsAndEndsAtTheSoftLimit() {
    LiveLoop loop = holdingAt(0.0);
    ps::SweepPlan plan;
    plan.velocitiesDegS = {0.002, -0.002};
    plan.settleS = 1.0;
    plan.windowMinS = 1.0;
    plan.windowTravelDeg = 0.0;
    QVERIFY2(plan.validate().empty(), plan.validate().c_str());
    const auto started = eventsOf<live::SweepStarted>(loop.apply(live::StartSweep{plan}, kMotorOn));
    QCOMPARE(started.size(), std::size_t{1});
    QCOMPARE(started[0].points, std::size_t{2});
    QCOMPARE(started[0].durationS, plan.totalDurationS());
    QVERIFY(loop.sweepStatus().active);
    const auto refused = eventsOf<live::Refused>(loop.apply(live::MoveTo{0.0}, kMotorOn));
    QCOMPARE(refused.size(), std::size_t{1});
    QCOMPARE(refused[0].why, ps::Refusal::kSweepRunning);
    const ps::LivePeriod p = loop.period(at(0.0), true);
    QCOMPARE(p.sample.mode, 0);
    QCOMPARE(p.driveCurrentA, p.sample.currentA);  // no gravity compensation added
    const ps::LivePeriod out = loop.period(at(0.06), true);
    const auto ended = eventsOf<live::SweepEnded>(out.events);
    QCOMPARE(ended.size(), std::size_t{1});
    QCOMPARE(ended[0].reason, ps::SweepEndReason::kSoftLimit);
    QCOMPARE(ended[0].thetaDeg, 0.06);
    QVERIFY(!loop.sweepStatus().active);
    QCOMPARE(loop.setpointDeg(), 0.06);
    // The position controller again, with the compensation.
    const ps::LivePeriod held = loop.period(at(0.06), true);
    QCOMPARE(held.driveCurrentA,
             ps::driveCurrentA(held.sample.currentA, ps::kGravityCompensationA, 0.06));
  }

  void sweepPathOutsideTheLimitsIsRefused() {
    LiveLoop loop = holdingAt(0.01);
    const ps::SweepPlan plan;  // the default plan travels degrees, the limits are ±0.05
    const auto refused = eventsOf<live::Refused>(loop.apply(live::StartSweep{plan}, kMotorOn));
    QCOMPARE(refused.size(), std::size_t{1});
    QCOMPARE(refused[0].why, ps::Refusal::kSweepPathOutsideLimits);
    QCOMPARE(refused[0].fromDeg, 0.01);
    QVERIFY(refused[0].highDeg > kLimitDeg || refused[0].lowDeg < -kLimitDeg);
    QVERIFY(!loop.sweepStatus().active);
  }

  // The acceptance test of one loop: the live loop over the simulated rig, unpaced, started on
  // the scenario, writes byte for byte the log positioner-cli run writes.
  void overTheSimulatedRigItIsTheCliRun_data() {
    QTest::addColumn<QStringList>("options");
    QTest::newRow("switching") << QStringList{"--controller", "switching"};
    QTest::newRow("pid seed 7") << QStringList{"--controller", "pid", "--seed", "7"};
    QTest::newRow("cascade") << QStringList{"--controller", "cascade", "--theta0", "2"};
    QTest::newRow("reset t3") << QStringList{"--controller", "reset", "--tuning", "3"};
    QTest::newRow("switching-plus") << QStringList{"--controller", "switching-plus"};
  }
  void overTheSimulatedRigItIsTheCliRun() {
    QFETCH(QStringList, options);
    QTemporaryDir dir;
    const QString cliCsv = dir.filePath("cli.csv");
    const QStringList args = QStringList{"run"} + options + QStringList{"--duration", "20"};
    const ps::test::ProcessResult r =
        ps::test::runProcess(QStringLiteral(POSITIONER_CLI), args + QStringList{"--csv", cliCsv});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));

    const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
    const ps::cli::ParseOutcome parsed =
        ps::cli::parseCommandLine(QStringList{"positioner-cli"} + args, presets.catalog);
    QVERIFY2(parsed.request && parsed.request->jobs.size() == 1, qPrintable(parsed.err));
    const ps::Scenario scenario = parsed.request->jobs[0].scenario;

    ps::SimulatedRig rig(scenario);
    QVERIFY(rig.connect().empty());
    QVERIFY(rig.enable().empty());
    LiveLoop loop = LiveLoop::startedOn(scenario);
    ps::RunResult live;
    ps::MetricsAccumulator metrics(scenario.durationS);
    const auto periods = std::llround(scenario.durationS / ps::kSampleTimeS);
    for (long long k = 0; k < periods; ++k) {
      const ps::LivePeriod p = loop.period(*rig.read(), true);
      QVERIFY(p.events.empty());
      rig.commandCurrent(p.driveCurrentA);
      metrics.add(p.sample, p.driveCurrentA, p.jumps);
      live.log.push_back(p.sample);
    }
    live.metrics = metrics.finish();
    const QString liveCsv = dir.filePath("live.csv");
    QVERIFY(ps::writeRunCsv(liveCsv, scenario, live).ok);
    const QStringList expected = comparableLines(cliCsv), got = comparableLines(liveCsv);
    QCOMPARE(got.size(), expected.size());
    QCOMPARE(got.filter(QRegularExpression("^[^#]")).size(), periods + 1);  // columns, rows
    for (qsizetype i = 0; i < got.size(); ++i) QCOMPARE(got[i], expected[i]);
  }

  // The live path proper: the motor comes on and the move starts in one period over the braked
  // rig (noise off: the batch starts on the scenario, the live loop on its first reading); the
  // move's log is runScenario() on the move's own scenario, bit for bit.
  void commandedMoveFromRestIsTheBatchRun() {
    const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
    ps::Scenario s = ps::makeScenario(presets.catalog.paperSetup(), ps::ControllerKind::kSwitching,
                                      0, ps::kNominalPayloadNm, 0.01);
    s.encoder.noiseEnabled = false;
    s.durationS = 10.0;
    ps::SimulatedRig rig(s);
    QVERIFY(rig.connect().empty());
    LiveLoop loop({s.controller, s.compensationA, {-1.0, 1.0}, s.plant.velocityLimitDegS});
    loop.startAt(*rig.read());
    for (int k = 0; k < 30; ++k) {  // the brake holds for a while first
      (void)loop.period(*rig.read(), false);
      rig.commandCurrent(0.0);
    }
    QVERIFY(rig.enable().empty());
    (void)loop.apply(live::MotorOn{}, kMotorOn);
    QVERIFY(loop.apply(live::MoveTo{0.0}, kMotorOn).empty());
    std::vector<ps::Sample> log;
    for (int k = 0; k < 1000; ++k) {
      const ps::LivePeriod p = loop.period(*rig.read(), true);
      QCOMPARE(eventsOf<live::MoveStarted>(p.events).size(),
               k == 0 ? std::size_t{1} : std::size_t{0});
      rig.commandCurrent(p.driveCurrentA);
      log.push_back(p.sample);
    }
    s.theta0Deg = 0.01;  // the brake held the shaft where it started
    const ps::RunResult batch = ps::runScenario(s);
    QCOMPARE(log.size(), batch.log.size());
    for (std::size_t k = 0; k < log.size(); ++k) {
      QCOMPARE(log[k].thetaTrueDeg, batch.log[k].thetaTrueDeg);
      QCOMPARE(log[k].thetaMeasDeg, batch.log[k].thetaMeasDeg);
      QCOMPARE(log[k].currentA, batch.log[k].currentA);
      QCOMPARE(log[k].phiA, batch.log[k].phiA);
      QCOMPARE(log[k].mode, batch.log[k].mode);
    }
  }
};

QTEST_GUILESS_MAIN(TestLiveLoop)
#include "test_live_loop.moc"
