#include "identification/velocity_pid.h"

#include <algorithm>
#include <cmath>

namespace ps {

std::string VelocityPidGains::validate() const {
  if (!std::isfinite(kp) || !std::isfinite(ki) || !std::isfinite(kd))
    return "velocity PID gains must be finite numbers";
  if (kp <= 0) return "velocity PID k_p must be > 0 A/(deg/s)";
  if (ki <= 0) return "velocity PID k_i must be > 0 A/deg (it holds the mean velocity)";
  if (kd < 0) return "velocity PID k_d must be >= 0";
  return {};
}

VelocityPid::VelocityPid(const VelocityPidGains& gains, double currentLimitA, double periodS)
    : m_gains(gains), m_limitA(currentLimitA), m_periodS(periodS) {}

void VelocityPid::reset() {
  m_integralA = 0.0;
  m_primed = false;
}

double VelocityPid::step(double omegaMeasDegS) {
  const double error = m_targetDegS - omegaMeasDegS;
  const double acceleration = m_primed ? (omegaMeasDegS - m_previousOmegaDegS) / m_periodS : 0.0;
  m_previousOmegaDegS = omegaMeasDegS;
  m_primed = true;
  const double proportional = m_gains.kp * error - m_gains.kd * acceleration;
  const double integral = m_integralA + m_gains.ki * error * m_periodS;
  const double command = proportional + integral;
  // Conditional integration: while saturated, the integral does not wind further outwards.
  if (std::abs(command) <= m_limitA || std::abs(integral) < std::abs(m_integralA))
    m_integralA = integral;
  return std::clamp(command, -m_limitA, m_limitA);
}

}  // namespace ps
