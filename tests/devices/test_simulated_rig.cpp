// The simulated rig alone: its states, the holding brake, the drive's limit, and that driving it
// with ClosedLoop's control law reproduces the batch runner sample for sample.
#include <QtTest>
#include <cmath>

#include "control/controller.h"
#include "devices/formats/presets.h"
#include "devices/simulated_rig.h"
#include "experiment/runner.h"
#include "test_support.h"

namespace {

ps::Scenario paperScenario(bool noise) {
  const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
  ps::Scenario s = ps::makeScenario(presets.catalog.paperSetup(), ps::ControllerKind::kSwitching, 0,
                                    ps::kNominalPayloadNm, 0.01);
  s.encoder.noiseEnabled = noise;
  s.durationS = 5.0;
  return s;
}

}  // namespace

class TestSimulatedRig : public QObject {
  Q_OBJECT
 private slots:
  void startsDisconnected() {
    ps::SimulatedRig rig(paperScenario(false));
    QCOMPARE(rig.state(), ps::RigState::kDisconnected);
    QVERIFY(!rig.read().has_value());
    QVERIFY(!rig.enable().empty());
    QCOMPARE(rig.state(), ps::RigState::kDisconnected);
  }

  void connectLeavesTheMotorOff() {
    ps::SimulatedRig rig(paperScenario(false));
    QCOMPARE(QString::fromStdString(rig.connect()), QString());
    QCOMPARE(rig.state(), ps::RigState::kDisabled);
    QVERIFY(QString::fromStdString(rig.name()).contains(QStringLiteral("paper-rig")));
    const auto r = rig.read();
    QVERIFY(r.has_value());
    QCOMPARE(r->thetaTrueDeg, 0.01);
    QCOMPARE(r->thetaMeasDeg, ps::Encoder::quantizeDeg(0.01));
  }

  void invalidScenarioIsRefusedOnConnect() {
    ps::Scenario s = paperScenario(false);
    s.plant.inertiaAPerDegS2 = -1.0;
    ps::SimulatedRig rig(s);
    QVERIFY(!rig.connect().empty());
    QCOMPARE(rig.state(), ps::RigState::kDisconnected);
  }

  // Motor off: the brake holds the shaft whatever is commanded (the current is ignored).
  void brakeHoldsWhenDisabled() {
    ps::SimulatedRig rig(paperScenario(false));
    QVERIFY(rig.connect().empty());
    for (int k = 0; k < 300; ++k) {
      const auto r = rig.read();
      QCOMPARE(r->thetaTrueDeg, 0.01);
      QCOMPARE(r->driveCurrentA, 0.0);
      rig.commandCurrent(k % 2 ? 2.0 : -2.0);
    }
  }

  // With the motor on and no current, nothing carries the 70 kg load but friction: it falls.
  void enabledWithoutCurrentGravityPulls() {
    ps::SimulatedRig rig(paperScenario(false));
    QVERIFY(rig.connect().empty());
    QVERIFY(rig.enable().empty());
    QCOMPARE(rig.state(), ps::RigState::kEnabled);
    for (int k = 0; k < 100; ++k) rig.commandCurrent(0.0);
    QVERIFY(rig.read()->thetaTrueDeg < 0.01 - 1e-3);
    rig.disable();
    QCOMPARE(rig.state(), ps::RigState::kDisabled);
    const double held = rig.read()->thetaTrueDeg;
    for (int k = 0; k < 100; ++k) rig.commandCurrent(0.0);
    QCOMPARE(rig.read()->thetaTrueDeg, held);
  }

  void driveSaturatesAtTheCurrentLimit() {
    ps::SimulatedRig rig(paperScenario(false));
    QVERIFY(rig.connect().empty());
    QVERIFY(rig.enable().empty());
    rig.commandCurrent(5.0);
    QCOMPARE(rig.read()->driveCurrentA, ps::kCurrentLimitA);
    rig.commandCurrent(-5.0);
    QCOMPARE(rig.read()->driveCurrentA, -ps::kCurrentLimitA);
  }

  void disconnectStopsReading() {
    ps::SimulatedRig rig(paperScenario(false));
    QVERIFY(rig.connect().empty());
    rig.disconnect();
    QCOMPARE(rig.state(), ps::RigState::kDisconnected);
    QVERIFY(!rig.read().has_value());
  }

  void matchesTheBatchRunner_data() {
    QTest::addColumn<bool>("noise");
    QTest::newRow("noise off") << false;
    QTest::newRow("noise on") << true;
  }
  // Same plant, encoder and seed streams: the rig driven by ClosedLoop's law is the batch run.
  void matchesTheBatchRunner() {
    QFETCH(bool, noise);
    const ps::Scenario s = paperScenario(noise);
    const ps::RunResult batch = ps::runScenario(s);
    ps::SimulatedRig rig(s);
    QVERIFY(rig.connect().empty());
    QVERIFY(rig.enable().empty());
    auto controller = ps::makeController(s.controller);
    controller->reset({ps::Encoder::quantizeDeg(s.theta0Deg), 0.0, s.setpointDeg}, s.phi0A);
    for (const ps::Sample& expected : batch.log) {
      const ps::RigReading r = *rig.read();
      const ps::ControlOutput out = controller->step({r.thetaMeasDeg, r.omegaMeasDegS, 0.0});
      QCOMPARE(r.thetaTrueDeg, expected.thetaTrueDeg);
      QCOMPARE(r.thetaMeasDeg, expected.thetaMeasDeg);
      QCOMPARE(out.currentA, expected.currentA);
      rig.commandCurrent(ps::driveCurrentA(out.currentA, s.compensationA, r.thetaMeasDeg));
    }
  }
};

QTEST_APPLESS_MAIN(TestSimulatedRig)
#include "test_simulated_rig.moc"
