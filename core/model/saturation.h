#pragma once
// The drive's current limit as the plant and the controllers both see it.
#include <algorithm>

namespace ps {

// Saturates a current at ±limit.
[[nodiscard]] inline double saturate(double currentA, double limitA) {
  return std::clamp(currentA, -limitA, limitA);
}

}  // namespace ps
