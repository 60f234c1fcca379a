#pragma once
#include <QString>

#include "devices/formats/presets.h"

namespace ps {
// The identification's measured accuracy on the simulated rig, as markdown tables: known
// parameter sets without drift (2·scale seeds for (22), scale for the others), the paper-rig
// preset (3·scale seeds; its list three times, 2·scale) with the intervals' coverage, and the
// preset against the size of its friction drift. `rig` is the paper-rig preset.
[[nodiscard]] QString identificationAccuracy(const PlantPreset& rig, int seedsScale);
}  // namespace ps
