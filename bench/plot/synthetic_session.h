#pragma once
// Samples like a live session's at 100 Hz, made hard to draw: θ flickers by ±2 counts around a
// slow drift and a setpoint that steps every 10 min, φ, u, ω and σ move all the time, so no
// run of equal values lets the plot skip points.
#include <cstdint>
#include <vector>

#include "experiment/sample.h"

namespace ps::bench {

class SyntheticSession {
 public:
  [[nodiscard]] Sample next();
  void nextInto(std::vector<Sample>& out, std::size_t count);  // replaces out
  [[nodiscard]] std::size_t produced() const { return m_index; }

 private:
  [[nodiscard]] double uniform();  // [0, 1)
  std::size_t m_index = 0;
  std::uint64_t m_state = 0x9E3779B97F4A7C15ull;
};

}  // namespace ps::bench
