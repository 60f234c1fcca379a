#include "experiment/metrics.h"

#include <algorithm>
#include <cmath>

namespace ps {

long countOf(double thetaDeg) { return std::lround(thetaDeg / kCountDeg); }

void BandTracker::add(double tS, long errorCounts, bool judgeable) {
  const bool inBand = std::abs(static_cast<double>(errorCounts)) <= m_bandCounts;
  // Entries and excursions go by the value: a shaft passing through the band has entered it.
  if (inBand) {
    m_entered = true;
  } else if (m_entered) {
    const int sign = errorCounts > 0 ? 1 : -1;
    if (m_lastExcursionSign != 0 && sign != m_lastExcursionSign) m_hunting = true;
    m_lastExcursionSign = sign;
  }
  // Staying in the band needs a signal that can say where the shaft is.
  m_inBandNow = inBand && judgeable;
  if (!m_inBandNow) m_lastOutsideS = tS;
}

std::optional<double> BandTracker::settlingTimeS(double durationS) const {
  // Rounded to the nanosecond: 17.80 + 0.01 is 17.810000000000002 in doubles, and a log should
  // read 17.81.
  const double settledFromS =
      m_lastOutsideS ? std::round((*m_lastOutsideS + kSampleTimeS) * 1e9) / 1e9 : 0.0;
  if (!m_inBandNow || durationS - settledFromS < kMinimumFinalStayS - 1e-9) return std::nullopt;
  return settledFromS;
}

MetricsAccumulator::MetricsAccumulator(double durationS, double bandCounts)
    : m_durationS(durationS), m_band(bandCounts), m_trueBand(bandCounts) {}

void MetricsAccumulator::add(double tS, double setpointDeg, double thetaMeasDeg,
                             double thetaTrueDeg, double driveCurrentA, int jumps) {
  ++m_samples;
  m_metrics.jumps += jumps;
  m_metrics.iaeDegS += std::abs(setpointDeg - thetaMeasDeg) * kSampleTimeS;
  m_metrics.peakCurrentA = std::max(m_metrics.peakCurrentA, std::abs(driveCurrentA));
  m_estimate.add(thetaMeasDeg);
  const long target = countOf(setpointDeg);
  m_lastErrorCounts = target - countOf(*m_estimate.estimateDeg());
  // A window spanning more than two counts is a moving or hunting shaft: outside the band.
  m_band.add(tS, m_lastErrorCounts, m_estimate.steady());
  if (!std::isfinite(thetaTrueDeg)) {
    m_truthKnown = false;
    return;
  }
  m_lastTrueErrorCounts = target - countOf(thetaTrueDeg);
  m_trueBand.add(tS, m_lastTrueErrorCounts);
}

void MetricsAccumulator::add(const Sample& s, double driveCurrentA, int jumps) {
  add(s.tS, s.setpointDeg, s.thetaMeasDeg, s.thetaTrueDeg, driveCurrentA, jumps);
}

Metrics MetricsAccumulator::finish() const {
  Metrics m = m_metrics;
  m.settlingTimeS = m_band.settlingTimeS(m_durationS);
  m.settled = m.settlingTimeS.has_value();
  m.hunting = m_band.hunting();
  if (m_samples == 0) return m;
  m.finalErrorCounts = static_cast<double>(m_lastErrorCounts);
  m.onTarget = m_lastErrorCounts == 0;
  if (m_truthKnown) {
    m.settlingTimeTrueS = m_trueBand.settlingTimeS(m_durationS);
    m.settledTrue = m.settlingTimeTrueS.has_value();
    m.finalErrorTrueCounts = static_cast<double>(m_lastTrueErrorCounts);
  }
  return m;
}

}  // namespace ps
