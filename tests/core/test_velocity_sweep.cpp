// The constant-velocity sweep of Section IV-A on the simulated rig: the plan and its refusals,
// the velocity PID, smooth tracking below v_s, recovery of known parameters (the paper's and
// others) with encoder noise on, the ripple's line in the spectrum, progress, cancel, seeds.
#include <QtTest>
#include <atomic>
#include <cmath>

#include "devices/formats/presets.h"
#include "identification/identification.h"
#include "identification/sweep_simulation.h"
#include "test_support.h"

using namespace ps;

Q_DECLARE_METATYPE(ps::FrictionModel)

namespace {

PlantPreset paperRig() { return loadBuiltinPresets().catalog.plants.at("paper-rig"); }

// The paper rig with its friction drift off (dwell-time static friction, ripple and Table II
// noise stay on), optionally with another friction curve and gravity.
PlantParams driftFree(const FrictionModel& truth = paperFrictionModel()) {
  return driftFreePlantWith(paperRig().plant, truth);
}

SweepPlan planOf(std::vector<double> velocities) {
  SweepPlan plan;
  plan.velocitiesDegS = std::move(velocities);
  return plan;
}

QString relativeError(const char* name, double got, double want, double tolerance) {
  const double rel = std::abs(got / want - 1.0);
  return rel <= tolerance ? QString()
                          : QString("%1 = %2, true %3: %4 % off (tolerance %5 %)")
                                .arg(name)
                                .arg(got)
                                .arg(want)
                                .arg(100 * rel, 0, 'f', 1)
                                .arg(100 * tolerance);
}

}  // namespace

class TestVelocitySweep : public QObject {
  Q_OBJECT

 private slots:
  void defaultPlanCoversTheStribeckRegionBothWays() {
    const SweepPlan plan;
    QVERIFY2(plan.validate().empty(), plan.validate().c_str());
    const double vs = paperFrictionModel().stribeckVelocityDegS;
    int below = 0, forward = 0;
    for (double v : plan.velocitiesDegS) {
      below += std::abs(v) < vs;
      forward += v > 0;
      QVERIFY(std::abs(v) <= SweepPlan::kVelocityMargin * kVelocityLimitDegS);
    }
    QCOMPARE(forward * 2, static_cast<int>(plan.velocitiesDegS.size()));
    QVERIFY(below >= 10);
    QVERIFY(std::abs(plan.velocitiesDegS.front()) <= vs / 5);
    QVERIFY(std::abs(plan.velocitiesDegS.back()) >= 8 * vs);
    QVERIFY(plan.plannedExcursionDeg() <= plan.maxExcursionDeg);
    QVERIFY(plan.totalDurationS() < 1300.0);  // about 20 min on a real rig
  }

  void planRefusals_data() {
    QTest::addColumn<int>("kind");
    QTest::addColumn<QString>("reason");
    QTest::newRow("empty") << 0 << "no velocity points";
    QTest::newRow("zero") << 1 << "is zero";
    QTest::newRow("NaN") << 2 << "not a finite number";
    QTest::newRow("beyond the limit") << 3 << "velocity limit";
    QTest::newRow("one direction") << 4 << "both directions";
    QTest::newRow("travels too far") << 5 << "would travel";
    QTest::newRow("no integral gain") << 6 << "k_i";
    QTest::newRow("short window") << 7 << "window";
    QTest::newRow("negative repeats") << 8 << "repeats of a saturated point";
    QTest::newRow("too many repeats") << 9 << "repeats of a saturated point";
  }
  void planRefusals() {
    QFETCH(int, kind);
    QFETCH(QString, reason);
    SweepPlan plan;
    const std::vector<std::vector<double>> lists = {
        {},          {0.1, 0.0, -0.1}, {0.1, std::nan(""), -0.1},
        {1.0, -0.1}, {0.1, 0.2, 0.3},  {0.9, 0.9, 0.9, -0.1}};
    if (kind < static_cast<int>(lists.size())) plan.velocitiesDegS = lists[kind];
    if (kind == 6) plan.gains.ki = 0.0;
    if (kind == 7) plan.windowMinS = 0.5;
    if (kind == 8) plan.saturationRepeats = -1;
    if (kind == 9) plan.saturationRepeats = 6;
    const std::string why = plan.validate();
    QVERIFY2(QString::fromStdString(why).contains(reason), why.c_str());
  }

  void windowsTravelWholeRippleCycles() {
    const SweepPlan plan;
    for (double v : plan.velocitiesDegS) {
      const double w = plan.windowS(v);
      QVERIFY(w >= plan.windowMinS - 1e-9);
      const double cycles = w * std::abs(v) / plan.windowTravelDeg;
      PS_NEAR(cycles, std::round(cycles), 1e-9);
    }
  }

  void pidIntegralIsThePositionError() {
    const VelocityPidGains g{3.0, 20.0, 0.0};
    VelocityPid pid(g);
    pid.setTarget(0.05);
    VelocityEstimator estimator;
    estimator.reset(0.0);
    double theta = 0.0;
    for (int k = 1; k <= 300; ++k) {  // the command stays inside the 2 A limit
      theta = 0.03 * k * kSampleTimeS + 0.001 * std::sin(0.1 * k);  // some path, slower than 0.05
      (void)pid.step(estimator.update(theta));
    }
    // k_i ∫(ω_d − ω) dt telescopes to k_i (ω_d t − θ).
    PS_NEAR(pid.integralA(), g.ki * (0.05 * 300 * kSampleTimeS - theta), 1e-9);
  }

  void pidStopsWindingAtTheCurrentLimit() {
    VelocityPid pid(VelocityPidGains{3.0, 20.0, 0.0}, 2.0);
    pid.setTarget(0.5);
    double u = 0.0;
    for (int k = 0; k < 1000; ++k) u = pid.step(0.0);  // a shaft that never moves
    QCOMPARE(u, 2.0);
    QVERIFY(pid.integralA() <= 2.0);  // not 20·0.5·10 = 100 A
  }

  void tracksSmoothlyBelowTheStribeckVelocity() {
    const SweepRunResult run =
        runVelocitySweep(planOf({0.02, -0.02, 0.05, -0.05}), driftFree(), paperRig().encoder, 1);
    QCOMPARE(run.points.size(), std::size_t{4});
    for (const SweepPoint& p : run.points) {
      PS_NEAR(p.meanOmegaDegS, p.omegaTargetDegS, 0.005 * std::abs(p.omegaTargetDegS));
      QVERIFY2(p.velocityRippleRel < 0.1, qPrintable(QString::number(p.velocityRippleRel)));
      QVERIFY(!p.saturated);
    }
  }

  void tableIIIInnerLoopGainsStickSlipThere() {
    // The cascade's inner loop (0.5, 1.0, 0) barely exceeds the Stribeck curve's negative slope
    // (≈ 0.5 A/(deg/s)) and holds the ramp loosely: at 0.02 deg/s it stick-slips.
    SweepPlan plan = planOf({0.02, -0.02});
    plan.gains = {0.5, 1.0, 0.0};
    const SweepRunResult run = runVelocitySweep(plan, driftFree(), paperRig().encoder, 1);
    for (const SweepPoint& p : run.points)
      QVERIFY2(p.velocityRippleRel > 0.3, qPrintable(QString::number(p.velocityRippleRel)));
  }

  void recoversKnownParameters_data() {
    QTest::addColumn<FrictionModel>("truth");
    QTest::addColumn<int>("seed");
    QTest::newRow("(22), seed 1") << paperFrictionModel() << 1;
    QTest::newRow("(22), seed 2") << paperFrictionModel() << 2;
    QTest::newRow("(22), seed 3") << paperFrictionModel() << 3;
    QTest::newRow("low friction, sharp, seed 4")
        << FrictionModel{0.25, 0.15, 0.25, 0.12, 0.06, 2.0} << 4;
    QTest::newRow("high friction, soft, seed 5")
        << FrictionModel{0.6, 0.4, 0.6, 0.03, 0.2, 1.5} << 5;
  }
  void recoversKnownParameters() {
    QFETCH(FrictionModel, truth);
    QFETCH(int, seed);
    const SweepRunResult run =
        runVelocitySweep(SweepPlan{}, driftFree(truth), paperRig().encoder, seed);
    const SweepAnalysis a = analyzeSweep(run.points);
    QVERIFY2(a.fit.ok, a.fit.error.c_str());
    const FrictionVector got = a.fit.model.toVector(), want = truth.toVector();
    for (int c = 0; c < kFrictionParameterCount; ++c) {
      const double tolerance = c >= 4 ? 0.15 : 0.05;  // v_s, δ: 15 %; the levels: 5 %
      const QString why = relativeError(kFrictionParameterNames[c], got[c], want[c], tolerance);
      QVERIFY2(why.isEmpty(), qPrintable(why));
    }
  }

  void paperRigRecoversTheLevelsOf22() {
    // The full preset, friction drift (3 %, 30 s) included. The drift limits what a steady-state
    // fit can resolve: F_v, v_s and delta scatter beyond 5/15 % over seeds (docs/identification.md
    // gives the spread); gravity and the friction levels stay within 5 %.
    const PlantPreset rig = paperRig();
    const SweepAnalysis a = analyzeSweep(runVelocitySweep({}, rig.plant, rig.encoder, 1).points);
    QVERIFY2(a.fit.ok, a.fit.error.c_str());
    const FrictionModel truth = paperFrictionModel();
    for (const QString& why : {relativeError("k_g", a.fit.model.gravityA, truth.gravityA, 0.05),
                               relativeError("F_c", a.fit.model.coulombA, truth.coulombA, 0.05),
                               relativeError("F_s", a.fit.model.staticA, truth.staticA, 0.05)})
      QVERIFY2(why.isEmpty(), qPrintable(why));
  }

  void observationsCarryTheirWindowAndItsHalves() {
    // What the drift error model needs: when each window ran, and its two halves with the same
    // means (their time-weighted average is the window's, exactly).
    const SweepPlan plan = planOf({0.3, -0.3, 0.05, -0.05});
    const SweepRunResult run = runVelocitySweep(plan, driftFree(), paperRig().encoder, 1);
    const std::vector<FrictionObservation> obs = frictionObservations(run.points);
    QCOMPARE(obs.size(), run.points.size());
    double lastEndS = 0.0;
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const SweepPoint& p = run.points[i];
      const FrictionObservation& o = obs[i];
      PS_NEAR(o.windowStartS, p.samples[p.windowStart].tS, 1e-9);
      PS_NEAR(o.windowEndS - o.windowStartS, plan.windowS(p.omegaTargetDegS), 1e-6);
      QVERIFY(o.windowStartS >= lastEndS + plan.settleS - 1e-6);  // after the point's settle
      lastEndS = o.windowEndS;
      QCOMPARE(o.blocks.size(), std::size_t{2});
      PS_NEAR(o.blocks[0].startS, o.windowStartS, 1e-9);
      PS_NEAR(o.blocks[0].endS, o.blocks[1].startS, 1e-9);
      PS_NEAR(o.blocks[1].endS, o.windowEndS, 1e-9);
      double current = 0.0, omega = 0.0, cosTheta = 0.0;
      for (const FrictionBlock& b : o.blocks) {
        const double w = (b.endS - b.startS) / (o.windowEndS - o.windowStartS);
        current += w * b.currentA;
        omega += w * b.omegaDegS;
        cosTheta += w * b.cosTheta;
      }
      PS_NEAR(current, o.currentA, 1e-12);
      PS_NEAR(omega, o.omegaDegS, 1e-12);
      PS_NEAR(cosTheta, o.cosTheta, 1e-12);
    }
  }

  void paperRigFitMeasuresItsDrift() {
    // The fit's error model sees the preset's friction drift (3 %, 30 s) in one default sweep,
    // and on the drift-free rig finds next to none.
    const PlantPreset rig = paperRig();
    const SweepAnalysis a = analyzeSweep(runVelocitySweep({}, rig.plant, rig.encoder, 1).points);
    QVERIFY2(a.fit.ok, a.fit.error.c_str());
    QVERIFY(a.fit.drift.used);
    QVERIFY2(a.fit.drift.relativeStd > 0.015 && a.fit.drift.relativeStd < 0.06,
             qPrintable(QString::number(a.fit.drift.relativeStd)));
    QVERIFY2(a.fit.drift.correlationTimeS > 8 && a.fit.drift.correlationTimeS < 120,
             qPrintable(QString::number(a.fit.drift.correlationTimeS)));
    const SweepAnalysis still =
        analyzeSweep(runVelocitySweep({}, driftFree(), rig.encoder, 1).points);
    QVERIFY2(still.fit.ok, still.fit.error.c_str());
    QVERIFY2(still.fit.drift.relativeStd < 0.003,
             qPrintable(QString::number(still.fit.drift.relativeStd)));
  }

  void spectrumPeakFollowsTheRipple() {
    PlantParams plant = driftFree();
    plant.vibration = {true, 0.02, 0.75};  // not the preset's 1.125°
    const SweepRunResult run = runVelocitySweep(
        planOf({0.3, -0.3, 0.5, -0.5, 0.7, -0.7, 0.9, -0.9}), plant, paperRig().encoder, 6);
    const SweepAnalysis a = analyzeSweep(run.points);
    for (const PointSpectrum& s : a.spectra) {
      const double expectedHz = std::abs(s.omegaTargetDegS) / 0.75;
      QVERIFY(s.peak.found);
      const double binHz = s.spectrum.frequencyHz[1];
      QVERIFY2(std::abs(s.peak.frequencyHz - expectedHz) < binHz,
               qPrintable(QString("%1 deg/s: peak %2 Hz, ripple %3 Hz")
                              .arg(s.omegaTargetDegS)
                              .arg(s.peak.frequencyHz)
                              .arg(expectedHz)));
    }
    QVERIFY(a.trend.ok);
    PS_NEAR(a.trend.slopeHzPerDegS, 1.0 / 0.75, 0.02 / 0.75);
  }

  void reportsProgressAndCancels() {
    std::atomic<bool> cancel{false};
    double last = -1.0;
    bool monotone = true;
    SweepRunOptions options;
    options.cancel = &cancel;
    options.onProgress = [&](const SweepProgress& p) {
      monotone = monotone && p.fraction >= last;
      last = p.fraction;
      if (p.point >= 2) cancel = true;
    };
    const SweepPlan plan = planOf({0.5, -0.5, 0.6, -0.6, 0.7, -0.7});
    const SweepRunResult run = runVelocitySweep(plan, driftFree(), paperRig().encoder, 1, options);
    QVERIFY(monotone);
    QVERIFY(run.cancelled);
    QCOMPARE(run.points.size(), std::size_t{2});

    last = -1.0;
    options.cancel = nullptr;
    options.onProgress = [&](const SweepProgress& p) { last = p.fraction; };
    const SweepRunResult full = runVelocitySweep(plan, driftFree(), paperRig().encoder, 1, options);
    QVERIFY(!full.cancelled);
    QCOMPARE(full.points.size(), plan.velocitiesDegS.size());
    QCOMPARE(last, 1.0);
  }

  void sameSeedSameData() {
    const PlantPreset rig = paperRig();
    const SweepPlan plan = planOf({0.1, -0.1});
    const auto a = runVelocitySweep(plan, rig.plant, rig.encoder, 9).points;
    const auto b = runVelocitySweep(plan, rig.plant, rig.encoder, 9).points;
    const auto c = runVelocitySweep(plan, rig.plant, rig.encoder, 10).points;
    QCOMPARE(a[1].samples.size(), b[1].samples.size());
    QCOMPARE(a[1].meanCurrentA, b[1].meanCurrentA);
    QCOMPARE(a[1].samples.back().thetaMeasDeg, b[1].samples.back().thetaMeasDeg);
    QVERIFY(a[1].meanCurrentA != c[1].meanCurrentA);
  }

  void saturationSpoilsOnlyWhenSustained_data() {
    QTest::addColumn<int>("glitches");  // periods reading 100 deg/s, from the window's 51st on
    QTest::addColumn<int>("spacing");   // 1: in a row
    QTest::addColumn<int>("repeats");
    QTest::addColumn<double>("maxExcursionDeg");
    QTest::addColumn<int>("attempts");
    QTest::addColumn<bool>("saturated");
    QTest::addColumn<int>("saturatedPeriods");  // of the attempt kept
    QTest::addColumn<double>("discardedS");
    // One clip (a host stall's spike): counted, the window kept.
    QTest::newRow("one clipped period") << 1 << 1 << 2 << 30.0 << 1 << false << 1 << 0.0;
    QTest::newRow("nine scattered clips") << 9 << 5 << 2 << 30.0 << 1 << false << 9 << 0.0;
    // 100 settle + 60 window periods dropped (the 10th clip in a row is the 60th).
    QTest::newRow("sustained, repeated") << 10 << 1 << 2 << 30.0 << 2 << false << 0 << 1.60;
    QTest::newRow("ten scattered clips, repeated")
        << 10 << 5 << 2 << 30.0 << 2 << false << 0 << 1.96;
    QTest::newRow("sustained, repeats off") << 10 << 1 << 0 << 30.0 << 1 << true << 10 << 0.0;
    // The plan travels 0.2 deg; with the 0.16 deg already covered a repeat would reach 0.36.
    QTest::newRow("sustained, no room to repeat") << 10 << 1 << 2 << 0.3 << 1 << true << 10 << 0.0;
  }
  void saturationSpoilsOnlyWhenSustained() {
    // An ideal axis reports ω_meas = ω_d, except the glitch periods in the first window, which
    // read 100 deg/s (what a finite difference over a host stall looks like): u hits the limit.
    QFETCH(int, glitches);
    QFETCH(int, spacing);
    QFETCH(int, repeats);
    QFETCH(double, maxExcursionDeg);
    QFETCH(int, attempts);
    QFETCH(bool, saturated);
    QFETCH(int, saturatedPeriods);
    QFETCH(double, discardedS);
    SweepPlan plan = planOf({0.1, -0.1});
    plan.settleS = 1.0;
    plan.windowMinS = 1.0;
    plan.windowTravelDeg = 0.0;
    plan.saturationRepeats = repeats;
    plan.maxExcursionDeg = maxExcursionDeg;
    QVERIFY2(plan.validate().empty(), plan.validate().c_str());
    VelocitySweep sweep(plan);
    double theta = 0.0, lastProgress = 0.0;
    long step = 0;
    bool progressOk = true;
    while (!sweep.finished() && step < 2000) {
      const double target = plan.velocitiesDegS[sweep.pointIndex()];
      const long sinceFirst = step - 150;  // settle is 100 periods: inside the first window
      const bool glitch =
          sinceFirst >= 0 && sinceFirst % spacing == 0 && sinceFirst / spacing < glitches;
      theta += target * kSampleTimeS;
      (void)sweep.step(theta, glitch ? 100.0 : target);
      progressOk = progressOk && sweep.progress() <= 1.0;
      lastProgress = sweep.progress();
      ++step;
    }
    QVERIFY(sweep.finished());
    QVERIFY(progressOk);
    QCOMPARE(lastProgress, 1.0);
    const SweepPoint& first = sweep.points().front();
    QCOMPARE(first.attempts, attempts);
    QCOMPARE(first.saturated, saturated);
    QCOMPARE(first.saturatedPeriods, saturatedPeriods);
    QCOMPARE(first.longestSaturationPeriods, std::min(saturatedPeriods, spacing == 1 ? 10 : 1));
    QCOMPARE(first.samples.size(), std::size_t{200});    // one whole settle and window
    QCOMPARE(first.discardedS + 1.0, discardedS + 1.0);  // fuzzy compare, 0 included
    QCOMPARE(step, 400L + std::lround(discardedS / kSampleTimeS));
    QCOMPARE(sweep.points().back().attempts, 1);
    QVERIFY(!sweep.points().back().saturated);
  }

  void saturatedSweepIsRefused() {
    // A drive limited to 0.6 A cannot carry gravity plus friction forwards (≈ 0.7 A).
    SweepPlan plan = planOf({0.05, -0.05, 0.1, -0.1, 0.2, -0.2, 0.3, -0.3, 0.5, -0.5, 0.7, -0.7});
    plan.currentLimitA = 0.6;
    const SweepRunResult run = runVelocitySweep(plan, driftFree(), paperRig().encoder, 1);
    bool anySaturated = false;
    for (const SweepPoint& p : run.points) {
      anySaturated = anySaturated || p.saturated;
      if (p.saturated) QCOMPARE(p.attempts, 1 + plan.saturationRepeats);  // repeats did not help
    }
    QVERIFY(anySaturated);
    FrictionFitOptions options;
    options.currentLimitA = plan.currentLimitA;
    const SweepAnalysis a = analyzeSweep(run.points, options);
    QVERIFY(!a.fit.ok);
    QVERIFY2(QString::fromStdString(a.fit.error).contains("saturated"), a.fit.error.c_str());
  }
};

QTEST_GUILESS_MAIN(TestVelocitySweep)
#include "test_velocity_sweep.moc"
