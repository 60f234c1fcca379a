#pragma once
// The real rig behind the Rig interface (docs/architecture.md, The real rig): an ELMO drive and an
// E201 encoder on two serial ports. Create, connect and use it on the control loop's thread; only
// its watchdog runs on a thread of its own (rig_watchdog.h, docs/serial-rig.md).
//
// Per period the loop calls read() (one encoder transaction, plus the drive replies that came
// in) and commandCurrent() (TC and one monitoring query, their replies awaited ≤ periodWaitMs).
// Every fault (docs/serial-rig.md lists them and their bounds) commands TC=0 then MO=0, latches
// kFaulted and a text naming the device and its port; clearFault() once the cause is gone.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "devices/e201_encoder.h"
#include "devices/elmo_drive.h"
#include "devices/host_stall_monitor.h"
#include "devices/rig.h"
#include "devices/rig_watchdog.h"
#include "devices/serial_settings.h"

namespace ps {

// What the device panel shows besides the rig state.
struct SerialRigStatus {
  bool driveOpen = false;
  bool encoderOpen = false;
  std::string driveVersion;             // VR's answer
  std::optional<double> driveCurrentA;  // the latest IQ
  double encoderLatencyMs = 0.0;        // last poll: '4' → line end
  double torqueReplyMs = 0.0;           // last period: TC written → its echo (NaN before)
  std::string encoderProblem;           // the last poll's problem; empty when it was good
  std::uint64_t encoderPosition = 0;    // raw count of the last good frame
  bool encoderWarning = false;          // the frame's warning bit (not a fault)
  // Late, not missing (docs/serial-rig.md, "Faults"): replies and frames that came after their
  // period's wait but before the next; used and counted, never a fault.
  std::uint64_t driveLateReplies = 0;
  std::uint64_t encoderLateFrames = 0;
  // The longest runs so far: silent drive periods, encoder polls without a frame, the loop's
  // silence as the watchdog counted it (ms): what the policy's bounds must exceed.
  int driveLongestSilence = 0;
  int encoderLongestGap = 0;
  double loopLongestSilenceMs = 0.0;
};

class SerialRig : public Rig {
 public:
  explicit SerialRig(SerialSettings settings);
  ~SerialRig() override;

  [[nodiscard]] std::string name() const override;  // "serial (drive /dev/…, encoder /dev/…)"
  // Validates the settings, opens both ports, identifies the drive, sets torque mode with the
  // motor off and reads one valid frame. Connected again from scratch when already connected.
  [[nodiscard]] std::string connect() override;
  void disconnect() override;
  [[nodiscard]] std::string enable() override;  // MO=1; TC=0; (refused while faulted)
  void disable() override;                      // TC=0; MO=0;
  // The measured angle and its finite difference; nullopt when this period's frame is missing
  // or invalid (the rig faults after encoder.maxBadPolls missed polls or maxBadFrames bad
  // frames in a row). A missed poll's frame that comes late (before the next poll) is used when
  // this period's poll brings none. thetaTrueDeg is NaN.
  [[nodiscard]] std::optional<RigReading> read() override;
  void commandCurrent(double currentA) override;  // saturated at ±currentLimitA; feeds the watchdog
  [[nodiscard]] RigState state() const override { return m_state; }
  [[nodiscard]] std::string faultText() const override;
  // The device the fault text names and the kind from where it was detected (rig_fault.h).
  [[nodiscard]] std::optional<RigFault> fault() const override;
  // rig: serial, both ports and baud rates, the drive's VR answer, the encoder's layout, every
  // setting that decides a fault (docs/serial-usage.md, "What the records say").
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> logHeader() const override;
  [[nodiscard]] std::string clearFault() override;

  // The drive (open, VR answer, last IQ, TC → echo time) and the encoder (open, last poll's
  // latency, raw count, last problem); the rig's fault goes to the device it names.
  [[nodiscard]] std::vector<RigDeviceStatus> deviceStatus() const override;

  [[nodiscard]] const SerialSettings& settings() const { return m_settings; }
  [[nodiscard]] SerialRigStatus status() const;

 private:
  using Clock = std::chrono::steady_clock;

  void latchFault(std::string device, std::string kind, std::string text);
  void checkDrive();
  void checkWatchdog();
  void resetMeasurement();
  // The frame's measurement (velocity, frozen test); the fault runs are the caller's.
  void acceptFrame(const EncoderPoll& poll);
  void checkFrozen(std::uint64_t position, Clock::time_point at);
  [[nodiscard]] std::string encoderFaultText(const EncoderPoll& poll) const;
  [[nodiscard]] RigReading readingOf(const EncoderPoll& poll) const;

  SerialSettings m_settings;
  ElmoDrive m_drive;
  E201Encoder m_encoder;
  RigWatchdog m_watchdog;
  RigState m_state = RigState::kDisconnected;
  std::string m_faultText;
  std::string m_faultDevice;  // "drive", "encoder", "loop"
  std::string m_faultKind;    // rig_fault.h
  double m_faultHostStallMs = 0.0;
  // While connected: tells a silence that follows a stall of the host's own CPUs (a fault all
  // the same) from one that does not (docs/serial-rig.md, "Host stalls").
  std::unique_ptr<HostStallMonitor> m_hostStalls;

  // Measurement: the last good frame, and the run of bad polls since.
  EncoderPoll m_lastPoll;
  std::optional<double> m_previousDeg;
  std::optional<std::uint64_t> m_previousPosition;
  Clock::time_point m_lastGoodAt;
  Clock::time_point m_previousAt;  // when the last good frame was requested
  int m_badPolls = 0;     // polls without a used frame since the last one (the velocity's span)
  int m_missedPolls = 0;  // of them in a row: no frame in time nor late
  int m_badFrames = 0;    // of them in a row: an invalid frame, or the not-connected answer
  std::uint64_t m_lateFrames = 0;
  int m_longestGap = 0;
  double m_omegaDegS = 0.0;

  // The frozen-encoder test (docs/serial-rig.md).
  double m_runCurrentA = 0.0;          // the pushing run's current; 0: no run
  double m_minSpeedCountsPerS = 0.0;   // lower bound of the speed with the current, this run
  Clock::time_point m_unchangedSince;  // first frame of this run reading the present count
};

}  // namespace ps
