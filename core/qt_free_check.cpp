// Links against positioner_core alone: no Qt include path, no Qt library. If a core header or
// source reached for Qt, this target would stop building (docs/architecture.md, "Layers"). Run,
// it closes the loop over the simulated plant once and checks the run produced its samples.
#include <cstdio>

#include "experiment/paper_scenarios.h"
#include "experiment/runner.h"
#include "version/version.h"

int main(int argc, char** argv) {
  if (ps::isVersionRequest(argc, argv)) return ps::printVersion("positioner_core_qt_free");
  ps::PaperSetup setup;
  setup.durationS = 1.0;
  const ps::Scenario scenario =
      ps::makeScenario(setup, ps::ControllerKind::kSwitching, 0, 411.85, setup.theta0Deg);
  const ps::RunResult result = ps::runScenario(scenario);
  const bool ran = result.log.size() == 100;
  std::printf("core without Qt: %zu samples of a 1 s run\n", result.log.size());
  return ran ? 0 : 1;
}
