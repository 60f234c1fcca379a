// positioner-study-bench: the wall time of a 1000-run study (switching and pid at 411.85 Nm, 50
// starts from -0.05 to 0.05 deg, seeds 1..10, 150 s runs on paper-rig), over --repeat repeats on
// --threads threads (docs/performance.md, "Studies").
#include <QCoreApplication>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "devices/formats/presets.h"
#include "experiment/study.h"

namespace {

int optionValue(const QStringList& args, const char* name, int fallback) {
  const qsizetype at = args.indexOf(QLatin1String(name));
  if (at < 0) return fallback;
  bool ok = false;
  const int value = at + 1 < args.size() ? args[at + 1].toInt(&ok) : 0;
  if (!ok || value < 1) {
    std::fprintf(stderr, "positioner-study-bench: %s needs a positive integer\n", name);
    std::exit(2);
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  const QStringList args = QCoreApplication::arguments();
  const int repeat = optionValue(args, "--repeat", 3);
  const auto threads = static_cast<unsigned>(
      optionValue(args, "--threads", static_cast<int>(std::thread::hardware_concurrency())));
  const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
  if (!presets.error.isEmpty()) {
    std::fprintf(stderr, "positioner-study-bench: %s\n", qPrintable(presets.error));
    return 1;
  }
  const ps::PaperSetup setup = presets.catalog.paperSetup("paper-rig");
  ps::StudyPlan plan;
  for (ps::ControllerKind kind : {ps::ControllerKind::kSwitching, ps::ControllerKind::kPid})
    plan.controllers.push_back(
        ps::makeScenario(setup, kind, 0, ps::kNominalPayloadNm, 0.0).controller);
  plan.startRange = ps::StartRange{-0.05, 0.05, 50};
  plan.firstSeed = 1;
  plan.lastSeed = 10;
  plan.durationS = 150.0;
  ps::StudyOptions options;
  options.threads = threads;
  std::vector<double> seconds;
  for (int k = 0; k < repeat; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const ps::StudyResult result = ps::runStudy(plan, setup, options);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::printf("repeat %d: %d runs in %.2f s (switching settled %d/%d, pid %d/%d)\n", k + 1,
                result.runsDone, seconds.back(), result.cells[0].outcome.settled,
                result.cells[0].outcome.runs, result.cells[1].outcome.settled,
                result.cells[1].outcome.runs);
  }
  const auto [low, high] = std::minmax_element(seconds.begin(), seconds.end());
  std::printf("1000 runs of 150 s on %u threads: %.2f-%.2f s wall over %d repeats\n", threads, *low,
              *high, repeat);
  return 0;
}
