// SerialRig end to end: the real QSerialPort path against build/bin/positioner-emulator (a child
// process speaking SimplIQ and the E201 protocol on two ptys). The rig is driven from the test
// in a 10 ms paced loop, read() then commandCurrent() as the session does; each fault is
// injected on the emulator's stdin and must be latched within its policy's bound with the motor
// off. The encoder's line end: CR (the data sheet's, the emulator's default) and CR LF.
#include <QJsonObject>
#include <QtTest>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "codec_support.h"
#include "devices/serial_rig.h"
#include "emulator_support.h"
#include "test_support.h"
#include "units.h"

using namespace ps;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

using ps::test::EmulatorProcess;

// A rig on the emulator's ports with the settings the rig ships with.
SerialSettings defaultSettings(const EmulatorProcess& emu) {
  SerialSettings s;
  s.drive.path = emu.drivePath().toStdString();
  s.encoder.path = emu.encoderPath().toStdString();
  return s;
}

// The test process shares two loaded cores with builds: a stall of the test itself beyond
// 30 ms would trip the watchdog (its own test uses the defaults), and the emulator may wake
// late. Generous budgets here; the fault bounds are counted in periods all the same.
SerialSettings looseSettings(const EmulatorProcess& emu) {
  SerialSettings s = defaultSettings(emu);
  s.watchdogPeriods = ps::test::kLooseWatchdogPeriods;
  s.drive.driveTimeoutMs = ps::test::kLooseDriveTimeoutMs;
  s.encoder.replyTimeoutMs = 8;
  s.drive.periodWaitMs = 1;
  return s;
}

// The session's period: read(), then a current from the reading, then commandCurrent(),
// paced by 10 ms deadlines.
struct PacedLoop {
  explicit PacedLoop(SerialRig& r) : rig(r) {}
  SerialRig& rig;
  std::function<double(const RigReading&)> control = [](const RigReading&) { return 0.0; };
  std::optional<RigReading> last;
  Clock::time_point deadline = Clock::now();
  std::vector<double> encoderMs;
  std::vector<double> torqueMs;

  std::vector<double> workMs;  // read() + commandCurrent(): the rig's share of a period

  void period() {
    std::this_thread::sleep_until(deadline);
    deadline += 10ms;
    const Clock::time_point start = Clock::now();
    const std::optional<RigReading> reading = rig.read();
    if (reading) last = reading;
    const SerialRigStatus s = rig.status();
    if (reading) encoderMs.push_back(s.encoderLatencyMs);
    rig.commandCurrent(reading ? control(*reading) : 0.0);
    workMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (rig.state() == RigState::kEnabled && std::isfinite(rig.status().torqueReplyMs))
      torqueMs.push_back(rig.status().torqueReplyMs);
  }
  void run(int periods) {
    for (int i = 0; i < periods; ++i) period();
  }
  // Periods until the rig faults (at most `limit`); limit + 1 when it never did.
  int periodsUntilFault(int limit) {
    for (int i = 1; i <= limit; ++i) {
      period();
      if (rig.state() == RigState::kFaulted) return i;
    }
    return limit + 1;
  }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size())))];
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A noise-free emulator (given further options, if any), a rig connected to it and enabled, and
// a paced loop commanding `currentA`: declares emu, rig and loop in the calling test.
#define START_ENABLED_RIG(currentA, ...)                               \
  EmulatorProcess emu;                                                 \
  PS_START_EMULATOR(emu, "--noise", "off" __VA_OPT__(, ) __VA_ARGS__); \
  SerialRig rig(looseSettings(emu));                                   \
  QCOMPARE(rig.connect(), std::string());                              \
  QCOMPARE(rig.enable(), std::string());                               \
  PacedLoop loop(rig);                                                 \
  loop.control = [](const RigReading&) { return (currentA); }

}  // namespace

class TestSerialRig : public QObject {
  Q_OBJECT

 private slots:
  void connectsAndReadsTheEmulatorsAngle() {
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off", "--theta0", "12.5");
    SerialRig rig(looseSettings(emu));
    QCOMPARE(rig.connect(), std::string());
    QCOMPARE(rig.state(), RigState::kDisabled);
    std::optional<RigReading> reading;
    for (int i = 0; i < 3 && !reading; ++i) reading = rig.read();  // a miss is not a fault
    QVERIFY(reading.has_value());
    PS_NEAR(reading->thetaMeasDeg, emu.state().value("theta_true_deg").toDouble(), kCountDeg);
    QVERIFY(std::isnan(reading->thetaTrueDeg));
    QVERIFY(contains(rig.name(), emu.drivePath().toStdString()) &&
            contains(rig.name(), emu.encoderPath().toStdString()));
    QVERIFY(!rig.status().driveVersion.empty());
  }

  // The rig connects and runs whether the interface ends its lines with CR alone (the data
  // sheet's 17-byte line) or with CR LF (whose LF may land in the next poll's read).
  void runsWithEitherLineEnd_data() {
    QTest::addColumn<QString>("lineEnd");
    QTest::newRow("cr") << QStringLiteral("cr");
    QTest::newRow("crlf") << QStringLiteral("crlf");
  }
  void runsWithEitherLineEnd() {
    QFETCH(QString, lineEnd);
    START_ENABLED_RIG(1.5, "--line-end", lineEnd);
    loop.run(40);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
    QVERIFY2(loop.encoderMs.size() >= 30, qPrintable(QString::number(loop.encoderMs.size())));
    QCOMPARE(rig.status().encoderProblem, std::string());
    QVERIFY(loop.last->omegaMeasDegS > 0.0);
    rig.disable();
    // One poll may miss its 3 ms budget on a loaded machine (the rig tolerates
    // encoder.maxBadPolls of them): the frame at rest is the first of a few polls that brings one.
    std::optional<RigReading> atRest;
    for (int poll = 0; poll < 3 && !atRest; ++poll) atRest = rig.read();
    QVERIFY(atRest.has_value());
    PS_NEAR(atRest->thetaMeasDeg, emu.state().value("theta_true_deg").toDouble(), kCountDeg);
  }

  // An E201 whose encoder head does not answer: the connect is refused with what it said, not
  // "no valid frame … got 26 characters".
  void connectRefusedWhenTheEncoderIsNotConnected() {
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off", "--fault", "encoder-disconnected");
    SerialRig rig(looseSettings(emu));
    const std::string why = rig.connect();
    QCOMPARE(why,
             "encoder not connected (the E201 answered \"Encoder BiSS timeout error\": the "
             "encoder head is not answering its interface) on " +
                 emu.encoderPath().toStdString());
    QCOMPARE(rig.state(), RigState::kDisconnected);
    QVERIFY(!rig.status().encoderOpen);
    QCOMPARE(emu.state().value("motor_on").toBool(), false);
    QVERIFY(emu.command("clear encoder-disconnected").value("ok").toBool());
    QCOMPARE(rig.connect(), std::string());  // the head back: connected
  }

  void neverMovesWithoutEnable() {
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off");
    SerialRig rig(looseSettings(emu));
    QCOMPARE(rig.connect(), std::string());
    PacedLoop loop(rig);
    loop.control = [](const RigReading&) { return 1.8; };
    loop.run(20);
    const QJsonObject state = emu.state();
    QCOMPARE(state.value("motor_on").toBool(), false);
    QCOMPARE(state.value("tc_count").toInt(), 0);
    QCOMPARE(rig.state(), RigState::kDisabled);
  }

  void enableRefusedWhileDisconnected() {
    SerialSettings settings;
    settings.drive.path = "/dev/null-drive";
    settings.encoder.path = "/dev/null-encoder";
    SerialRig rig(settings);
    QVERIFY(!rig.enable().empty());
    const std::string why = rig.connect();
    QVERIFY2(contains(why, "drive: cannot open /dev/null-drive"), why.c_str());
    QCOMPARE(rig.state(), RigState::kDisconnected);
  }

  void velocityAfterAStallIsTheShaftsSpeed() {
    // 1.5 A for a second drives the shaft to its 1.03 deg/s limit; then the loop stalls 60 ms
    // (a host stall). The next velocity must be the shaft's speed: over the nominal 10 ms the
    // 70 ms of travel would read ≈ 7 deg/s.
    START_ENABLED_RIG(1.5);
    loop.run(100);
    const double trueDegS = emu.state().value("omega_true_deg_s").toDouble();
    QVERIFY2(trueDegS > 0.9, qPrintable(QString::number(trueDegS)));
    std::this_thread::sleep_for(60ms);
    loop.deadline = Clock::now();
    loop.run(1);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
    QVERIFY(loop.last.has_value());
    const double afterStall = loop.last->omegaMeasDegS;
    QVERIFY2(
        std::abs(afterStall - trueDegS) < 0.2 * trueDegS,
        qPrintable(QString("after the stall %1 deg/s, shaft %2").arg(afterStall).arg(trueDegS)));
    loop.run(5);  // back to the 10 ms pace: still the shaft's speed
    QVERIFY2(std::abs(loop.last->omegaMeasDegS - trueDegS) < 0.2 * trueDegS,
             qPrintable(QString::number(loop.last->omegaMeasDegS)));
  }

  void commandedCurrentMovesTheShaftAndAnglesFollowTruth() {
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off");
    SerialRig rig(looseSettings(emu));
    QCOMPARE(rig.connect(), std::string());
    QCOMPARE(rig.enable(), std::string());
    PacedLoop loop(rig);
    const double startDeg = rig.read()->thetaMeasDeg;
    loop.control = [](const RigReading&) { return 1.5; };
    loop.run(60);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
    const QJsonObject moving = emu.state();
    QCOMPARE(moving.value("motor_on").toBool(), true);
    QCOMPARE(moving.value("current_a").toDouble(), 1.5);
    QVERIFY(moving.value("tc_count").toInt() >= 60);
    QVERIFY(loop.last->omegaMeasDegS > 0.0);
    PS_NEAR(loop.last->driveCurrentA, 1.5, 1e-9);  // the drive's IQ
    rig.disable();  // the brake holds the shaft: reading and truth at rest
    QCOMPARE(emu.state().value("motor_on").toBool(), false);
    // One poll may miss its 3 ms budget on a loaded machine (the rig tolerates
    // encoder.maxBadPolls of them): the frame at rest is the first of a few polls that brings one.
    std::optional<RigReading> atRest;
    for (int poll = 0; poll < 3 && !atRest; ++poll) atRest = rig.read();
    QVERIFY(atRest.has_value());
    const double trueDeg = emu.state().value("theta_true_deg").toDouble();
    PS_NEAR(atRest->thetaMeasDeg, trueDeg, kCountDeg);
    QVERIFY2(trueDeg > startDeg + 0.01, qPrintable(QString::number(trueDeg)));
    qInfo(
        "per period over the emulator: encoder '4'->frame median %.3f ms p99 %.3f ms; "
        "TC->echo median %.3f ms p99 %.3f ms (%zu periods)",
        percentile(loop.encoderMs, 0.5), percentile(loop.encoderMs, 0.99),
        percentile(loop.torqueMs, 0.5), percentile(loop.torqueMs, 0.99), loop.torqueMs.size());
    qInfo("read() + commandCurrent() per period: median %.3f ms p99 %.3f ms",
          percentile(loop.workMs, 0.5), percentile(loop.workMs, 0.99));
  }

  void commandsSaturateAtTheCurrentLimit() {
    START_ENABLED_RIG(-7.0);  // the emulator refuses |TC| > 2 A
    loop.run(5);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
    QCOMPARE(emu.state().value("current_a").toDouble(), -kCurrentLimitA);
    loop.control = [](const RigReading&) { return std::nan(""); };
    loop.run(3);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
    QCOMPARE(emu.state().value("current_a").toDouble(), 0.0);
  }

  void faultsWithinTheirPolicy_data() {
    QTest::addColumn<QByteArray>("fault");
    QTest::addColumn<QByteArray>("device");  // the port the text must name
    QTest::addColumn<QByteArray>("words");
    QTest::addColumn<int>("periods");  // the policy's bound (the defaults of SerialSettings)
    // rig_fault.h; a|b: either (the drive's cut reply is detected as the next reply's echo
    // mismatch or as the silence, as the bytes fall)
    QTest::addColumn<QByteArray>("kind");
    const SerialSettings d;
    const int silent = d.encoder.maxBadPolls;
    const int bad = d.encoder.maxBadFrames;
    const int driveSilent = d.drive.maxSilentPeriods;
    QTest::newRow("encoder silence")
        << QByteArray("encoder-silence") << QByteArray("encoder")
        << QByteArray("encoder: no reply for") << silent << QByteArray("no_reply");
    QTest::newRow("encoder garbage")
        << QByteArray("encoder-garbage") << QByteArray("encoder")
        << QByteArray("where a hex digit was expected") << bad << QByteArray("bad_frame");
    QTest::newRow("encoder partial")
        << QByteArray("encoder-partial") << QByteArray("encoder") << QByteArray("partial frame")
        << silent << QByteArray("partial");
    QTest::newRow("encoder bad CRC")
        << QByteArray("encoder-bad-crc") << QByteArray("encoder") << QByteArray("CRC mismatch")
        << bad << QByteArray("bad_frame");
    QTest::newRow("encoder disconnected")
        << QByteArray("encoder-disconnected") << QByteArray("encoder")
        << QByteArray(
               "encoder not connected (the E201 answered \"Encoder BiSS timeout error\": "
               "the encoder head is not answering its interface)")
        << bad << QByteArray("not_connected");
    QTest::newRow("encoder frozen") << QByteArray("encoder-frozen") << QByteArray("encoder")
                                    << QByteArray("position frozen") << 3 << QByteArray("frozen");
    QTest::newRow("drive silence")
        << QByteArray("drive-silence") << QByteArray("drive") << QByteArray("drive: no reply for")
        << driveSilent << QByteArray("no_reply");
    QTest::newRow("drive garbage") << QByteArray("drive-garbage") << QByteArray("drive")
                                   << QByteArray("drive") << driveSilent << QByteArray("bad_frame");
    QTest::newRow("drive partial")
        << QByteArray("drive-partial") << QByteArray("drive") << QByteArray("drive") << driveSilent
        << QByteArray("partial|bad_frame");
    QTest::newRow("drive query error")
        << QByteArray("drive-query-error") << QByteArray("drive")
        << QByteArray("operand out of range (EC 21)") << 3 << QByteArray("refused");
    QTest::newRow("drive latched fault")
        << QByteArray("drive-latched-fault") << QByteArray("drive")
        << QByteArray("drive: fault latched: ") << 3 << QByteArray("latched");
  }
  void faultsWithinTheirPolicy() {
    QFETCH(QByteArray, fault);
    QFETCH(QByteArray, device);
    QFETCH(QByteArray, words);
    QFETCH(int, periods);
    QFETCH(QByteArray, kind);
    START_ENABLED_RIG(1.8);  // moving fast: the frozen test can tell
    // A fault before the injection is the loaded machine stalling the emulator (logged), not
    // the subject here: warm up again, at most three times.
    for (int attempt = 0; attempt < 3; ++attempt) {
      loop.run(15);
      if (rig.state() == RigState::kEnabled) break;
      qWarning("warm-up faulted (%s); again", rig.faultText().c_str());
      (void)rig.clearFault();
      (void)rig.enable();
      loop.deadline = Clock::now();
    }
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
    // Injected between two periods, as a real fault strikes; the loop keeps its pace. The
    // injection is done by the time its answer is read, at the end of period ackPeriod.
    emu.send("fault " + fault);
    int ackPeriod = 0;
    int faultPeriod = 0;
    for (int i = 1; i <= 15 && faultPeriod == 0; ++i) {
      loop.period();
      if (ackPeriod == 0 && emu.okArrived()) ackPeriod = i;
      if (rig.state() == RigState::kFaulted) faultPeriod = i;
    }
    QVERIFY2(faultPeriod > 0, "never faulted");
    if (ackPeriod == 0) ackPeriod = faultPeriod;  // answered later: injected before the fault
    const QString when = QStringLiteral("answer in period %1, fault in %2");
    QVERIFY2(faultPeriod - ackPeriod <= periods, qPrintable(when.arg(ackPeriod).arg(faultPeriod)));
    const std::string text = rig.faultText();
    qInfo("%s: injected by period %d, faulted in period %d: %s", fault.constData(), ackPeriod,
          faultPeriod, text.c_str());
    QVERIFY2(contains(text, words.toStdString()), text.c_str());
    const std::string path =
        (device == "drive" ? emu.drivePath() : emu.encoderPath()).toStdString();
    QVERIFY2(contains(text, " on " + path), text.c_str());
    if (kind == "not_connected") QCOMPARE(text, words.toStdString() + " on " + path);  // all of it
    // The record: the device that failed and the kind from where it was detected.
    const std::optional<ps::RigFault> record = rig.fault();
    QVERIFY(record);
    QCOMPARE(QByteArray::fromStdString(record->device), device);
    QVERIFY2(kind.split('|').contains(QByteArray::fromStdString(record->kind)),
             record->kind.c_str());
    QCOMPARE(record->message, text);
    QCOMPARE(emu.state().value("motor_on").toBool(), false);
    QVERIFY(!rig.enable().empty());  // refused while faulted
    loop.run(3);                     // the loop keeps running: nothing is commanded
    QCOMPARE(emu.state().value("motor_on").toBool(), false);
  }

  void frozenEncoderFromRestFaultsAfterTheRestWindow() {
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off");
    SerialRig rig(looseSettings(emu));
    QCOMPARE(rig.connect(), std::string());
    QCOMPARE(rig.enable(), std::string());
    PacedLoop loop(rig);
    loop.run(3);
    QVERIFY(emu.inject("encoder-frozen"));  // frozen before the shaft ever moves
    loop.deadline = Clock::now();
    loop.control = [](const RigReading&) { return 1.8; };
    const int periods = loop.periodsUntilFault(20);
    const int restPeriods = rig.settings().frozen.restWindowMs / 10;
    // No motion evidence: the rest window must pass (plus up to 3 periods for TC to take and
    // IQ, read every second period, to confirm it).
    QVERIFY2(periods >= restPeriods - 1 && periods <= restPeriods + 5,
             qPrintable(QStringLiteral("faulted after %1 periods").arg(periods)));
    QVERIFY2(contains(rig.faultText(), "position frozen"), rig.faultText().c_str());
    QVERIFY2(!contains(rig.faultText(), "was moving"), rig.faultText().c_str());
    QCOMPARE(emu.state().value("motor_on").toBool(), false);
  }

  void hangupFaultsAndReconnectsToNewPorts() {
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off");
    auto rig = std::make_unique<SerialRig>(looseSettings(emu));
    QCOMPARE(rig->connect(), std::string());
    QCOMPARE(rig->enable(), std::string());
    PacedLoop loop(*rig);
    loop.control = [](const RigReading&) { return 0.5; };
    loop.run(5);
    QVERIFY(emu.inject("hangup"));
    const int periods = loop.periodsUntilFault(10);
    QVERIFY2(periods <= 3, qPrintable(QStringLiteral("faulted after %1 periods").arg(periods)));
    const std::string text = rig->faultText();
    qInfo("hangup: faulted in period %d: %s", periods, text.c_str());
    QVERIFY2(contains(text, emu.drivePath().toStdString()) ||
                 contains(text, emu.encoderPath().toStdString()),
             text.c_str());
    QVERIFY2(contains(text, "hung up or unplugged"), text.c_str());
    // The host cannot reach the drive any more: the drive's own program WDOG stops the motor
    // once the heartbeat has been missing for its timeout (here the loose 1000 ms).
    QTRY_VERIFY_WITH_TIMEOUT(!emu.state().value("motor_on").toBool(), 5000);
    QVERIFY(emu.state().value("wdog").toObject().value("tripped").toBool());
    QCOMPARE(emu.state().value("current_a").toDouble(), 0.0);
    rig->disconnect();
    QVERIFY(emu.reopen());
    rig = std::make_unique<SerialRig>(looseSettings(emu));  // the panel's connect, new paths
    QCOMPARE(rig->connect(), std::string());
    QCOMPARE(rig->enable(), std::string());
    PacedLoop again(*rig);
    again.run(5);
    QVERIFY2(rig->state() == RigState::kEnabled, rig->faultText().c_str());
  }

  void clearFaultWaitsForTheCauseThenReconnects() {
    START_ENABLED_RIG(0.5);
    loop.run(5);
    QVERIFY(emu.inject("encoder-silence"));
    QVERIFY(loop.periodsUntilFault(10) <= SerialSettings{}.encoder.maxBadPolls);
    const std::string still = rig.clearFault();
    QVERIFY2(contains(still, "encoder: still failing"), still.c_str());
    QCOMPARE(rig.state(), RigState::kFaulted);
    QVERIFY(emu.command("clear encoder-silence").value("ok").toBool());
    QCOMPARE(rig.clearFault(), std::string());
    QCOMPARE(rig.state(), RigState::kDisabled);
    QCOMPARE(rig.faultText(), std::string());
    QCOMPARE(rig.enable(), std::string());
    const int before = emu.state().value("tc_count").toInt();
    loop.run(5);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
    QVERIFY(emu.state().value("tc_count").toInt() >= before + 5);
  }

  void latchedDriveFaultClearsOnTheNextEnable() {
    START_ENABLED_RIG(0.5);
    loop.run(5);
    QVERIFY(emu.inject("drive-latched-fault"));
    QVERIFY(loop.periodsUntilFault(10) <= 3);
    QVERIFY2(rig.clearFault().empty(),
             rig.faultText().c_str());         // the drive answers: the link is fine
    const std::string refused = rig.enable();  // MO=1 while the cause persists
    QVERIFY2(contains(refused, "fault latched"), refused.c_str());
    QCOMPARE(rig.state(), RigState::kFaulted);
    QVERIFY(emu.command("clear drive-latched-fault").value("ok").toBool());
    QCOMPARE(rig.clearFault(), std::string());
    QCOMPARE(rig.enable(), std::string());
    loop.run(5);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
    QCOMPARE(emu.state().value("motor_on").toBool(), true);
  }

  void disconnectThenConnectAgain() {
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off");
    SerialRig rig(looseSettings(emu));
    for (int round = 0; round < 3; ++round) {
      QCOMPARE(rig.connect(), std::string());
      QCOMPARE(rig.enable(), std::string());
      PacedLoop loop(rig);
      loop.control = [](const RigReading&) { return 0.3; };
      loop.run(3);
      QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
      rig.disconnect();
      QCOMPARE(rig.state(), RigState::kDisconnected);
      QCOMPARE(emu.state().value("motor_on").toBool(), false);
    }
  }

  void watchdogStopsTheMotorWhenTheLoopStalls() {
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off");
    SerialRig rig(defaultSettings(emu));
    QCOMPARE(rig.connect(), std::string());
    QCOMPARE(rig.enable(), std::string());
    PacedLoop loop(rig);
    loop.control = [](const RigReading&) { return 0.5; };
    loop.run(10);
    const Clock::time_point stalled = Clock::now();  // the loop stops calling the rig
    QTRY_VERIFY_WITH_TIMEOUT(!emu.state().value("motor_on").toBool(), 300);
    const double offAfterMs =
        std::chrono::duration<double, std::milli>(Clock::now() - stalled).count();
    qInfo("watchdog: the emulator reported the motor off %.1f ms after the last command",
          offAfterMs);
    (void)rig.read();  // the loop wakes up: the rig reports what happened
    QCOMPARE(rig.state(), RigState::kFaulted);
    QVERIFY2(contains(rig.faultText(), "watchdog"), rig.faultText().c_str());
    QVERIFY2(contains(rig.faultText(), emu.drivePath().toStdString()), rig.faultText().c_str());
    QCOMPARE(rig.fault().value().device, std::string("loop"));
    QCOMPARE(rig.fault().value().kind, std::string("watchdog"));
    QCOMPARE(rig.clearFault(), std::string());
    QCOMPARE(rig.enable(), std::string());
    loop.deadline = Clock::now();
    loop.run(5);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
  }

  void driveTimeoutStopsTheMotorWhenTheHostFallsSilent() {
    // The host's watchdog set beyond reach (1 s), as if this process had died: the drive's own
    // program WDOG (default 100 ms) must switch the motor off without the host.
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off");
    SerialSettings settings = defaultSettings(emu);
    settings.watchdogPeriods = 100;
    SerialRig rig(settings);
    QCOMPARE(rig.connect(), std::string());
    QCOMPARE(rig.enable(), std::string());
    QVERIFY(emu.state().value("wdog").toObject().value("running").toBool());
    PacedLoop loop(rig);
    loop.control = [](const RigReading&) { return 0.5; };
    loop.run(10);
    const Clock::time_point silent = Clock::now();
    QTRY_VERIFY_WITH_TIMEOUT(!emu.state().value("motor_on").toBool(), 1000);
    const double offAfterMs =
        std::chrono::duration<double, std::milli>(Clock::now() - silent).count();
    qInfo(
        "drive-side timeout: the emulator reported the motor off %.1f ms after the last "
        "command (the heartbeat is up to 2 periods older; timeout 100 ms)",
        offAfterMs);
    QVERIFY2(offAfterMs <= 100.0 + 150.0, qPrintable(QString::number(offAfterMs)));
    const QJsonObject state = emu.state();
    QVERIFY(state.value("wdog").toObject().value("tripped").toBool());
    QCOMPARE(state.value("current_a").toDouble(), 0.0);
    // The host wakes up: its next period finds the motor off and says why.
    loop.run(3);
    QCOMPARE(rig.state(), RigState::kFaulted);
    QVERIFY2(contains(rig.faultText(), "timeout program WDOG switched the motor off (UI[14]=1)"),
             rig.faultText().c_str());
    QCOMPARE(rig.clearFault(), std::string());
    QCOMPARE(rig.enable(), std::string());  // the trip flag is cleared before MO=1
    loop.deadline = Clock::now();
    loop.run(5);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
  }

  void enableIsRefusedWithoutTheDrivesTimeoutProgram() {
    EmulatorProcess emu;
    PS_START_EMULATOR(emu, "--noise", "off", "--no-wdog-program");
    {
      SerialRig rig(looseSettings(emu));
      QCOMPARE(rig.connect(), std::string());  // identify and status still work
      const std::string why = rig.enable();
      QVERIFY2(contains(why, "the drive's timeout program WDOG is not running (PS=-1"),
               why.c_str());
      QVERIFY2(contains(why, "run without a drive-side timeout"), why.c_str());
      QVERIFY2(contains(why, emu.drivePath().toStdString()), why.c_str());
      QCOMPARE(rig.state(), RigState::kDisabled);  // refused, not faulted
      QCOMPARE(emu.state().value("motor_on").toBool(), false);
    }
    SerialSettings bench = looseSettings(emu);
    bench.drive.driveTimeout = false;  // "run without a drive-side timeout"
    SerialRig rig(bench);
    QCOMPARE(rig.connect(), std::string());
    QCOMPARE(rig.enable(), std::string());
    PacedLoop loop(rig);
    loop.control = [](const RigReading&) { return 0.5; };
    loop.run(5);
    QVERIFY2(rig.state() == RigState::kEnabled, rig.faultText().c_str());
    QCOMPARE(emu.state().value("motor_on").toBool(), true);
  }
};

QTEST_GUILESS_MAIN(TestSerialRig)
#include "test_serial_rig.moc"
