#include "cli/cli_identify_output.h"

#include <cmath>

#include "devices/formats/csv_log.h"

namespace ps::cli {

namespace {

QString num(double v) { return csvNumber(v); }

const PointSpectrum* spectrumOf(const SweepAnalysis& a, std::size_t i) {
  return i < a.spectra.size() ? &a.spectra[i] : nullptr;
}

}  // namespace

QStringList identifyCsvPaths(const IdentifyRequest& q) {
  return identificationCsvPaths(q.csvDir, q.setup.plan.velocitiesDegS.size());
}

QString writeIdentifyCsv(const IdentifyRequest& q, std::span<const SweepPoint> points,
                         const SweepAnalysis& a) {
  return writeIdentificationCsv(q.csvDir, q.setup, points, a);
}

QByteArray identifyJson(const IdentifyRequest& q, std::span<const SweepPoint> points,
                        const SweepAnalysis& a) {
  return identificationJson(q.setup, points, a, q.csvDir);
}

QString identifyText(const IdentifyRequest& q, std::span<const SweepPoint> points,
                     const SweepAnalysis& a) {
  QString out = q.setup.serial
                    ? QStringLiteral("identify: serial rig (drive %1, encoder %2), %3 points\n\n")
                          .arg(QString::fromStdString(q.setup.serial->drive.path),
                               QString::fromStdString(q.setup.serial->encoder.path))
                          .arg(points.size())
                    : QStringLiteral("identify: plant %1, payload %2 Nm, seed %3, %4 points\n\n")
                          .arg(QString::fromStdString(q.setup.plantPreset), num(q.setup.payloadNm))
                          .arg(q.setup.seed)
                          .arg(points.size());
  const FrictionVector paper = paperFrictionModel().toVector();
  const char* units[] = {"A", "A", "A", "A/(deg/s)", "deg/s", "-"};
  out += QStringLiteral("parameter  value       95 % interval             paper (22)  unit\n");
  for (int c = 0; c < kFrictionParameterCount; ++c) {
    const FittedParameter& p = a.fit.parameters[static_cast<std::size_t>(c)];
    out += QStringLiteral("%1  %2  [%3, %4]  %5  %6\n")
               .arg(QLatin1String(kFrictionParameterNames[c]), -9)
               .arg(p.value, 10, 'f', 5)
               .arg(p.ciLow, 10, 'f', 5)
               .arg(p.ciHigh, 10, 'f', 5)
               .arg(paper[c], 10, 'f', 4)
               .arg(QLatin1String(units[c]));
  }
  out += QStringLiteral("residual RMS %1 A over %2 points (%3 degrees of freedom)\n")
             .arg(a.fit.residualRmsA, 0, 'f', 5)
             .arg(a.fit.observations)
             .arg(a.fit.degreesOfFreedom);
  const DriftEstimate& drift = a.fit.drift;
  out += drift.used ? QStringLiteral(
                          "error model: friction drift %1 % (correlation time %2 s) and %3 A "
                          "of each point's own\n\n")
                          .arg(100.0 * drift.relativeStd, 0, 'f', 2)
                          .arg(drift.correlationTimeS, 0, 'f', 1)
                          .arg(drift.pointStdA, 0, 'f', 5)
                    : QStringLiteral("error model: independent errors\n\n");
  out += QStringLiteral(
      "omega_d [deg/s]  omega [deg/s]  u [A]     fit [A]   residual [A]  peak [Hz]\n");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const SweepPoint& p = points[i];
    const PointSpectrum* s = spectrumOf(a, i);
    const double fitted = a.fit.model.currentA(p.meanCosTheta, p.meanOmegaDegS);
    out += QStringLiteral("%1  %2  %3  %4  %5  %6\n")
               .arg(p.omegaTargetDegS, 15, 'f', 3)
               .arg(p.meanOmegaDegS, 13, 'f', 4)
               .arg(p.meanCurrentA, 8, 'f', 4)
               .arg(fitted, 8, 'f', 4)
               .arg(p.meanCurrentA - fitted, 12, 'f', 5)
               .arg(s && s->peak.found ? QString::number(s->peak.frequencyHz, 'f', 3)
                                       : QStringLiteral("-"),
                    9);
  }
  if (a.trend.ok)
    out += QStringLiteral(
               "\nspectrum: peak frequency = %1 Hz/(deg/s) x |omega_d| %2 %3 Hz (r2 %4, %5 "
               "points): a disturbance every %6 deg\n")
               .arg(a.trend.slopeHzPerDegS, 0, 'f', 4)
               .arg(a.trend.interceptHz < 0 ? '-' : '+')
               .arg(std::abs(a.trend.interceptHz), 0, 'f', 4)
               .arg(a.trend.r2, 0, 'f', 3)
               .arg(a.trend.points)
               .arg(a.trend.slopeHzPerDegS > 0 ? 1.0 / a.trend.slopeHzPerDegS : 0.0, 0, 'f', 4);
  else
    out += QStringLiteral("\nspectrum: fewer than 3 prominent peaks, no trend\n");
  if (!q.csvDir.isEmpty()) out += QStringLiteral("csv: ") + q.csvDir + QLatin1Char('\n');
  return out;
}

}  // namespace ps::cli
