// The live session on the simulated rig: moves, the batch runner's metrics on the run's own
// scenario, e-stop, soft limits, jogs, the brake, the sample ring, superseded runs, the live log.
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "devices/formats/csv_log.h"
#include "devices/formats/presets.h"
#include "devices/simulated_rig.h"
#include "model/encoder.h"
#include "session/session.h"
#include "test_support.h"

namespace {

using ps::test::compareMetrics;

using ps::ControllerKind;

ps::Scenario paperScenario(ControllerKind kind = ControllerKind::kSwitching) {
  const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
  const ps::PaperSetup setup = presets.catalog.paperSetup();
  ps::Scenario s = ps::makeScenario(setup, kind, kind == ControllerKind::kReset ? 1 : 0,
                                    ps::kNominalPayloadNm, setup.theta0Deg);
  s.encoder.noiseEnabled = false;  // determinism
  return s;
}

struct Fixture {
  explicit Fixture(ps::Pacing pacing, double runS = 20.0,
                   ControllerKind kind = ControllerKind::kSwitching) {
    settings.scenario = paperScenario(kind);
    settings.runDurationS = runS;
    settings.pacing = pacing;
    settings.limits = {-0.05, 0.05};
    settings.liveLogPath = dir.filePath(QStringLiteral("live.csv"));
  }
  void start() {
    const ps::Scenario s = settings.scenario;
    session.start([s] { return std::make_unique<ps::SimulatedRig>(s); }, settings);
  }
  [[nodiscard]] bool connected() const {
    return session.status().rigState == ps::RigState::kDisabled;
  }
  [[nodiscard]] bool enabled() const { return session.status().rigState == ps::RigState::kEnabled; }
  void enableAndMoveTo(double setpointDeg) {
    session.applyTogether([&] {
      session.enable();
      session.moveTo(setpointDeg);
    });
  }

  QTemporaryDir dir;
  ps::SessionSettings settings;
  ps::Session session;
};

// A simulated rig whose encoder stops answering after a number of reads.
class FaultingRig : public ps::SimulatedRig {
 public:
  FaultingRig(const ps::Scenario& s, int readsBeforeFault)
      : SimulatedRig(s), m_left(readsBeforeFault) {}
  std::optional<ps::RigReading> read() override {
    if (m_faulted || --m_left < 0) {
      m_faulted = true;
      return std::nullopt;
    }
    return SimulatedRig::read();
  }
  [[nodiscard]] ps::RigState state() const override {
    return m_faulted ? ps::RigState::kFaulted : SimulatedRig::state();
  }
  [[nodiscard]] std::string faultText() const override {
    return m_faulted ? "encoder does not answer" : std::string();
  }
  [[nodiscard]] std::string clearFault() override {
    m_faulted = false;
    m_left = 1 << 30;
    disable();
    return {};
  }

 private:
  bool m_faulted = false;
  int m_left;
};

ps::SessionRun runAt(const QSignalSpy& spy, int i) {
  return spy.at(i).at(0).value<ps::SessionRun>();
}

bool messageContains(const QSignalSpy& spy, const QString& level, const QString& text) {
  for (const auto& args : spy)
    if (args.at(0).toString() == level && args.at(1).toString().contains(text)) return true;
  return false;
}

void compareLogs(const std::vector<ps::Sample>& live, const std::vector<ps::Sample>& batch) {
  QCOMPARE(live.size(), batch.size());
  for (std::size_t k = 0; k < live.size(); ++k) {
    QCOMPARE(live[k].tS, batch[k].tS);
    QCOMPARE(live[k].thetaTrueDeg, batch[k].thetaTrueDeg);
    QCOMPARE(live[k].thetaMeasDeg, batch[k].thetaMeasDeg);
    QCOMPARE(live[k].setpointDeg, batch[k].setpointDeg);
    QCOMPARE(live[k].phiA, batch[k].phiA);
    QCOMPARE(live[k].currentA, batch[k].currentA);
    QCOMPARE(live[k].mode, batch[k].mode);
  }
}

}  // namespace

class TestSession : public QObject {
  Q_OBJECT
 private slots:
  void switchingPidSettlesAfterMoveTo() {
    Fixture f(ps::Pacing::kAsFastAsPossible, 60.0);  // noise off, it settles at 33.39 s
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    QTRY_VERIFY_WITH_TIMEOUT(runs.count() == 1, 20000);
    const ps::SessionRun run = runAt(runs, 0);
    QCOMPARE(run.endReason, QStringLiteral("completed"));
    QVERIFY(run.result.metrics.settled);
    QVERIFY(std::abs(run.result.log.back().thetaMeasDeg) <= ps::kCountDeg * (1 + 1e-9));
    QCOMPARE(f.session.status().rigState, ps::RigState::kEnabled);  // holds after the run
  }

  void runMetricsEqualTheBatchRunner_data() {
    QTest::addColumn<ControllerKind>("kind");
    QTest::newRow("switching") << ControllerKind::kSwitching;
    QTest::newRow("pid") << ControllerKind::kPid;
    QTest::newRow("cascade") << ControllerKind::kCascade;
    QTest::newRow("reset") << ControllerKind::kReset;
  }
  // The key property: a move from the braked start is exactly runScenario() on its scenario.
  void runMetricsEqualTheBatchRunner() {
    QFETCH(ControllerKind, kind);
    Fixture f(ps::Pacing::kAsFastAsPossible, 20.0, kind);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    QTest::qWait(20);  // the brake holds for a while first
    f.enableAndMoveTo(0.0);
    QTRY_VERIFY_WITH_TIMEOUT(runs.count() == 1, 20000);
    const ps::SessionRun run = runAt(runs, 0);
    QVERIFY2(run.scenario.validate().empty(), run.scenario.validate().c_str());
    const ps::RunResult batch = ps::runScenario(run.scenario);
    compareMetrics(run.result.metrics, batch.metrics);
    compareLogs(run.result.log, batch.log);
  }

  void runScenarioDescribesTheMove() {
    Fixture f(ps::Pacing::kAsFastAsPossible, 3.0);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.002);
    QTRY_VERIFY_WITH_TIMEOUT(runs.count() == 1, 20000);
    const ps::SessionRun run = runAt(runs, 0);
    QCOMPARE(run.id, 1);
    QCOMPARE(run.scenario.theta0Deg, 0.01);
    QCOMPARE(run.scenario.setpointDeg, 0.002);
    QCOMPARE(run.scenario.durationS, 3.0);
    QCOMPARE(run.scenario.seed, f.settings.scenario.seed);
    QCOMPARE(run.scenario.controller.kind, ControllerKind::kSwitching);
    QCOMPARE(run.result.log.size(), std::size_t{300});
    QCOMPARE(run.result.log.front().tS, 0.0);
    QVERIFY(run.startUtc.isValid());
    QCOMPARE(f.session.keptRuns().size(), std::size_t{1});
  }

  void nothingMovesWithoutEnable() {
    Fixture f(ps::Pacing::kTimes10);
    QSignalSpy messages(&f.session, &ps::Session::message);
    f.start();
    QTRY_VERIFY(f.connected());
    f.session.moveTo(0.0);
    QTRY_VERIFY(messageContains(messages, "error", "the motor is off"));
    QCOMPARE(f.session.status().activeRunId, 0);
  }

  // With Table II's flicker a single reading is a count off two times in three; the motor comes
  // on holding the shaft's own count, estimated from the readings while it rested.
  void enableHoldsTheShaftsCountDespiteTheFlicker_data() {
    QTest::addColumn<int>("seed");
    for (int seed = 1; seed <= 5; ++seed) QTest::newRow(qPrintable(QString::number(seed))) << seed;
  }
  void enableHoldsTheShaftsCountDespiteTheFlicker() {
    QFETCH(int, seed);
    Fixture f(ps::Pacing::kTimes10);
    f.settings.scenario.encoder.noiseEnabled = true;
    f.settings.scenario.seed = static_cast<std::uint64_t>(seed);
    f.start();
    QTRY_VERIFY(f.connected());
    QTRY_VERIFY(f.session.status().timeS >= 1.0);  // twice the estimator's window at rest
    f.session.enable();
    QTRY_VERIFY(f.enabled());
    QCOMPARE(f.session.status().setpointDeg,
             ps::Encoder::quantizeDeg(f.settings.scenario.theta0Deg));
  }

  void brakeHoldsWhenDisabled() {
    Fixture f(ps::Pacing::kTimes10);
    f.start();
    QTRY_VERIFY(f.connected());
    std::vector<ps::Sample> samples;
    QTRY_VERIFY((f.session.drainSamples(samples), samples.size() >= 100));
    for (const ps::Sample& s : samples) {
      QCOMPARE(s.thetaTrueDeg, 0.01);
      QCOMPARE(s.currentA, 0.0);
    }
  }

  void emergencyStopTurnsTheMotorOffAndLatches() {
    Fixture f(ps::Pacing::kTimes10, 60.0);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    QSignalSpy states(&f.session, &ps::Session::rigStateChanged);
    QSignalSpy messages(&f.session, &ps::Session::message);
    f.start();
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    std::vector<ps::Sample> samples;
    // Running: the controller drives a current.
    QTRY_VERIFY((f.session.drainSamples(samples), !samples.empty() && samples.back().phiA != 0.0));
    f.session.emergencyStop();
    QTRY_VERIFY(f.session.status().emergencyStopLatched);
    QTRY_COMPARE(f.session.status().rigState, ps::RigState::kDisabled);
    QTRY_VERIFY(!states.isEmpty() &&
                states.last().at(0).value<ps::RigState>() == ps::RigState::kDisabled);
    QTRY_COMPARE(runs.count(), 1);
    QCOMPARE(runAt(runs, 0).endReason, QStringLiteral("emergency stop"));
    // The periods after: no current, the shaft held.
    samples.clear();
    (void)f.session.drainSamples(samples);
    samples.clear();
    QTRY_VERIFY((f.session.drainSamples(samples), samples.size() >= 50));
    for (const ps::Sample& s : samples) {
      QCOMPARE(s.currentA, 0.0);
      QCOMPARE(s.thetaTrueDeg, samples.front().thetaTrueDeg);
    }
    // Enable is refused while latched, at once, and the motor stays off.
    messages.clear();
    f.session.enable();
    QVERIFY(messageContains(messages, "error", "latched"));
    QTest::qWait(50);
    QCOMPARE(f.session.status().rigState, ps::RigState::kDisabled);
    f.session.resetEmergencyStop();
    QTRY_VERIFY(!f.session.status().emergencyStopLatched);
    QCOMPARE(f.session.status().rigState, ps::RigState::kDisabled);  // reset does not enable
    f.session.enable();
    QTRY_COMPARE(f.session.status().rigState, ps::RigState::kEnabled);
  }

  void emergencyStopBeforeStartLatchesTheLoop() {
    Fixture f(ps::Pacing::kTimes10);
    QSignalSpy messages(&f.session, &ps::Session::message);
    f.session.emergencyStop();
    f.start();
    QTRY_VERIFY(f.session.status().emergencyStopLatched);
    f.session.enable();
    QVERIFY(messageContains(messages, "error", "latched"));
    QCOMPARE(f.session.status().rigState, ps::RigState::kDisabled);
  }

  void movesOutsideTheSoftLimitsAreRefused_data() {
    QTest::addColumn<QString>("kind");
    QTest::addColumn<double>("value");
    QTest::newRow("moveTo above") << "to" << 0.06;
    QTest::newRow("moveTo below") << "to" << -0.2;
    QTest::newRow("moveTo NaN") << "to" << std::nan("");
    QTest::newRow("moveBy") << "by" << 0.05;
    QTest::newRow("stepJog") << "step" << 200000.0;
  }
  void movesOutsideTheSoftLimitsAreRefused() {
    QFETCH(QString, kind);
    QFETCH(double, value);
    Fixture f(ps::Pacing::kTimes10);
    QSignalSpy messages(&f.session, &ps::Session::message);
    f.start();
    QTRY_VERIFY(f.connected());
    f.session.enable();
    QTRY_VERIFY(f.enabled());
    const double held = f.session.status().setpointDeg;
    if (kind == "to") f.session.moveTo(value);
    if (kind == "by") f.session.moveBy(value);
    if (kind == "step") f.session.stepJog(static_cast<int>(value));
    QTRY_VERIFY(messageContains(messages, "error", "refused"));
    QTest::qWait(30);
    QCOMPARE(f.session.status().setpointDeg, held);
    QCOMPARE(f.session.status().activeRunId, 0);
  }

  void jogRampsTheSetpointAndStopsAtTheSoftLimit() {
    Fixture f(ps::Pacing::kAsFastAsPossible, 0.5);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    QSignalSpy messages(&f.session, &ps::Session::message);
    f.start();
    QTRY_VERIFY(f.connected());
    f.session.enable();
    QTRY_VERIFY(f.enabled());
    f.session.jog(0.5);
    QTRY_VERIFY(messageContains(messages, "warning", "soft limit"));
    QTRY_COMPARE(runs.count(), 1);  // the finished jog starts a run where it stopped
    QCOMPARE(runAt(runs, 0).scenario.setpointDeg, 0.05);
    QCOMPARE(f.session.status().setpointDeg, 0.05);
  }

  void jogReleasedHoldsWhereTheSetpointIs() {
    Fixture f(ps::Pacing::kRealTime, 0.5);  // slow enough to release before the limit
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    f.session.enable();
    QTRY_VERIFY(f.enabled());
    const double start = f.session.status().setpointDeg;
    f.session.jog(-0.01);
    QTRY_VERIFY(f.session.status().setpointDeg < start - 0.001);
    f.session.jog(0.0);
    QTRY_COMPARE(runs.count(), 1);
    const ps::SessionRun run = runAt(runs, 0);
    QVERIFY(run.scenario.setpointDeg < start - 0.001 && run.scenario.setpointDeg > -0.05);
    QVERIFY(run.scenario.phi0A.has_value());  // continues from the jog's φ
    for (const ps::Sample& s : run.result.log) QCOMPARE(s.setpointDeg, run.scenario.setpointDeg);
  }

  void stepJogMovesByCounts_data() {
    QTest::addColumn<int>("counts");
    QTest::newRow("+5") << 5;
    QTest::newRow("-12") << -12;
  }
  void stepJogMovesByCounts() {
    QFETCH(int, counts);
    Fixture f(ps::Pacing::kAsFastAsPossible, 0.2);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    f.session.enable();
    QTRY_VERIFY(f.enabled());
    const double held = f.session.status().setpointDeg;
    QCOMPARE(held, ps::Encoder::quantizeDeg(0.01));  // enable holds the measured angle
    f.session.applyTogether([&] {
      f.session.stepJog(counts);
      f.session.stepJog(counts);  // two in one period add up
    });
    QTRY_COMPARE(runs.count(), 1);
    PS_NEAR(runAt(runs, 0).scenario.setpointDeg, held + ps::degFromCounts(2 * counts), 1e-12);
  }

  void holdPositionEndsTheRunAndHoldsTheShaft() {
    Fixture f(ps::Pacing::kTimes10, 60.0);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    QTRY_VERIFY(f.session.status().activeRunId != 0);
    f.session.holdPosition();
    QTRY_COMPARE(runs.count(), 1);
    QCOMPARE(runAt(runs, 0).endReason, QStringLiteral("stop"));
    const ps::LoopStatus s = f.session.status();
    QCOMPARE(s.rigState, ps::RigState::kEnabled);
    QCOMPARE(s.activeRunId, 0);
  }

  void drainSamplesReturnsEverySampleInOrder() {
    Fixture f(ps::Pacing::kTimes10);
    f.start();
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    std::vector<ps::Sample> samples;
    QTRY_VERIFY((f.session.drainSamples(samples), samples.size() >= 400));
    QCOMPARE(samples.front().tS, 0.0);
    for (std::size_t k = 0; k < samples.size(); ++k)
      QCOMPARE(std::llround(samples[k].tS / ps::kSampleTimeS), static_cast<long long>(k));
    QCOMPARE(f.session.status().droppedSamples, 0L);
  }

  void supersededRunKeepsItsLog() {
    Fixture f(ps::Pacing::kTimes10, 60.0);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    QTRY_COMPARE(f.session.status().activeRunId, 1);
    const double startS = f.session.status().timeS;
    QTRY_VERIFY(f.session.status().timeS > startS + 0.5);
    f.session.moveTo(0.004);
    QTRY_COMPARE(runs.count(), 1);
    const ps::SessionRun first = runAt(runs, 0);
    QCOMPARE(first.endReason, QStringLiteral("superseded by run 2"));
    const auto& log = first.result.log;
    QVERIFY(log.size() >= 2);
    QCOMPARE(first.scenario.durationS, static_cast<double>(log.size()) * ps::kSampleTimeS);
    for (std::size_t k = 0; k < log.size(); ++k) {
      QCOMPARE(std::llround(log[k].tS / ps::kSampleTimeS), static_cast<long long>(k));
      QCOMPARE(log[k].setpointDeg, 0.0);
    }
    // Cut short, it is still the batch runner's run for the time it ran.
    const ps::RunResult batch = ps::runScenario(first.scenario);
    compareMetrics(first.result.metrics, batch.metrics);
    compareLogs(log, batch.log);
    QTRY_COMPARE(f.session.status().activeRunId, 2);
  }

  // PID to PID with another k_p (the switching PID's own jumps would hide a step in φ).
  void bumplessChangeKeepsPhi() {
    Fixture f(ps::Pacing::kAsFastAsPossible, 3.0, ControllerKind::kPid);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    QSignalSpy messages(&f.session, &ps::Session::message);
    f.start();
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    QTRY_COMPARE(runs.count(), 1);
    ps::ControllerSpec pid = f.settings.scenario.controller;
    pid.gains.kp = 30.0;
    std::vector<ps::Sample> samples;
    (void)f.session.drainSamples(samples);
    samples.clear();
    f.session.setController(pid, ps::GainsApply::kBumpless);
    QTRY_VERIFY(messageContains(messages, "info", "bumpless"));
    QTRY_VERIFY((f.session.drainSamples(samples), samples.size() > 1000));
    const double phiHeld = runAt(runs, 0).result.log.back().phiA;
    QVERIFY(std::abs(phiHeld) > 0.01);  // the integral holds something: a reset would show
    double largestStepA = 0.0;
    for (std::size_t k = 1; k < samples.size(); ++k)
      largestStepA = std::max(largestStepA, std::abs(samples[k].phiA - samples[k - 1].phiA));
    QVERIFY2(largestStepA < 0.1 * std::abs(phiHeld), qPrintable(QString::number(largestStepA)));
    // The live log continues in a file whose header names the new gains.
    QVERIFY(f.session.liveLogPath().endsWith(QStringLiteral("live-2.csv")));
  }

  void nextMoveChangeWaitsForTheMove() {
    Fixture f(ps::Pacing::kAsFastAsPossible, 0.5);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    QTRY_COMPARE(runs.count(), 1);
    ps::ControllerSpec pid = f.settings.scenario.controller;
    pid.kind = ControllerKind::kPid;
    f.session.setController(pid, ps::GainsApply::kNextMove);
    f.session.moveTo(0.001);
    QTRY_COMPARE(runs.count(), 2);
    QCOMPARE(runAt(runs, 0).scenario.controller.kind, ControllerKind::kSwitching);
    QCOMPARE(runAt(runs, 1).scenario.controller.kind, ControllerKind::kPid);
  }

  void invalidControllerIsRefused() {
    Fixture f(ps::Pacing::kTimes10);
    QSignalSpy messages(&f.session, &ps::Session::message);
    f.start();
    ps::ControllerSpec bad = f.settings.scenario.controller;
    bad.gains.kd = 0.0;  // violates k_p·k_d > k_i
    f.session.setController(bad, ps::GainsApply::kBumpless);
    QVERIFY(messageContains(messages, "error", "controller refused"));
    QCOMPARE(f.session.settings().scenario.controller.gains.kd, 0.2);
  }

  void liveLogIsStreamedAsCsv() {
    Fixture f(ps::Pacing::kAsFastAsPossible, 1.0);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    QTRY_COMPARE(runs.count(), 1);
    QCOMPARE(f.session.liveLogPath(), f.settings.liveLogPath);
    f.session.shutdown();  // flushes and closes
    QFile file(f.settings.liveLogPath);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QStringList lines = QString::fromUtf8(file.readAll()).split(QStringLiteral("\r\n"));
    const qsizetype columns = lines.indexOf(QString::fromLatin1(ps::kCsvColumns));
    QVERIFY(columns > 10);
    QVERIFY(lines.first().startsWith(QStringLiteral("# app: ")));
    QVERIFY(lines.contains(QStringLiteral("# controller: switching")));
    QVERIFY(lines.size() - columns > 100);
    QVERIFY(lines.at(columns + 1).startsWith(QStringLiteral("0,0.01,")));
  }

  void faultEndsTheRunAndTurnsTheMotorOff() {
    Fixture f(ps::Pacing::kTimes10, 60.0);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    QSignalSpy states(&f.session, &ps::Session::rigStateChanged);
    const ps::Scenario s = f.settings.scenario;
    f.session.start([s] { return std::make_unique<FaultingRig>(s, 300); }, f.settings);
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    QTRY_COMPARE_WITH_TIMEOUT(runs.count(), 1, 10000);
    QCOMPARE(runAt(runs, 0).endReason, QStringLiteral("fault: encoder does not answer"));
    QVERIFY(!runAt(runs, 0).result.log.empty());
    const ps::LoopStatus st = f.session.status();
    QCOMPARE(st.rigState, ps::RigState::kFaulted);
    QCOMPARE(st.faultText, QStringLiteral("encoder does not answer"));
    QCOMPARE(states.last().at(0).value<ps::RigState>(), ps::RigState::kFaulted);
    f.session.clearFault();
    QTRY_COMPARE(f.session.status().rigState, ps::RigState::kDisabled);
  }

  void faultFlushesTheLiveLogAtOnce() {
    Fixture f(ps::Pacing::kTimes10, 60.0);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    const ps::Scenario s = f.settings.scenario;
    f.session.start([s] { return std::make_unique<FaultingRig>(s, 300); }, f.settings);
    QTRY_VERIFY(f.connected());
    f.enableAndMoveTo(0.0);
    // The fault comes ≈ 0.3 s after the start, before the live log's once-a-second flush.
    QTRY_COMPARE_WITH_TIMEOUT(runs.count(), 1, 10000);
    const ps::SessionRun run = runAt(runs, 0);
    QFile file(f.session.liveLogPath());
    QVERIFY(file.open(QIODevice::ReadOnly));
    // Rows end in CRLF, the event lines among them (`# event: …`, the fault) in LF.
    QStringList lines = QString::fromUtf8(file.readAll()).split(QLatin1Char('\n'));
    for (QString& line : lines)
      if (line.endsWith(QLatin1Char('\r'))) line.chop(1);
    const qsizetype columns = lines.indexOf(QString::fromLatin1(ps::kCsvColumns));
    QVERIFY(columns > 0);
    QStringList rows = lines.mid(columns + 1);
    rows.removeIf([](const QString& row) { return row.isEmpty() || row.startsWith('#'); });
    QVERIFY2(rows.size() >= static_cast<qsizetype>(run.result.log.size()),
             qPrintable(QStringLiteral("%1 rows on disk, %2 in the run")
                            .arg(rows.size())
                            .arg(run.result.log.size())));
    // The run's log counts time from the move; the live log from the start: the last row on
    // disk is the run's last sample (the measured angle, column 3).
    const double lastOnDiskDeg = rows.last().section(QLatin1Char(','), 2, 2).toDouble();
    PS_NEAR(lastOnDiskDeg, run.result.log.back().thetaMeasDeg, 1e-9);
  }

  void keptRunsAreBounded() {
    Fixture f(ps::Pacing::kAsFastAsPossible, 0.05);
    QSignalSpy runs(&f.session, &ps::Session::runFinished);
    f.start();
    QTRY_VERIFY(f.connected());
    f.session.enable();
    QTRY_VERIFY(f.enabled());
    const int total = ps::kMaxKeptRuns + 4;
    for (int k = 1; k <= total; ++k) {
      f.session.stepJog(1);
      QTRY_COMPARE(runs.count(), k);
    }
    const auto kept = f.session.keptRuns();
    QCOMPARE(kept.size(), static_cast<std::size_t>(ps::kMaxKeptRuns));
    QCOMPARE(kept.front()->id, total - ps::kMaxKeptRuns + 1);
    QCOMPARE(kept.back()->id, total);
  }

  void settingsOutsideTheirRangeAreRefused() {
    Fixture f(ps::Pacing::kTimes10);
    QSignalSpy messages(&f.session, &ps::Session::message);
    f.start();
    ps::SessionSettings bad = f.settings;
    bad.limits = {0.1, -0.1};
    f.session.setSettings(bad);
    QVERIFY(messageContains(messages, "error", "settings refused"));
    bad = f.settings;
    bad.runDurationS = 5 * 3600.0;
    f.session.setSettings(bad);
    QCOMPARE(messages.count(), 2);
    QCOMPARE(f.session.settings().limits.maxDeg, 0.05);
  }
};

QTEST_MAIN(TestSession)
#include "test_session.moc"
