// positioner-loop-bench: the control loop's period jitter at 100 Hz (Pacing::kRealTime) on the
// simulated paper rig while a live run is under way and the GUI thread drains the samples into a
// ps::LivePlot and replots, measured side by side with a bare sleep_until loop on another thread
// in the same run; also the GUI event loop's latency (10 ms timer lateness, posted-event delay).
#include <QApplication>
#include <QCommandLineParser>
#include <QEventLoop>
#include <QTemporaryDir>
#include <QTimer>
#include <chrono>
#include <cstdio>

#include "bare_loop.h"
#include "bench_stats.h"
#include "devices/formats/presets.h"
#include "devices/simulated_rig.h"
#include "estop_latency.h"
#include "event_spin.h"
#include "gui_latency_probe.h"
#include "plots/live_plot.h"
#include "session/session.h"
#include "session_memory.h"
#include "study_responsiveness.h"
#include "version/version.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  int periods = 3000;
  int drainHz = 50;
  double moveEveryS = 4.0;
  double memoryHours = 0.0;  // > 0: the end-to-end session memory bench instead
  int estopTrials = 0;       // > 0: the emergency-stop latency bench instead
  double busyWaitMs = ps::kDefaultBusyWaitMs;
  QString studyPlan;  // set: the studio's responsiveness while this study plan runs instead
};

Options parse(const QApplication& app) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("Control-loop jitter and GUI latency bench."));
  parser.addHelpOption();
  parser.addOption({QStringLiteral("periods"), QStringLiteral("Control periods measured."),
                    QStringLiteral("n"), QStringLiteral("3000")});
  parser.addOption({QStringLiteral("drain-hz"), QStringLiteral("GUI drain/replot rate (30-60)."),
                    QStringLiteral("hz"), QStringLiteral("50")});
  parser.addOption({QStringLiteral("memory-hours"),
                    QStringLiteral("Instead: session memory over H hours of unpaced loop time."),
                    QStringLiteral("H"), QStringLiteral("0")});
  parser.addOption({QStringLiteral("estop-trials"),
                    QStringLiteral("Instead: emergency-stop latency over N presses."),
                    QStringLiteral("N"), QStringLiteral("0")});
  parser.addOption({QStringLiteral("busy-wait-ms"),
                    QStringLiteral("The loop's busy-wait before each deadline (the studio's "
                                   "default; 0: sleep to the deadline)."),
                    QStringLiteral("ms"), QString::number(ps::kDefaultBusyWaitMs)});
  parser.addOption({QStringLiteral("study-plan"),
                    QStringLiteral("Instead: GUI latency of the studio while this study plan "
                                   "runs in its Studies tab."),
                    QStringLiteral("file")});
  parser.process(app);
  Options o;
  o.studyPlan = parser.value(QStringLiteral("study-plan"));
  o.busyWaitMs =
      std::clamp(parser.value(QStringLiteral("busy-wait-ms")).toDouble(), 0.0, ps::kMaxBusyWaitMs);
  o.periods = std::max(100, parser.value(QStringLiteral("periods")).toInt());
  o.drainHz = std::clamp(parser.value(QStringLiteral("drain-hz")).toInt(), 30, 60);
  o.memoryHours = std::clamp(parser.value(QStringLiteral("memory-hours")).toDouble(), 0.0, 24.0);
  o.estopTrials = std::clamp(parser.value(QStringLiteral("estop-trials")).toInt(), 0, 10000);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (ps::isVersionRequest(argc, argv)) return ps::printVersion("positioner-loop-bench");
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  const Options options = parse(app);

  const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
  if (!presets.error.isEmpty()) {
    std::fprintf(stderr, "positioner-loop-bench: %s\n", qPrintable(presets.error));
    return 1;
  }
  if (!options.studyPlan.isEmpty()) return ps::bench::measureStudyResponsiveness(options.studyPlan);
  if (options.memoryHours > 0.0)
    return ps::bench::measureSessionMemory(presets.catalog, options.memoryHours);
  if (options.estopTrials > 0)
    return ps::bench::measureEmergencyStopLatency(presets.catalog, options.estopTrials);
  QTemporaryDir dir;
  ps::SessionSettings settings;
  settings.scenario = ps::makeScenario(presets.catalog.paperSetup(), ps::ControllerKind::kSwitching,
                                       0, ps::kNominalPayloadNm, 0.01);
  settings.limits = {-1.0, 1.0};
  settings.runDurationS = 20.0;
  settings.pacing = ps::Pacing::kRealTime;
  settings.busyWaitMs = options.busyWaitMs;
  settings.liveLogPath = dir.filePath(QStringLiteral("live.csv"));

  ps::LivePlot plot;
  plot.resize(1600, 900);
  plot.show();
  ps::Session session;
  const ps::Scenario scenario = settings.scenario;
  session.start([scenario] { return std::make_unique<ps::SimulatedRig>(scenario); }, settings);
  for (int i = 0; i < 200 && session.status().rigState != ps::RigState::kDisabled; ++i)
    ps::bench::spinEvents(10);
  if (session.status().rigState != ps::RigState::kDisabled) {
    std::fprintf(stderr, "positioner-loop-bench: the simulated rig did not start\n");
    return 1;
  }
  session.applyTogether([&] {
    session.enable();
    session.moveTo(0.0);
  });

  // Moves keep runs starting, finishing and crossing to the GUI during the measurement.
  QTimer mover;
  bool up = false;
  QObject::connect(&mover, &QTimer::timeout, &app, [&] {
    up = !up;
    session.moveTo(up ? 0.01 : 0.0);
  });
  mover.start(static_cast<int>(options.moveEveryS * 1000));

  bool measuring = false;
  std::vector<double> loopLateMs, replotMs;
  std::vector<ps::Sample> chunk;
  std::size_t drained = 0;
  QEventLoop measurement;
  QTimer drain;
  drain.setTimerType(Qt::PreciseTimer);
  QObject::connect(&drain, &QTimer::timeout, &app, [&] {
    chunk.clear();
    drained += session.drainSamples(chunk);
    plot.append(chunk);
    const auto start = Clock::now();
    plot.replot();
    if (!measuring) return;
    replotMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    (void)session.drainPeriodLatenessMs(loopLateMs);
    if (loopLateMs.size() >= static_cast<std::size_t>(options.periods)) measurement.quit();
  });
  drain.start(1000 / options.drainHz);

  ps::bench::spinEvents(1000);  // warm-up: the first run under way, the plot filling
  std::vector<double> discard;
  (void)session.drainPeriodLatenessMs(discard);
  ps::bench::GuiLatencyProbe probe(&app);
  probe.start();
  ps::bench::BareLoop bare(options.periods, std::chrono::milliseconds(10));
  measuring = true;
  measurement.exec();
  probe.stop();
  drain.stop();
  mover.stop();
  const std::vector<double> bareLateMs = bare.finish();
  loopLateMs.resize(static_cast<std::size_t>(options.periods));
  const ps::LoopStatus status = session.status();
  session.shutdown();

  std::printf(
      "positioner-loop-bench: %d control periods at 100 Hz (kRealTime), paper rig, a move\n"
      "every %.0f s, LivePlot %dx%d drained and replotted at %d Hz, QT_QPA_PLATFORM=%s\n",
      options.periods, options.moveEveryS, plot.width(), plot.height(), options.drainHz,
      qgetenv("QT_QPA_PLATFORM").constData());
  std::printf("  machine: %s, %s\n", ps::bench::cpuModel().c_str(),
              ps::bench::compilerName().c_str());
  std::printf("Period jitter |wake - deadline|, the loop busy-waiting the last %.1f ms:\n",
              options.busyWaitMs);
  ps::bench::printLatencyMs("control loop (session worker thread)", loopLateMs);
  ps::bench::printLatencyMs("bare sleep_until loop (same run)", bareLateMs);
  std::printf(
      "  loop status: last-1000 p99 %.3f max %.3f ms, rate %.1f Hz, overruns %ld, "
      "dropped samples %ld\n",
      status.jitterP99Ms, status.jitterMaxMs, status.loopRateHz, status.overruns,
      status.droppedSamples);
  std::printf("GUI thread:\n");
  ps::bench::printLatencyMs("10 ms QTimer lateness", probe.timerLatenessMs());
  ps::bench::printLatencyMs("posted (queued) event delay", probe.postedDelayMs());
  ps::bench::printLatencyMs("LivePlot::replot()", replotMs);
  std::printf("  samples drained %zu, resident memory %.1f MB\n", drained,
              static_cast<double>(ps::bench::residentBytes()) / 1e6);
  return 0;
}
