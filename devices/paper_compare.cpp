#include "devices/paper_compare.h"

namespace ps {

std::vector<Scenario> paperCompareScenarios(const PresetCatalog& catalog, PaperFigure figure,
                                            const PaperCompareOptions& options) {
  PaperSetup setup = catalog.paperSetup(options.plantPreset);
  setup.seed = options.seed;
  setup.durationS = options.durationS;
  if (options.theta0Deg) setup.theta0Deg = setup.farTheta0Deg = *options.theta0Deg;
  return paperScenarios(figure, setup);
}

}  // namespace ps
