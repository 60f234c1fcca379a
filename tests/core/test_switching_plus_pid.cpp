// Switching PID+ ("switching-plus"): our extension of the switching PID, not the paper's law.
// Flow (8), jump maps (12) and D_σ (20a) are the paper's; D_v+ adds the stop test (11b) on the
// least-squares slope of the last 10 readings and is tested again right after g_σ.
#include <QtTest>

#include <array>
#include <cmath>
#include <numeric>

#include "control/switching_pid.h"
#include "control/switching_plus_pid.h"
#include "devices/formats/presets.h"
#include "experiment/paper_scenarios.h"
#include "experiment/runner.h"
#include "test_support.h"

using namespace ps;

namespace {
constexpr double kKp = 25.0, kKi = 4.5;  // Table III
constexpr int kWindow = SlopeVelocityEstimator::kSlopeWindow;

// A reading of `counts` counts with the setpoint at 0; ω is the finite difference of readings.
ControlInput reading(double counts, double previousCounts) {
  return {counts * kCountDeg, (counts - previousCounts) * kVelocityQuantumDegS, 0.0};
}

// The slope, in velocity quanta Δω, of n readings quantaPerPeriod·j + errors[j] counts.
double slopeQuanta(double quantaPerPeriod, const std::array<double, 16>& errors, int n) {
  SlopeVelocityEstimator e;
  for (int j = 0; j < n; ++j) e.add((quantaPerPeriod * j + errors[std::size_t(j)]) * kCountDeg);
  return *e.slopeDegS() / kVelocityQuantumDegS;
}

// Worst slope error over every vertex of the error box [−bound, bound]^n (a linear functional of
// the errors reaches its extremes at the vertices).
double worstSlopeError(double bound, int n) {
  double worst = 0.0;
  for (int mask = 0; mask < (1 << n); ++mask) {
    std::array<double, 16> errors{};
    for (int j = 0; j < n; ++j) errors[std::size_t(j)] = (mask >> j & 1) ? bound : -bound;
    worst = std::max(worst, std::abs(slopeQuanta(0.0, errors, n)));
  }
  return worst;
}

// Settled by the estimated count (issue 11's criterion): the mean of the last 50 readings, rounded
// to a count, within ±1 count of the target over (at least) the last second of the run.
bool settledByEstimate(const std::vector<Sample>& log) {
  if (log.size() < 150) return false;
  for (std::size_t k = log.size() - 100; k < log.size(); ++k) {
    double sum = 0.0;
    for (std::size_t j = k - 49; j <= k; ++j) sum += log[j].thetaMeasDeg;
    const long estimate = std::lround(sum / 50.0 / kCountDeg);
    if (std::abs(estimate - std::lround(log[k].setpointDeg / kCountDeg)) > 1) return false;
  }
  return true;
}
}  // namespace

class TestSwitchingPlusPid : public QObject {
  Q_OBJECT

 private:
  PresetCatalog m_catalog;

  // Settled runs over the spread's starts (held out: the law was developed on other starts and
  // seeds 101..120) with seeds 1..seeds at a payload.
  [[nodiscard]] int settledRuns(ControllerKind kind, double payloadNm, int seeds) const {
    std::vector<Scenario> runs;
    for (double start : spreadStartsDeg())
      for (int seed = 1; seed <= seeds; ++seed) {
        Scenario s = makeScenario(m_catalog.paperSetup("paper-rig"), kind, 0, payloadNm, start);
        s.seed = static_cast<std::uint64_t>(seed);
        runs.push_back(s);
      }
    int settled = 0;
    for (const RunResult& r : runScenarios(runs, RunOptions{true, nullptr}))
      settled += settledByEstimate(r.log);
    return settled;
  }

 private slots:
  void initTestCase() {
    const PresetLoadResult presets = loadBuiltinPresets();
    QVERIFY2(presets.error.isEmpty(), qPrintable(presets.error));
    m_catalog = presets.catalog;
  }

  void isNamedAsOursAndStartsLikeThePapersLaw() {
    SwitchingPlusPid pid(PidGains{});
    QVERIFY(pid.name() == "switching-plus");
    QCOMPARE(controllerName(ControllerKind::kSwitchingPlus), std::string("switching-plus"));
    QCOMPARE(controllerFromName("switching-plus"), std::optional(ControllerKind::kSwitchingPlus));
    pid.reset(reading(-20, -20), std::nullopt);
    QCOMPARE(pid.mode(), 1);
    PS_NEAR(pid.phiA(), kKp * 20 * kCountDeg, 1e-15);  // φ(0) = (k_p/k_i)·σ(0)
  }

  // Between jumps the flow is the paper's (8), step for step the switching PID's.
  void flowBetweenJumpsIsThePapers() {
    SwitchingPlusPid plus(PidGains{});
    SwitchingPid paper(PidGains{}, JumpSets::kRobust);
    plus.reset(reading(-40, -40), 0.3);
    paper.reset(reading(-40, -40), 0.3);
    double previous = -40;
    for (int k = 1; k <= 30; ++k) {
      const double counts = -40 + k;
      const ControlOutput a = plus.step(reading(counts, previous));
      const ControlOutput b = paper.step(reading(counts, previous));
      previous = counts;
      QCOMPARE(a.jumps, 0);
      QCOMPARE(b.jumps, 0);
      PS_NEAR(a.phiA, b.phiA, 1e-15);
      PS_NEAR(a.currentA, b.currentA, 1e-15);
      PS_NEAR(a.sigmaAPerS, b.sigmaAPerS, 1e-15);
    }
  }

  // g_σ (12a) on D_σ (20a), unchanged: the reading of the target flips φ while the shaft moves
  // on at two counts per period, so the brake stays on (no g_v in the same period).
  void sigmaJumpFlipsPhiWhileTheShaftMovesOn() {
    SwitchingPlusPid pid(PidGains{});
    pid.reset(reading(-20, -20), 0.3);
    double previous = -20, phi = 0.3;
    for (double counts = -18; counts < 0; counts += 2) {
      const ControlOutput out = pid.step(reading(counts, previous));
      phi += kKp * (counts - previous) * -kCountDeg + kSampleTimeS * kKi * -counts * kCountDeg;
      previous = counts;
      QCOMPARE(out.jumps, 0);
      QVERIFY(out.phiA * out.sigmaAPerS > 0.0);
    }
    const ControlOutput out = pid.step(reading(0, previous));
    phi += kKp * previous * kCountDeg;
    QCOMPARE(out.jumps, 1);
    QCOMPARE(out.mode, -1);
    PS_NEAR(out.phiA, -phi, 1e-12);
  }

  // g_v (12b) when the shaft has stopped: readings that no longer move bring the slope below
  // Δω/2 within the window, and φ restarts from (k_p/k_i)σ.
  void velocityJumpResetsPhiWhenTheShaftStops() {
    SwitchingPlusPid pid(PidGains{});
    pid.reset(reading(-20, -20), 0.3);
    double previous = -20;
    for (double counts = -18; counts <= 2; counts += 2) {
      (void)pid.step(reading(counts, previous));
      previous = counts;
    }
    QCOMPARE(pid.mode(), -1);  // crossed at 0, braking, 2 counts past
    int periodsAtRest = 0;
    ControlOutput out;
    do {
      out = pid.step(reading(2, previous));
      previous = 2;
      ++periodsAtRest;
    } while (out.mode == -1 && periodsAtRest < 2 * kWindow);
    QCOMPARE(out.jumps, 1);
    QCOMPARE(out.mode, 1);
    QVERIFY(periodsAtRest <= kWindow);
    PS_NEAR(out.phiA, kKp / kKi * out.sigmaAPerS, 1e-15);
  }

  // A shaft resting one count short reads the target count once (Table II's flicker): the
  // paper's law flips the charged φ and pushes the shaft away; ours takes g_σ and, the shaft being
  // at rest, g_v in the same period, so φ restarts from (k_p/k_i)σ instead.
  void restingShaftReadingTheTargetOnceRestartsPhiInsteadOfFlippingIt() {
    SwitchingPlusPid plus(PidGains{});
    SwitchingPid paper(PidGains{}, JumpSets::kRobust);
    plus.reset(reading(-1, -1), 0.3);
    paper.reset(reading(-1, -1), 0.3);
    for (int k = 0; k < kWindow; ++k) {
      QCOMPARE(plus.step(reading(-1, -1)).jumps, 0);
      QCOMPARE(paper.step(reading(-1, -1)).jumps, 0);
    }
    const ControlOutput ours = plus.step(reading(0, -1));
    const ControlOutput theirs = paper.step(reading(0, -1));
    QCOMPARE(theirs.mode, -1);
    QVERIFY(theirs.phiA < -0.25);  // the charged φ, flipped
    QCOMPARE(ours.jumps, 2);       // g_σ then g_v
    QCOMPARE(ours.mode, 1);
    PS_NEAR(ours.phiA, kKp / kKi * ours.sigmaAPerS, 1e-15);
  }

  // Why 10 readings: errors bounded by ±1.5 counts (±1 count of flicker, Fig. 4, plus half a
  // count of quantization) move the slope by at most 0.45 Δω over 10 readings, 0.50 Δω over 9.
  void slopeWindowIsTheSmallestThatNoiseCannotFakeHalfAQuantum() {
    QVERIFY(worstSlopeError(1.5, kWindow) < 0.5);
    PS_NEAR(worstSlopeError(1.5, kWindow), 1.5 * 25.0 / 82.5, 1e-12);
    QVERIFY(worstSlopeError(1.5, kWindow - 1) >= 0.5 - 1e-12);
  }

  // The stop test against every flicker pattern: a shaft at rest is always in D_v+ (the flicker
  // of ±1 count cannot fake half a quantum), a shaft moving on at one count per period never is
  // through the slope, whatever the single readings say.
  void stopTestIsNotFooledBySingleFlickerReadings() {
    std::array<double, 16> errors{};
    int patterns = 0;
    for (int code = 0; code < 59049; ++code) {  // 3^10 flicker patterns of −1, 0, +1 count
      int c = code;
      for (int j = 0; j < kWindow; ++j, c /= 3) errors[std::size_t(j)] = c % 3 - 1;
      const double atRest = slopeQuanta(0.0, errors, kWindow);
      QVERIFY(std::abs(atRest) <= 0.31);
      // After g_σ for a crossing in +θ, φ < 0; ω_m = 0 keeps the paper's (20b) out of the test.
      QVERIFY(SwitchingPlusPid::inVelocityJumpSet(-0.3, +1, 0.0, atRest * kVelocityQuantumDegS));
      // Moving on at Δω with flicker and the worst quantization phase (±0.5 count).
      for (double phase : {-0.5, 0.5}) {
        std::array<double, 16> moving = errors;
        for (int j = 0; j < kWindow; ++j) moving[std::size_t(j)] += j % 2 ? phase : -phase;
        const double slope = slopeQuanta(1.0, moving, kWindow) * kVelocityQuantumDegS;
        QVERIFY(!SwitchingPlusPid::inVelocityJumpSet(-0.3, +1, 0.0, slope));
      }
      ++patterns;
    }
    QCOMPARE(patterns, 59049);
  }

  // The paper's (20b) is kept inside D_v+: a reading that turns back with φ fires g_v at once.
  void papersVelocitySetIsKept() {
    const double fast = 3.0 * kVelocityQuantumDegS;  // the slope says: still moving on
    QVERIFY(SwitchingPlusPid::inVelocityJumpSet(-0.3, +1, -kVelocityQuantumDegS, fast));
    QVERIFY(!SwitchingPlusPid::inVelocityJumpSet(-0.3, +1, +kVelocityQuantumDegS, fast));
  }

  // What the law guarantees in discrete time on closed-loop runs with Table II's noise: flowing
  // in s = +1 ⇒ φσ > 0; every period ends either flowing or right after g_σ (s = −1, φσ ≥ 0) or
  // after g_v (s = +1, φ = (k_p/k_i)σ); at most two jumps a period.
  void discreteInvariantsHoldInClosedLoop_data() {
    QTest::addColumn<double>("payloadNm");
    QTest::addColumn<double>("theta0Deg");
    QTest::newRow("200 Nm, +0.01 deg") << 200.0 << 0.01;
    QTest::newRow("100 Nm, -0.5 deg") << 100.0 << -0.5;
  }
  void discreteInvariantsHoldInClosedLoop() {
    QFETCH(double, payloadNm);
    QFETCH(double, theta0Deg);
    ClosedLoop loop(makeScenario(m_catalog.paperSetup("paper-rig"), ControllerKind::kSwitchingPlus,
                                 0, payloadNm, theta0Deg));
    int mode = 1, sigmaJumps = 0, velocityJumps = 0;
    for (int k = 0; k < 15000; ++k) {
      const Sample s = loop.step();
      const int jumps = loop.lastJumps();
      QVERIFY(jumps <= 2);
      if (jumps == 0) {
        QCOMPARE(s.mode, mode);
        if (mode == 1) QVERIFY(s.phiA * s.sigmaAPerS > 0.0);
      } else if (s.mode == -1) {
        QCOMPARE(jumps, 1);
        QVERIFY(s.phiA * s.sigmaAPerS >= 0.0);
        ++sigmaJumps;
      } else {
        PS_NEAR(s.phiA, kKp / kKi * s.sigmaAPerS, 1e-12);
        velocityJumps += 1;
        sigmaJumps += jumps - 1;
      }
      mode = s.mode;
    }
    QVERIFY(sigmaJumps >= 1);
    QVERIFY(velocityJumps >= 1);
  }

  // A small held-out spread (the spread's 16 starts, seeds 1..2) at 200 Nm, where the paper's law
  // ends two counts off in half the runs: ours settles in ≥ 90 % (docs/controllers.md has the
  // full table, positioner-plus-eval), and at the nominal payload it is no worse than the paper's.
  void settlesTheHeldOutSpreadWhereThePapersLawDoesNot() {
    const int runs = 32;
    const int plus200 = settledRuns(ControllerKind::kSwitchingPlus, 200.0, 2);
    const int paper200 = settledRuns(ControllerKind::kSwitching, 200.0, 2);
    QVERIFY2(plus200 >= 0.9 * runs, qPrintable(QStringLiteral("%1 of %2").arg(plus200).arg(runs)));
    QVERIFY2(plus200 >= paper200 + runs / 4,
             qPrintable(QStringLiteral("plus %1, paper %2").arg(plus200).arg(paper200)));
    const int plusNominal = settledRuns(ControllerKind::kSwitchingPlus, kNominalPayloadNm, 2);
    const int paperNominal = settledRuns(ControllerKind::kSwitching, kNominalPayloadNm, 2);
    qInfo("settled of %d: 200 Nm plus %d, paper %d; 411.85 Nm plus %d, paper %d", runs, plus200,
          paper200, plusNominal, paperNominal);
    QVERIFY2(plusNominal >= paperNominal,
             qPrintable(QStringLiteral("plus %1, paper %2").arg(plusNominal).arg(paperNominal)));
  }
};

QTEST_APPLESS_MAIN(TestSwitchingPlusPid)
#include "test_switching_plus_pid.moc"
