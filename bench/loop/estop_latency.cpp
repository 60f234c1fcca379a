#include "estop_latency.h"

#include <QEventLoop>
#include <QTimer>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "bench_stats.h"
#include "devices/simulated_rig.h"
#include "event_spin.h"
#include "plots/live_plot.h"
#include "session/session.h"

namespace ps::bench {

namespace {

using Clock = std::chrono::steady_clock;

// Forwards to the simulated rig and stamps every disable(): the moment the motor goes off.
class StampingRig : public Rig {
 public:
  StampingRig(const Scenario& scenario, std::atomic<Clock::rep>* disabledAt)
      : m_rig(scenario), m_disabledAt(disabledAt) {}
  [[nodiscard]] std::string name() const override { return m_rig.name(); }
  [[nodiscard]] std::string connect() override { return m_rig.connect(); }
  void disconnect() override { m_rig.disconnect(); }
  [[nodiscard]] std::string enable() override { return m_rig.enable(); }
  void disable() override {
    m_rig.disable();
    m_disabledAt->store(Clock::now().time_since_epoch().count(), std::memory_order_release);
  }
  [[nodiscard]] std::optional<RigReading> read() override { return m_rig.read(); }
  void commandCurrent(double currentA) override { m_rig.commandCurrent(currentA); }
  [[nodiscard]] RigState state() const override { return m_rig.state(); }
  [[nodiscard]] std::string faultText() const override { return m_rig.faultText(); }
  [[nodiscard]] std::string clearFault() override { return m_rig.clearFault(); }

 private:
  SimulatedRig m_rig;
  std::atomic<Clock::rep>* m_disabledAt;
};

// The hour before the session starts (t < 0) as a slow sine, so every replot walks the
// decimation levels of a long session.
void fillHour(LivePlot& plot) {
  std::vector<Sample> hour;
  hour.reserve(360000);
  for (int i = 0; i < 360000; ++i) {
    const double t = (i - 360000) * 0.01;
    const double theta = 0.01 * std::sin(t / 30.0);
    hour.push_back({t, theta, theta, 0.0, 0.0, 0.3 * std::cos(t / 30.0), 0.0, 0.0, 1});
  }
  plot.append(hour);
  plot.replot();
}

}  // namespace

int measureEmergencyStopLatency(const PresetCatalog& catalog, int trials) {
  SessionSettings settings;
  settings.scenario =
      makeScenario(catalog.paperSetup(), ControllerKind::kSwitching, 0, kNominalPayloadNm, 0.01);
  settings.limits = {-1.0, 1.0};
  settings.runDurationS = 600.0;
  settings.pacing = Pacing::kRealTime;

  LivePlot plot;
  plot.resize(1600, 900);
  plot.show();
  fillHour(plot);
  std::atomic<Clock::rep> disabledAt{0};
  Session session;
  const Scenario scenario = settings.scenario;
  session.start(
      [scenario, &disabledAt] { return std::make_unique<StampingRig>(scenario, &disabledAt); },
      settings);
  for (int i = 0; i < 200 && session.status().rigState != RigState::kDisabled; ++i) spinEvents(10);
  if (session.status().rigState != RigState::kDisabled) {
    std::fprintf(stderr, "positioner-loop-bench: the simulated rig did not start\n");
    return 1;
  }

  std::vector<Sample> chunk;
  QTimer drain;
  drain.setTimerType(Qt::PreciseTimer);
  QObject::connect(&drain, &QTimer::timeout, &plot, [&] {
    chunk.clear();
    (void)session.drainSamples(chunk);
    plot.append(chunk);
    plot.replot();
  });
  drain.start(20);

  std::mt19937 rng(7);
  std::uniform_int_distribution<int> runFor(150, 600);
  std::vector<double> latencyMs, replotBeforeMs;
  for (int trial = 0; trial < trials; ++trial) {
    session.resetEmergencyStop();
    session.applyTogether([&] {
      session.enable();
      session.moveTo(trial % 2 ? 0.01 : -0.01);
    });
    spinEvents(runFor(rng));  // the move under way, the plot draining and replotting
    const auto replotStart = Clock::now();
    chunk.clear();
    (void)session.drainSamples(chunk);
    plot.append(chunk);
    plot.replot();  // the GUI thread has just been busy drawing
    const auto requested = Clock::now();
    replotBeforeMs.push_back(
        std::chrono::duration<double, std::milli>(requested - replotStart).count());
    const Clock::rep before = disabledAt.load(std::memory_order_acquire);
    session.emergencyStop();
    // A GUI hog right after the press: the loop must not need the GUI thread to act.
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    const Clock::rep after = disabledAt.load(std::memory_order_acquire);
    if (after == before || !session.status().emergencyStopLatched) {
      std::fprintf(stderr, "positioner-loop-bench: trial %d: the motor was not off after 40 ms\n",
                   trial);
      return 1;
    }
    latencyMs.push_back(std::chrono::duration<double, std::milli>(Clock::duration(after) -
                                                                  requested.time_since_epoch())
                            .count());
  }
  drain.stop();
  session.shutdown();

  const Stats s = statsOf(latencyMs);
  const Stats r = statsOf(replotBeforeMs);
  std::printf(
      "positioner-loop-bench --estop-trials %d: paper rig at 100 Hz (kRealTime), LivePlot "
      "1600x900\n"
      "holding 1 h, replotted at 50 Hz and once just before each press; the GUI thread then\n"
      "sleeps 40 ms (a hog) while the loop acts. QT_QPA_PLATFORM=%s\n",
      trials, qgetenv("QT_QPA_PLATFORM").constData());
  std::printf("  machine: %s, %s\n", cpuModel().c_str(), compilerName().c_str());
  std::printf("  e-stop request -> rig disabled   p50 %6.3f  p99 %6.3f  max %6.3f ms (bound 10)\n",
              s.median, s.p99, s.max);
  std::printf("  replot just before the press     p50 %6.3f  p99 %6.3f  max %6.3f ms\n", r.median,
              r.p99, r.max);
  return s.max <= 10.0 ? 0 : 1;
}

}  // namespace ps::bench
