// IdentifyDialog's "Run on" choice and its view of the rig the live session drives.
#include <QComboBox>
#include <QLabel>

#include "studio/identify_dialog.h"
#include "studio/identify_live_job.h"
#include "studio/identify_setup_form.h"

namespace ps {

void IdentifyDialog::setRunOn(RunOn where) {
  m_runOn->setCurrentIndex(m_runOn->findData(int(where)));
}

IdentifyDialog::RunOn IdentifyDialog::runOn() const {
  return m_runOn->currentData().toInt() == int(RunOn::kSession) ? RunOn::kSession
                                                                : RunOn::kSimulatedRig;
}

std::optional<IdentificationSetup> IdentifyDialog::sessionSetup(QString* why) const {
  const Session* session = m_live->session();
  if (!session) {
    if (why) *why = tr("there is no live session to run on");
    return std::nullopt;
  }
  const Scenario& scenario = session->settings().scenario;
  const auto plan = m_form->plan(scenario.plant.velocityLimitDegS, why);
  if (!plan) return std::nullopt;
  IdentificationSetup s;
  s.serial = sessionSerialSettings(session->status());
  s.plantPreset = scenario.plantPreset;
  s.payloadNm = scenario.payloadNm;
  s.seed = scenario.seed;
  s.plant = scenario.plant;
  s.encoder = scenario.encoder;
  s.plan = *plan;
  s.command = QStringLiteral("positioner-studio: Experiment > Identify friction (live session)");
  return s;
}

std::optional<SerialSettings> IdentifyDialog::sessionSerialSettings(
    const LoopStatus& status) const {
  if (status.devices.empty()) return std::nullopt;  // the simulation has no devices
  if (m_serialOfSession)
    if (auto serial = m_serialOfSession()) return serial;
  SerialSettings serial;  // no provider: the ports the devices report, default line settings
  for (const RigDeviceStatus& d : status.devices)
    (d.device == "drive" ? serial.drive.path : serial.encoder.path) = d.port;
  return serial;
}

void IdentifyDialog::showSessionRig() {
  const Session* session = m_live->session();
  if (!session) {
    m_rig->setStyleSheet(QStringLiteral("color: #b71c1c;"));
    m_rig->setText(tr("There is no live session here: choose the simulated rig."));
    return;
  }
  const LoopStatus status = session->status();
  const bool on = status.rigState == RigState::kEnabled && !status.emergencyStopLatched;
  const QString rig =
      status.devices.empty()
          ? tr("the simulated rig (preset %1, as last applied)")
                .arg(QString::fromStdString(session->settings().scenario.plantPreset))
          : tr("the serial rig (Devices dock)");
  m_rig->setStyleSheet(on ? QString() : QStringLiteral("color: #b71c1c;"));
  m_rig->setText(tr("The session's rig: %1, motor %2. The loop runs the sweep at the session's "
                    "pacing with gravity compensation off, from where the shaft is, inside the "
                    "soft limits; moves and jogs are refused meanwhile.%3")
                     .arg(rig, on ? tr("on") : tr("off"),
                          on ? QString()
                             : tr(" Enable the motor in the Motion panel first: the wizard "
                                  "does not enable it.")));
  m_form->setVelocityLimit(session->settings().scenario.plant.velocityLimitDegS);
}

}  // namespace ps
