#pragma once
// Helpers shared by the QtTest suites.
#include <QFile>
#include <QJsonArray>
#include <QJsonObject>
#include <QJsonValue>
#include <QString>
#include <QStringList>
#include <QtTest>
#include <cmath>
#include <initializer_list>

#include "experiment/metrics.h"

// QVERIFY that |actual − expected| <= tol, printing both with full precision.
#define PS_NEAR(actual, expected, tol)                            \
  QVERIFY2(std::abs((actual) - (expected)) <= (tol),              \
           qPrintable(QStringLiteral("%1 = %2, expected %3 ± %4") \
                          .arg(QStringLiteral(#actual))           \
                          .arg(double(actual), 0, 'g', 17)        \
                          .arg(double(expected), 0, 'g', 17)      \
                          .arg(double(tol), 0, 'g', 3)))

namespace ps::test {

// A CSV file's lines (CRLF-terminated, as the logs and exports write them); empty when unreadable.
inline QStringList csvLines(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  QStringList lines = QString::fromUtf8(f.readAll()).split(QStringLiteral("\r\n"));
  if (!lines.isEmpty() && lines.last().isEmpty()) lines.removeLast();
  return lines;
}

// A JSON number that is finite (JSON has no NaN; a writer that lets one through writes null).
inline bool isFiniteNumber(const QJsonValue& v) {
  return v.isDouble() && std::isfinite(v.toDouble());
}

// The identification JSON's "parameters" and "residual_rms_a" (the CLI's documented shape, the
// wizard's export): the six parameters of (22) in order, each a finite value inside its finite
// 95 % interval. Empty when right, else what is wrong.
inline QString identificationShapeProblem(const QJsonObject& root) {
  const QJsonObject parameters = root.value("parameters").toObject();
  if (parameters.keys().size() != 6)
    return QStringLiteral("%1 parameters, not 6").arg(parameters.keys().size());
  for (const char* name : {"k_g", "F_c", "F_s", "F_v", "v_s", "delta"}) {
    const QJsonObject p = parameters.value(name).toObject();
    const QJsonArray ci = p.value("ci95").toArray();
    if (!isFiniteNumber(p.value("value")) || ci.size() != 2 || !isFiniteNumber(ci[0]) ||
        !isFiniteNumber(ci[1]))
      return QStringLiteral("%1: no finite value and 95 % interval").arg(name);
    const double value = p.value("value").toDouble();
    if (!(ci[0].toDouble() <= value && value <= ci[1].toDouble()))
      return QStringLiteral("%1: %2 outside its interval").arg(name).arg(value);
  }
  if (!isFiniteNumber(root.value("residual_rms_a"))) return QStringLiteral("residual_rms_a");
  return {};
}

// Every metric equal, exactly: the same run computed two ways (live and batch, written and read
// back) must agree to the bit.
inline void compareMetrics(const Metrics& got, const Metrics& expected) {
  QCOMPARE(got.settled, expected.settled);
  QCOMPARE(got.settlingTimeS.has_value(), expected.settlingTimeS.has_value());
  if (expected.settlingTimeS) QCOMPARE(*got.settlingTimeS, *expected.settlingTimeS);
  QCOMPARE(got.settledTrue, expected.settledTrue);
  QCOMPARE(got.settlingTimeTrueS, expected.settlingTimeTrueS);
  QCOMPARE(got.onTarget, expected.onTarget);
  QCOMPARE(got.finalErrorCounts, expected.finalErrorCounts);
  QCOMPARE(got.finalErrorTrueCounts, expected.finalErrorTrueCounts);
  QCOMPARE(got.hunting, expected.hunting);
  QCOMPARE(got.jumps, expected.jumps);
  QCOMPARE(got.iaeDegS, expected.iaeDegS);
  QCOMPARE(got.peakCurrentA, expected.peakCurrentA);
}

// Every setting a CSV log's header must carry (docs/architecture.md, "Logs"), then the run's
// metrics.
inline constexpr std::initializer_list<const char*> kCsvHeaderKeys = {
    "app",
    "start_time_utc",
    "controller",
    "tuning",
    "kp",
    "ki",
    "kd",
    "plant_preset",
    "payload_nm",
    "gravity_a",
    "friction_scale",
    "inertia_a_per_deg_s2",
    "friction_coulomb_a",
    "friction_static_a",
    "friction_viscous_a_per_deg_s",
    "friction_stribeck_velocity_deg_s",
    "friction_stribeck_exponent",
    "friction_dwell_static_forward_a",
    "friction_dwell_static_backward_a",
    "friction_dwell_time_constant_s",
    "velocity_limit_deg_s",
    "vibration_enabled",
    "vibration_amplitude_a",
    "vibration_wavelength_deg",
    "friction_variation_enabled",
    "friction_variation_relative_std",
    "friction_variation_correlation_time_s",
    "substeps_per_sample",
    "encoder_noise_enabled",
    "encoder_standstill_std_deg",
    "encoder_flicker_hold_s",
    "compensation_a",
    "theta0_deg",
    "omega0_deg_s",
    "setpoint_deg",
    "duration_s",
    "seed",
    "sample_time_s",
    "settled",
    "settling_time_s",
    "settled_true",
    "on_target",
    "final_error_counts",
    "final_error_true_counts",
    "hunting",
    "jumps",
    "iae_deg_s",
    "peak_current_a"};
}  // namespace ps::test
