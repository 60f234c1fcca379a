#include "synthetic_session.h"

#include <cmath>

#include "units.h"

namespace ps::bench {

double SyntheticSession::uniform() {
  m_state ^= m_state >> 12;
  m_state ^= m_state << 25;
  m_state ^= m_state >> 27;
  return static_cast<double>((m_state * 0x2545F4914F6CDD1Dull) >> 11) * 0x1.0p-53;
}

Sample SyntheticSession::next() {
  const double t = static_cast<double>(m_index) * kSampleTimeS;
  const auto step = static_cast<long long>(t / 600.0);
  Sample s{};
  s.tS = t;
  s.setpointDeg = step % 2 == 0 ? 0.0 : 0.01;
  const double counts = std::floor(5.0 * uniform()) - 2.0;
  s.thetaTrueDeg = s.setpointDeg + 0.002 * std::sin(2.0 * kPi * t / 60.0);
  s.thetaMeasDeg = s.thetaTrueDeg + counts * kCountDeg;
  s.omegaMeasDegS = (uniform() - 0.5) * 4.0 * kVelocityQuantumDegS;
  s.phiA = 30.0 * std::sin(0.05 * t) + 0.2 * uniform();
  s.sigmaAPerS = 0.1 * std::cos(0.3 * t) + 0.01 * uniform();
  s.currentA = 0.3 * std::sin(0.05 * t) + 0.05 * uniform();
  s.mode = uniform() < 0.5 ? 1 : -1;
  ++m_index;
  return s;
}

void SyntheticSession::nextInto(std::vector<Sample>& out, std::size_t count) {
  out.clear();
  for (std::size_t i = 0; i < count; ++i) out.push_back(next());
}

}  // namespace ps::bench
