#pragma once
// The scenarios of `positioner-cli compare --scenario figN [--plant P] [--seed S] [--duration D]
// [--theta0 X]`, built in one place so the CLI and the studio's comparison run exactly the same
// scenarios (and so give the same metrics for the same seed).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "devices/formats/presets.h"

namespace ps {

struct PaperCompareOptions {
  std::string plantPreset = "paper-rig";  // must be in the catalog
  std::uint64_t seed = PaperSetup{}.seed;
  double durationS = PaperSetup{}.durationS;
  std::optional<double> theta0Deg;  // replaces the start of every figure (fig11's too)
};

// paperScenarios(figure, catalog.paperSetup(plant)) with the options applied; not validated.
[[nodiscard]] std::vector<Scenario> paperCompareScenarios(const PresetCatalog& catalog,
                                                          PaperFigure figure,
                                                          const PaperCompareOptions& options);

}  // namespace ps
