#include "devices/simulated_rig.h"

#include <cmath>

#include "experiment/runner.h"
#include "model/axis.h"
#include "model/saturation.h"

namespace ps {

SimulatedRig::SimulatedRig(const Scenario& scenario, double periodS)
    : m_scenario(scenario), m_periodS(periodS) {}

SimulatedRig::~SimulatedRig() = default;

std::string SimulatedRig::name() const { return "simulated (" + m_scenario.plantPreset + ")"; }

std::string SimulatedRig::connect() {
  if (std::string why = m_scenario.validate(); !why.empty()) return "simulated rig: " + why;
  if (!(m_periodS > 0.0)) return "simulated rig: the period must be > 0 s";
  // The same plant, encoder and seed streams as the batch runner's ClosedLoop.
  m_axis = std::make_unique<SimulatedAxis>(m_scenario.plant, m_scenario.encoder,
                                           initialPlantState(m_scenario), m_scenario.seed);
  m_state = RigState::kDisabled;
  m_lastCurrentA = 0.0;
  return {};
}

void SimulatedRig::disconnect() {
  m_axis.reset();
  m_state = RigState::kDisconnected;
  m_lastCurrentA = 0.0;
}

std::string SimulatedRig::enable() {
  if (m_state == RigState::kDisconnected) return "the simulated rig is not connected";
  if (m_state == RigState::kFaulted) return "the simulated rig is faulted";
  m_state = RigState::kEnabled;
  return {};
}

void SimulatedRig::disable() {
  if (m_state == RigState::kEnabled) m_state = RigState::kDisabled;
  m_lastCurrentA = 0.0;
}

std::optional<RigReading> SimulatedRig::read() {
  if (!m_axis) return std::nullopt;
  const double thetaTrue = m_axis->plant().state().thetaDeg;
  const AxisMeasurement meas = m_axis->measure();
  return RigReading{meas.thetaMeasDeg, meas.omegaMeasDegS, thetaTrue, m_lastCurrentA};
}

void SimulatedRig::commandCurrent(double currentA) {
  if (!m_axis) return;
  if (m_state == RigState::kEnabled) {
    // A non-finite command carries no current, as a drive would refuse it.
    m_lastCurrentA = std::isfinite(currentA) ? saturate(currentA, kCurrentLimitA) : 0.0;
    m_axis->applyCurrent(m_lastCurrentA, m_periodS);
  } else {
    m_lastCurrentA = 0.0;
    m_axis->holdAtRest();  // motor off: the brake carries the load for this period
  }
}

RigState SimulatedRig::state() const { return m_state; }

std::string SimulatedRig::faultText() const { return {}; }

std::string SimulatedRig::clearFault() {
  if (m_state == RigState::kFaulted) m_state = RigState::kDisabled;
  return {};
}

}  // namespace ps
