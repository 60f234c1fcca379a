// positioner-bench: speed and memory of the batch runner against the requirements in
// docs/performance.md. Timings use std::chrono::steady_clock; each figure is the median, min and
// max over --repeat runs.
#include <QCommandLineParser>
#include <QCoreApplication>
#include <cstdio>

#include "devices/formats/presets.h"
#include "report.h"
#include "version/version.h"

int main(int argc, char** argv) {
  if (ps::isVersionRequest(argc, argv)) return ps::printVersion("positioner-bench");
  QCoreApplication app(argc, argv);
  QCoreApplication::setApplicationName("positioner-bench");
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Measures the batch runner: one 150 s paper-rig run per controller, the seven fig8+fig9 "
      "runs on 1 and 2 threads, and the log's memory per sample.");
  const QCommandLineOption helpOption = parser.addHelpOption();
  const QCommandLineOption jsonOption("json", "Print one JSON object instead of the report.");
  const QCommandLineOption repeatOption("repeat", "Timed repeats per figure (default 10).", "N",
                                        "10");
  const QCommandLineOption quickOption(
      "quick", "Smoke mode: 1 repeat (unless --repeat), memory runs 10x shorter.");
  parser.addOptions({jsonOption, repeatOption, quickOption});
  if (!parser.parse(QCoreApplication::arguments())) {
    std::fprintf(stderr, "positioner-bench: %s\n", qPrintable(parser.errorText()));
    return 2;
  }
  if (parser.isSet(helpOption)) parser.showHelp(0);
  if (!parser.positionalArguments().isEmpty()) {
    std::fprintf(stderr, "positioner-bench: unexpected argument '%s'\n",
                 qPrintable(parser.positionalArguments().constFirst()));
    return 2;
  }
  ps::bench::BenchReport report;
  report.quick = parser.isSet(quickOption);
  report.repeat = report.quick ? 1 : 10;
  if (parser.isSet(repeatOption)) {
    bool ok = false;
    report.repeat = parser.value(repeatOption).toInt(&ok);
    if (!ok || report.repeat < 1 || report.repeat > 10000) {
      std::fprintf(stderr, "positioner-bench: --repeat must be an integer in 1..10000, got '%s'\n",
                   qPrintable(parser.value(repeatOption)));
      return 2;
    }
  }

  const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
  if (!presets.error.isEmpty()) {
    std::fprintf(stderr, "positioner-bench: %s\n", qPrintable(presets.error));
    return 1;
  }
  report.setup = presets.catalog.paperSetup("paper-rig");
  report.forced = ps::bench::forceEffectsOn(report.setup);

  // One untimed warm-up run: faults in the code, the allocator and the lazily loaded pieces, so
  // neither the first timing nor the first RSS delta carries them.
  (void)ps::runScenario(ps::bench::benchScenario(report.setup, ps::ControllerKind::kSwitching, 0));

  // Memory first, on the main thread of a fresh process, then the timings.
  report.memory = ps::bench::measureMemory(report.setup, report.quick, report.repeat);
  report.controllers = ps::bench::measureControllers(report.setup, report.repeat);
  report.figures = ps::bench::measureFigures(report.setup, report.repeat);

  if (parser.isSet(jsonOption))
    ps::bench::printJson(report);
  else
    ps::bench::printText(report);
  return 0;
}
