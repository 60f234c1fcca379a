#pragma once
// Emergency-stop latency, end to end: from Session::emergencyStop() on the GUI thread to the
// rig's disable() on the loop thread, while the GUI thread drains and replots a LivePlot that
// holds an hour of samples, and then stalls on purpose (a GUI hog) right after the request.
#include "devices/formats/presets.h"

namespace ps::bench {

// Prints the report; returns the process exit code.
int measureEmergencyStopLatency(const PresetCatalog& catalog, int trials);

}  // namespace ps::bench
