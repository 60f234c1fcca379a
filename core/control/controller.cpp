#include "control/controller.h"

#include <cmath>
#include <sstream>

namespace ps {

std::string PidGains::validateAssumption1() const {
  if (!std::isfinite(kp) || !std::isfinite(ki) || !std::isfinite(kd))
    return "gains must be finite numbers";
  std::ostringstream why;
  if (kp <= 0)
    why << "k_p must be > 0 (Assumption 1)";
  else if (ki <= 0)
    why << "k_i must be > 0 (Assumption 1)";
  else if (kp * kd <= ki)
    why << "Assumption 1 needs k_p*k_d > k_i, but k_p*k_d = " << kp * kd << " <= k_i = " << ki;
  return why.str();
}

}  // namespace ps
