// The friction fit on synthetic data from known parameters: exact recovery, honest confidence
// intervals under noise, and a refusal with a reason for every kind of data that cannot
// determine the parameters. Also the t quantiles behind the intervals.
#include <QtTest>
#include <cmath>
#include <random>

#include "identification/friction_fit.h"
#include "identification/student_t.h"
#include "identification/velocity_sweep.h"
#include "test_support.h"

using namespace ps;

Q_DECLARE_METATYPE(ps::FrictionModel)

namespace {

// One observation per default sweep velocity, at angles spread over 0–10°, with optional noise.
std::vector<FrictionObservation> synthetic(const FrictionModel& truth, double noiseA = 0.0,
                                           std::uint64_t seed = 1,
                                           std::vector<double> velocities = {}) {
  if (velocities.empty()) velocities = defaultSweepVelocitiesDegS();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noiseA);
  std::vector<FrictionObservation> out;
  for (std::size_t i = 0; i < velocities.size(); ++i) {
    const double thetaDeg = 10.0 * static_cast<double>(i) / static_cast<double>(velocities.size());
    const double cosTheta = std::cos(thetaDeg * kPi / 180);
    const double u = truth.currentA(cosTheta, velocities[i]) + (noiseA > 0 ? noise(rng) : 0.0);
    out.push_back({cosTheta, velocities[i], u, false});
  }
  return out;
}

void addTruthRows() {
  QTest::addColumn<FrictionModel>("truth");
  QTest::newRow("paper (22)") << paperFrictionModel();
  QTest::newRow("low friction, sharp") << FrictionModel{0.25, 0.15, 0.25, 0.12, 0.06, 2.0};
  QTest::newRow("high friction, soft") << FrictionModel{0.6, 0.4, 0.6, 0.03, 0.2, 1.5};
  QTest::newRow("negative k_g, steep") << FrictionModel{-0.2, 0.2, 0.35, 0.05, 0.15, 4.5};
}

}  // namespace

class TestFrictionFit : public QObject {
  Q_OBJECT

 private slots:
  void recoversExactDataExactly_data() { addTruthRows(); }
  void recoversExactDataExactly() {
    QFETCH(FrictionModel, truth);
    const FrictionFitResult fit = fitFriction(synthetic(truth));
    QVERIFY2(fit.ok, fit.error.c_str());
    const FrictionVector got = fit.model.toVector(), want = truth.toVector();
    for (int c = 0; c < kFrictionParameterCount; ++c)
      PS_NEAR(got[c], want[c], 1e-7 * std::abs(want[c]));
    QVERIFY(fit.residualRmsA < 1e-9);
  }

  void intervalsCoverTheTruthUnderNoise_data() { addTruthRows(); }
  void intervalsCoverTheTruthUnderNoise() {
    QFETCH(FrictionModel, truth);
    constexpr int kTrials = 200;
    constexpr double kNoiseA = 0.004;
    std::array<int, kFrictionParameterCount> covered{};
    double rmsSum = 0.0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const FrictionFitResult fit = fitFriction(synthetic(truth, kNoiseA, 100 + trial));
      QVERIFY2(fit.ok, fit.error.c_str());
      rmsSum += fit.residualRmsA;
      const FrictionVector want = truth.toVector();
      for (int c = 0; c < kFrictionParameterCount; ++c) {
        const FittedParameter& p = fit.parameters[static_cast<std::size_t>(c)];
        covered[static_cast<std::size_t>(c)] += p.ciLow <= want[c] && want[c] <= p.ciHigh;
      }
    }
    // 95 % intervals: over 200 trials a coverage below 88 % would be a real miscalibration.
    for (int c = 0; c < kFrictionParameterCount; ++c)
      QVERIFY2(covered[static_cast<std::size_t>(c)] >= 176,
               qPrintable(QString("%1 covered in %2 of %3 trials")
                              .arg(kFrictionParameterNames[c])
                              .arg(covered[static_cast<std::size_t>(c)])
                              .arg(kTrials)));
    // The residual RMS estimates the noise (times sqrt(dof/N) = 0.91 for 36 points).
    PS_NEAR(rmsSum / kTrials, kNoiseA * std::sqrt(30.0 / 36.0), 0.1 * kNoiseA);
  }

  void reportsFsAsTheSumOfItsParts() {
    const FrictionFitResult fit = fitFriction(synthetic(paperFrictionModel(), 0.004, 7));
    QVERIFY(fit.ok);
    // F_s = F_c + (F_s − F_c): its variance carries the covariance of both parts.
    const auto& fs = fit.parameters[2];
    PS_NEAR(fs.standardError, std::sqrt(fit.covariance(2, 2)), 1e-15);
    PS_NEAR(fs.ciHigh - fs.value, fit.tQuantile * fs.standardError, 1e-12);
    PS_NEAR(fit.tQuantile, 2.0423, 1e-4);  // t(0.975, 30)
  }

  void refuses_data() {
    QTest::addColumn<int>("kind");
    QTest::addColumn<QString>("reason");
    QTest::newRow("too few points") << 0 << "too few points";
    QTest::newRow("one direction only") << 1 << "one direction only";
    QTest::newRow("no points below v_s") << 2 << "Stribeck region is not";
    QTest::newRow("saturated flag") << 3 << "saturated";
    QTest::newRow("current at the limit") << 4 << "saturated";
    QTest::newRow("NaN current") << 5 << "not a finite number";
    QTest::newRow("NaN velocity") << 6 << "not a finite number";
    QTest::newRow("zero velocity") << 7 << "zero velocity";
    QTest::newRow("no Stribeck rise") << 8 << "no Stribeck rise";
  }
  void refuses() {
    QFETCH(int, kind);
    QFETCH(QString, reason);
    const FrictionModel truth = paperFrictionModel();
    std::vector<FrictionObservation> obs = synthetic(truth, 0.002, 3);
    switch (kind) {
      case 0:
        obs.resize(9);
        break;
      case 1:
        std::erase_if(obs, [](const FrictionObservation& o) { return o.omegaDegS < 0; });
        break;
      case 2:
        obs = synthetic(truth, 0.002, 3, {0.3, -0.3, 0.4, -0.4, 0.5, -0.5, 0.7, -0.7, 0.9, -0.9});
        break;
      case 3:
        obs[5].saturated = true;
        break;
      case 4:
        obs[5].currentA = kCurrentLimitA;
        break;
      case 5:
        obs[5].currentA = std::nan("");
        break;
      case 6:
        obs[5].omegaDegS = std::nan("");
        break;
      case 7:
        obs[5].omegaDegS = 0.0;
        break;
      case 8: {
        FrictionModel flat = truth;
        flat.staticA = flat.coulombA;
        obs = synthetic(flat);
        break;
      }
      default:
        QFAIL("unknown case");
    }
    const FrictionFitResult fit = fitFriction(obs);
    QVERIFY(!fit.ok);
    QVERIFY2(QString::fromStdString(fit.error).contains(reason), fit.error.c_str());
  }

  void tQuantiles_data() {
    QTest::addColumn<double>("p");
    QTest::addColumn<int>("dof");
    QTest::addColumn<double>("t");
    // Standard table values.
    QTest::newRow("0.975, 1") << 0.975 << 1 << 12.7062;
    QTest::newRow("0.975, 2") << 0.975 << 2 << 4.3027;
    QTest::newRow("0.975, 10") << 0.975 << 10 << 2.2281;
    QTest::newRow("0.975, 30") << 0.975 << 30 << 2.0423;
    QTest::newRow("0.95, 5") << 0.95 << 5 << 2.0150;
    QTest::newRow("0.025, 10") << 0.025 << 10 << -2.2281;
    QTest::newRow("0.975, 10000") << 0.975 << 10000 << 1.9602;
  }
  void tQuantiles() {
    QFETCH(double, p);
    QFETCH(int, dof);
    QFETCH(double, t);
    PS_NEAR(studentTQuantile(p, dof), t, 1e-4);
    PS_NEAR(studentTCdf(studentTQuantile(p, dof), dof), p, 1e-12);
  }

  void modelIsTheFrictionCurveOf22() {
    const FrictionModel m = paperFrictionModel();
    // Odd friction, even gravity; at high speed Coulomb plus viscous.
    PS_NEAR(m.frictionA(0.3), -m.frictionA(-0.3), 1e-15);
    PS_NEAR(m.frictionA(1e-9), m.staticA, 1e-9);
    PS_NEAR(m.frictionA(0.9), m.coulombA + 0.9 * m.viscousAPerDegS, 1e-9);
    PS_NEAR(m.currentA(0.5, 0.9) + m.currentA(0.5, -0.9), 2 * 0.5 * m.gravityA, 1e-15);
  }
};

QTEST_APPLESS_MAIN(TestFrictionFit)
#include "test_friction_fit.moc"
