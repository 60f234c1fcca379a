#include "session_memory.h"

#include <QEventLoop>
#include <QTemporaryDir>
#include <QTimer>
#include <algorithm>
#include <cstdio>

#include "bench_stats.h"
#include "devices/simulated_rig.h"
#include "plots/live_plot.h"
#include "session/session.h"
#include "studio/run_store.h"

namespace ps::bench {

int measureSessionMemory(const PresetCatalog& catalog, double hours) {
  QTemporaryDir dir;  // the live log of 8 h is ≈ 0.3 GB; it goes where the studio's would
  SessionSettings settings;
  settings.scenario =
      makeScenario(catalog.paperSetup(), ControllerKind::kSwitching, 0, kNominalPayloadNm, 0.01);
  settings.limits = {-1.0, 1.0};
  settings.runDurationS = 60.0;
  settings.pacing = Pacing::kAsFastAsPossible;
  settings.liveLogPath = dir.filePath(QStringLiteral("live.csv"));

  LivePlot plot;
  plot.resize(1600, 900);
  plot.show();
  RunStore store;
  Session session;
  bool up = false;
  QObject::connect(&session, &Session::runFinished, &store, [&](const SessionRun& run) {
    store.addSessionRun(run);
    up = !up;
    session.moveTo(up ? 0.01 : 0.0);  // the next minute-long run
  });
  const Scenario scenario = settings.scenario;
  session.start([scenario] { return std::make_unique<SimulatedRig>(scenario); }, settings);
  session.applyTogether([&] {
    session.enable();
    session.moveTo(0.0);
  });

  const long long baselineBytes = residentBytes();
  const double endS = hours * 3600.0;
  double nextReportS = 3600.0;
  long long peakGrowthBytes = 0;  // while the session runs: what the 8 h bound is about
  std::vector<Sample> chunk;
  std::size_t drained = 0;
  QEventLoop loop;
  QTimer drain;
  QObject::connect(&drain, &QTimer::timeout, &plot, [&] {
    chunk.clear();
    drained += session.drainSamples(chunk);
    plot.append(chunk);
    plot.replot();
    const LoopStatus status = session.status();
    peakGrowthBytes = std::max(peakGrowthBytes, residentBytes() - baselineBytes);
    if (status.timeS >= nextReportS) {
      std::printf("  loop time %5.1f h: RSS growth %7.1f MB, runs %d (logs kept %d), dropped %ld\n",
                  status.timeS / 3600.0, static_cast<double>(residentBytes() - baselineBytes) / 1e6,
                  store.size(), store.logsKept(), status.droppedSamples);
      std::fflush(stdout);
      nextReportS += 3600.0;
    }
    if (status.timeS >= endS) loop.quit();
  });
  drain.start(33);
  loop.exec();
  drain.stop();
  const LoopStatus status = session.status();
  const double growthMb = static_cast<double>(peakGrowthBytes) / 1e6;
  session.shutdown();
  const double afterShutdownMb = static_cast<double>(residentBytes() - baselineBytes) / 1e6;
  std::printf(
      "session memory: %.1f h of loop time (%zu samples drained, %ld dropped), %d runs in the "
      "store (%d with logs, %zu samples), plot %.1f MB\n  peak RSS growth while running %.1f MB  "
      "need < 100 MB  %s  (after shutdown %.1f MB)\n",
      status.timeS / 3600.0, drained, status.droppedSamples, store.size(), store.logsKept(),
      store.logSamplesKept(), static_cast<double>(plot.memoryBytes()) / 1e6, growthMb,
      growthMb < 100.0 ? "PASS" : "FAIL", afterShutdownMb);
  return 0;
}

}  // namespace ps::bench
