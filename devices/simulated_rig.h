#pragma once
// The simulated rig behind the Rig interface: the plant, encoder and velocity estimate of a
// scenario (core/model), one control period per commandCurrent(). The axis carries a holding
// brake, as a gravity-loaded industrial axis does: while the motor is off the shaft is held at
// rest (with the motor off and no compensation, 70 kg at 0.6 m would otherwise fall).
#include <memory>

#include "devices/rig.h"
#include "experiment/scenario.h"

namespace ps {

class SimulatedAxis;

class SimulatedRig : public Rig {
 public:
  // Uses the scenario's plant, encoder, initial state and seed; the scenario must validate.
  explicit SimulatedRig(const Scenario& scenario, double periodS = kSampleTimeS);
  ~SimulatedRig() override;

  [[nodiscard]] std::string name() const override;
  [[nodiscard]] std::string connect() override;
  void disconnect() override;
  [[nodiscard]] std::string enable() override;
  void disable() override;
  [[nodiscard]] std::optional<RigReading> read() override;
  void commandCurrent(double currentA) override;
  [[nodiscard]] RigState state() const override;
  [[nodiscard]] std::string faultText() const override;
  [[nodiscard]] std::string clearFault() override;

 private:
  Scenario m_scenario;
  double m_periodS;
  std::unique_ptr<SimulatedAxis> m_axis;
  RigState m_state = RigState::kDisconnected;
  double m_lastCurrentA = 0.0;
};

}  // namespace ps
