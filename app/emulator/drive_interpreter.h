#pragma once
// The emulated ELMO drive's state and the meaning of each SimplIQ command it understands
// (docs/architecture.md, "The real rig"; the error codes and register bits are the ones
// devices/codecs/elmo_codec decodes). It sees one command body at a time ("TC=0.5", no ';');
// framing, echo and the wire faults are DriveResponder's.
#include <cstdint>
#include <string>
#include <string_view>

#include "emulator/emulated_shaft.h"
#include "emulator/fault_set.h"

namespace ps::emu {

struct DriveAnswer {
  bool ok = true;
  std::string value;  // the reply before ';' (empty for an assignment)
};

class DriveInterpreter {
 public:
  static constexpr int kBadCommand = 2;
  static constexpr int kBadIndex = 3;
  static constexpr int kNoMeaning = 5;
  static constexpr int kCannotStart = 7;
  static constexpr int kOutOfRange = 21;
  static constexpr int kMotorMustBeOn = 58;
  static constexpr std::uint32_t kSrProblem = 1U << 0;
  static constexpr std::uint32_t kSrMotorOn = 1U << 4;
  static constexpr std::uint32_t kSrFaultLatched = 1U << 6;
  static constexpr std::uint32_t kMfPeakCurrent = 0x8;  // MF: peak current exceeded
  static constexpr std::string_view kVersion = "positioner-emulator SimplIQ subset 1.0";

  DriveInterpreter(EmulatedShaft& shaft, const FaultSet& faults, bool echo);

  // Executes one command at tS; a failed command sets the error code EC reports.
  [[nodiscard]] DriveAnswer execute(std::string_view body, double tS);
  // Refuses a command without executing it (overflow, drive-query-error).
  [[nodiscard]] DriveAnswer refuse(int errorCode);
  // drive-latched-fault: the drive trips, the motor goes off and MF latches until an MO=1 once
  // the cause is gone (the fault no longer in the FaultSet).
  void latchFault(double tS);

  [[nodiscard]] bool echoEnabled() const { return m_echo; }
  [[nodiscard]] bool motorOn() const { return m_motorOn; }
  [[nodiscard]] double currentA() const { return m_motorOn ? m_torqueA : 0.0; }
  [[nodiscard]] std::uint32_t statusRegister() const;
  [[nodiscard]] std::uint32_t motorFault() const { return m_motorFault; }
  [[nodiscard]] std::int64_t torqueCommandCount() const { return m_torqueCount; }

 private:
  [[nodiscard]] DriveAnswer assign(std::string_view mnemonic, double value, double tS);
  [[nodiscard]] DriveAnswer query(std::string_view mnemonic);
  [[nodiscard]] DriveAnswer setMotor(bool on, double tS);

  EmulatedShaft& m_shaft;
  const FaultSet& m_faults;
  bool m_echo;
  bool m_motorOn = false;
  double m_torqueA = 0.0;  // the last accepted TC
  int m_errorCode = 0;
  std::uint32_t m_motorFault = 0;
  std::int64_t m_torqueCount = 0;
};

}  // namespace ps::emu
