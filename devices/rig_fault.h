#pragma once
// A rig's fault as a record (docs/serial-usage.md, "What the records say"): which device, a
// short stable keyword for what went wrong, and the operator's text. The keyword is set where
// the fault is detected; for the drive's link faults (ElmoDrive::FaultKind only tells a link
// fault from a refusal) SerialRig reads which one from the words of the drive's detection sites:
//   drive:   no_reply (maxSilentPeriods periods with a command unanswered), partial (a reply
//            without its ';' for that long), bad_frame (garbage, an echo that does not match, a
//            reply that does not decode), port (the port failed, closed or refused a write),
//            refused (a '?' reply, a status register with a problem, the motor refused to come on),
//            latched (the drive latched a fault: MF's text), timeout (its program WDOG switched the
//            motor off: no heartbeat within driveTimeoutMs)
//   encoder: no_reply, partial (bytes without a line end), bad_frame (length, hex, CRC, the
//            error bit), not_connected (the E201 answered "Encoder BiSS timeout error": its
//            encoder head does not answer), port, frozen (the frozen-encoder test)
//   loop:    watchdog (the control loop did not command the drive within watchdogPeriods)
//   host:    estop (the emergency stop: the operator, or SIGINT/SIGTERM of the CLI)
//   rig:     fault (a rig without structured faults)
#include <string>

namespace ps {

struct RigFault {
  std::string device;
  std::string kind;
  std::string message;
  // For a silence (no_reply, partial, watchdog, timeout): the longest stall of the host's own
  // CPUs in the 150 ms before it (host_stall_monitor.h); NaN when the monitor could not run at
  // SCHED_FIFO 99 (no privilege), 0 when none or for other kinds.
  double hostStallMs = 0.0;
};

}  // namespace ps
