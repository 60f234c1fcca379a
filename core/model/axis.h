#pragma once
// The simulated axis as a controller sees it: a plant, the encoder on its output shaft and the
// finite-difference velocity, stepped one sampling period at a time.
#include <cstdint>

#include "model/encoder.h"
#include "model/plant.h"

namespace ps {

struct AxisMeasurement {
  double thetaMeasDeg = 0.0;
  double omegaMeasDegS = 0.0;
};

class SimulatedAxis {
 public:
  SimulatedAxis(const PlantParams& plant, const EncoderParams& encoder, const PlantState& initial,
                std::uint64_t seed);

  // The measurement at the current instant (one encoder read per period).
  [[nodiscard]] AxisMeasurement measure();
  // Applies the drive current (A, the drive saturates it at i_max) for one period.
  void applyCurrent(double currentA, double periodS = kSampleTimeS);
  // The holding brake for one period: the shaft at rest (Plant::holdAtRest).
  void holdAtRest() { m_plant.holdAtRest(); }

  [[nodiscard]] const Plant& plant() const { return m_plant; }

 private:
  Plant m_plant;
  Encoder m_encoder;
  VelocityEstimator m_velocity;
};

// Independent streams for the plant and the encoder from one user-facing seed.
[[nodiscard]] std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace ps
