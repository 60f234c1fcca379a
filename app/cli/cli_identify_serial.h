#pragma once
// positioner-cli identify --rig serial --drive-port P --encoder-port P [--drive-baud N]
//     [--encoder-baud N] [--watchdog-periods N] [--velocities LIST] [--settle S] [--window S] …
// The velocity sweep on the real rig (or the emulator) through the live Session, paced in real
// time: the SerialRig is built on the loop thread; once it is connected the motor is enabled
// and the sweep started in the same period (applyTogether); when it ends the motor is disabled
// and the session shut down (safe stop, ports closed). The session's soft limits are
// ±(maxExcursion + 10°), at most ±90°: the sweep is refused when its path from where the shaft
// stands would leave them, and ends when the shaft does. SIGINT/SIGTERM stop the motor first
// (the e-stop), keeping the points finished so far. Progress goes to stderr when it is a
// terminal. runIdentify analyses the points as for the simulated rig.
#include <QString>
#include <QTextStream>
#include <vector>

#include "cli/cli_identify.h"

namespace ps::cli {

struct SerialSweep {
  std::vector<SweepPoint> points;  // every point when completed, the finished ones otherwise
  QString endReason;               // "completed", or why it ended early ("fault: …", …)
  QString connectError;            // the rig did not connect: nothing ran
};

// request.serial is set.
[[nodiscard]] SerialSweep runSerialSweep(const IdentifyRequest& request, QTextStream& err);

}  // namespace ps::cli
