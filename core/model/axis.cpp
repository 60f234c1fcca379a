#include "model/axis.h"

#include "model/saturation.h"

namespace ps {

std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  // splitmix64 of (seed, stream): decorrelates neighbouring seeds.
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + stream * 0xBF58476D1CE4E5B9ULL + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

SimulatedAxis::SimulatedAxis(const PlantParams& plant, const EncoderParams& encoder,
                             const PlantState& initial, std::uint64_t seed)
    : m_plant(plant, initial, deriveSeed(seed, 1)), m_encoder(encoder, deriveSeed(seed, 2)) {
  // The finite difference starts primed on the true angle so the first velocity is not a jump.
  m_velocity.reset(Encoder::quantizeDeg(initial.thetaDeg - initial.omegaDegS * kSampleTimeS));
}

AxisMeasurement SimulatedAxis::measure() {
  const double theta = m_encoder.measureDeg(m_plant.state().thetaDeg);
  return {theta, m_velocity.update(theta)};
}

void SimulatedAxis::applyCurrent(double currentA, double periodS) {
  m_plant.advance(saturate(currentA, kCurrentLimitA), periodS);
}

}  // namespace ps
