#include "emulator/emulated_shaft.h"

#include <algorithm>
#include <cmath>

#include "experiment/runner.h"
#include "model/axis.h"
#include "model/saturation.h"

namespace ps::emu {

EmulatedShaft::EmulatedShaft(const Scenario& scenario)
    : m_plant(scenario.plant, initialPlantState(scenario), deriveSeed(scenario.seed, 1)),
      m_encoder(scenario.encoder, deriveSeed(scenario.seed, 2)),
      m_maxChunkS(kMaxSubstepS * scenario.plant.substepsPerSample) {
  m_plant.holdAtRest();  // powered up with the motor off: the brake holds
}

void EmulatedShaft::advanceTo(double tS) {
  if (!(tS > m_tS)) return;
  if (m_motorOn) {
    double remainingS = tS - m_tS;
    while (remainingS > 0.0) {
      const double chunkS = std::min(remainingS, m_maxChunkS);
      m_plant.advance(m_currentA, chunkS);
      remainingS -= chunkS;
    }
  }
  m_tS = tS;
}

void EmulatedShaft::drive(double tS, bool motorOn, double currentA) {
  advanceTo(tS);
  m_motorOn = motorOn;
  m_currentA = motorOn && std::isfinite(currentA) ? saturate(currentA, kCurrentLimitA) : 0.0;
  if (!motorOn) m_plant.holdAtRest();
}

double EmulatedShaft::measureDeg(double tS) {
  advanceTo(tS);
  return m_encoder.measureDeg(m_plant.state().thetaDeg);
}

}  // namespace ps::emu
