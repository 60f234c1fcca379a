#pragma once
// positioner-cli run --rig serial: one move on the real rig (or the emulator) through the live
// Session, paced in real time. The SerialRig is built on the loop thread; once it is connected
// the motor is enabled and the move to the setpoint starts in the same period (applyTogether);
// when the run ends (its duration, or a fault) the motor is disabled and the session shut down
// (safe stop, ports closed). SIGINT/SIGTERM during the run stop the motor first.
//
// Output as for a simulated run (cli_report.h, theta0_deg = where the shaft started, plus
// "rig": "serial" in JSON). Exit codes: 0 the run completed (settled or not); 1 a rig fault or
// another failure after the rig connected (the fault text on stderr, the CSV written up to it);
// 2 the rig did not connect (a port that does not open, or is not the device).
#include <QString>
#include <QTextStream>

#include "cli/cli_options.h"

namespace ps::cli {

// request.serial is set and request.jobs holds the one run's job; `command` is the command
// line as typed, for the CSV header.
[[nodiscard]] int runSerial(const Request& request, const QString& command, QTextStream& out,
                            QTextStream& err);

}  // namespace ps::cli
