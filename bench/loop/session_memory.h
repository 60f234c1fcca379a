#pragma once
// The 8 h memory figure of issue 3, end to end: a session on the simulated rig, unpaced, moving
// every minute of loop time, its samples drained into a LivePlot and its runs into a RunStore as
// the studio does, for `hours` of loop time; resident memory is sampled every loop hour.
#include "devices/formats/presets.h"

namespace ps::bench {

// Prints the report; returns the process exit code.
int measureSessionMemory(const PresetCatalog& catalog, double hours);

}  // namespace ps::bench
