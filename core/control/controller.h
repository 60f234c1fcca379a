#pragma once
// The common shape of the position controllers: one call per sampling period with the measured
// angle and the finite-difference velocity; out come the current and the diagnostics.
#include <memory>
#include <optional>
#include <string>

#include "model/saturation.h"
#include "units.h"

namespace ps {

struct PidGains {
  double kp = 25.0;  // A/deg
  double ki = 4.5;   // A/(deg·s)
  double kd = 0.2;   // A/(deg/s)

  // Finiteness and Assumption 1 (k_p > 0, k_i > 0, k_p·k_d > k_i); empty when satisfied.
  [[nodiscard]] std::string validateAssumption1() const;
};

struct ControlInput {
  double thetaMeasDeg = 0.0;
  double omegaMeasDegS = 0.0;
  double setpointDeg = 0.0;
};

struct ControlOutput {
  double currentA = 0.0;    // u, before gravity compensation and the drive's limit
  double phiA = 0.0;        // φ of (7b): P and I action
  double sigmaAPerS = 0.0;  // σ = k_i (θ_d − θ) of (7a)
  int mode = 1;             // state-machine mode (s for the switching PID), 1 where there is none
  int jumps = 0;            // state-machine jumps taken in this period
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Starts from the first measurement; φ(0) defaults to k_p·e(0) as in (8b).
  virtual void reset(const ControlInput& first, std::optional<double> phi0A) = 0;
  [[nodiscard]] virtual ControlOutput step(const ControlInput& in) = 0;
  [[nodiscard]] virtual std::string name() const = 0;
};

}  // namespace ps
