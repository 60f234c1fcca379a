#pragma once
// The velocity PID of the constant-velocity experiments (Section IV-A): u = k_p·e_ω + k_i·∫e_ω
// + k_d·ė_ω with e_ω = ω_d − ω. ∫e_ω of the finite-difference velocity telescopes into
// ω_d·t − (θ − θ_0): the integral is the position error against the ramp, so a loop that holds
// it bounded holds the mean velocity at ω_d exactly.
#include <string>

#include "units.h"

namespace ps {

struct VelocityPidGains {
  double kp = 3.0;   // A/(deg/s): above the Stribeck curve's steepest negative slope
  double ki = 20.0;  // A/deg: the stiffness of the ramp-tracking position loop
  double kd = 0.0;   // A/(deg/s²), on the measured velocity (no kick on a target change)

  [[nodiscard]] std::string validate() const;  // empty when usable
};

class VelocityPid {
 public:
  explicit VelocityPid(const VelocityPidGains& gains, double currentLimitA = kCurrentLimitA,
                       double periodS = kSampleTimeS);

  // Starts from rest with no stored action.
  void reset();
  // A new target velocity; the integral carries over, so the command does not jump.
  void setTarget(double omegaDegS) { m_targetDegS = omegaDegS; }
  [[nodiscard]] double target() const { return m_targetDegS; }
  // One period: the measured velocity in, the current command out (saturated at the limit).
  [[nodiscard]] double step(double omegaMeasDegS);
  [[nodiscard]] double integralA() const { return m_integralA; }

 private:
  VelocityPidGains m_gains;
  double m_limitA;
  double m_periodS;
  double m_targetDegS = 0.0;
  double m_integralA = 0.0;
  double m_previousOmegaDegS = 0.0;
  bool m_primed = false;
};

}  // namespace ps
