#include "soak.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QRegularExpression>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "devices/host_stall_monitor.h"
#include "devices/serial_rig.h"
#include "emulator_process.h"
#include "event_spin.h"
#include "session/session.h"

namespace ps::bench {

namespace {

// Busy threads at normal priority: the cores loaded as by a parallel build.
class CpuLoad {
 public:
  explicit CpuLoad(int threads) {
    for (int i = 0; i < threads; ++i)
      m_threads.emplace_back([](const std::stop_token& stop) {
        volatile double x = 1.0;
        while (!stop.stop_requested())
          for (int k = 0; k < 100000; ++k) x = x * 1.0000001 + 1e-9;
      });
  }

 private:
  std::vector<std::jthread> m_threads;
};

struct Rig {
  EmulatorProcess emulator;
  std::unique_ptr<Session> session;
  QString error;
};

// The emulator and the live session over it with the default SerialSettings, connected and
// disabled; `error` says why not.
std::unique_ptr<Rig> startRig(bool loosest = false) {
  auto rig = std::make_unique<Rig>();
  if (QString why = rig->emulator.start({"--theta0", "0.01", "--seed", "1"}); !why.isEmpty()) {
    rig->error = why;
    return rig;
  }
  SerialSettings serial;  // the defaults: the policy under test
  if (loosest) {          // to measure the tails the bounds must exceed
    serial.encoder.maxBadPolls = 8;
    serial.drive.maxSilentPeriods = 8;
    serial.watchdogPeriods = 20;
  }
  serial.drive.path = rig->emulator.drivePath().toStdString();
  serial.encoder.path = rig->emulator.encoderPath().toStdString();
  SessionSettings settings;
  settings.scenario.controller.kind = ControllerKind::kSwitching;
  settings.limits = {-1.0, 1.0};
  settings.runDurationS = 10.0;
  settings.pacing = Pacing::kRealTime;
  rig->session = std::make_unique<Session>();
  rig->session->start([serial] { return std::make_unique<SerialRig>(serial); }, settings);
  for (int i = 0; i < 300 && rig->session->status().rigState != RigState::kDisabled; ++i)
    spinEvents(10);
  if (rig->session->status().rigState != RigState::kDisabled)
    rig->error =
        QStringLiteral("the serial rig did not connect: ") + rig->session->status().faultText;
  return rig;
}

// "late replies 12" / "late frames 3" in the device lines of the status.
long lateCount(const LoopStatus& status, const char* device, const char* what) {
  const QRegularExpression number(QStringLiteral("%1 (\\d+)").arg(QLatin1String(what)));
  for (const RigDeviceStatus& d : status.devices)
    if (d.device == device)
      if (const auto m = number.match(QString::fromStdString(d.detail)); m.hasMatch())
        return m.captured(1).toLong();
  return -1;
}

double loadAverage() {
  double one = -1.0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &one) != 1) one = -1.0;
    std::fclose(f);
  }
  return one;
}

}  // namespace

int runSoak(double minutes, int loadThreads, bool loosest) {
  const CpuLoad load(loadThreads);
  const HostStallMonitor stalls;
  std::unique_ptr<Rig> rig = startRig(loosest);
  if (!rig->error.isEmpty()) {
    std::fprintf(stderr, "positioner-serial-bench: %s\n", qPrintable(rig->error));
    return 1;
  }
  Session& session = *rig->session;
  session.applyTogether([&] {
    session.enable();
    session.moveTo(0.0);
  });
  QElapsedTimer clock;
  clock.start();
  const qint64 endMs = static_cast<qint64>(minutes * 60'000.0);
  int falseTrips = 0;
  int tripsInHostStalls = 0;  // a stall of ≥ 20 ms on some CPU within the 150 ms before the trip
  int step = 0;
  qint64 nextStepMs = 2000;
  double loadMax = 0.0;
  LoopStatus status;
  std::vector<double> lateness;
  int lateOver10 = 0;
  double lateMax = 0.0;
  // Moves, hold-to-jog and step jogs in turn, every 2 s.
  while (clock.elapsed() < endMs) {
    spinEvents(20);
    std::vector<Sample> drained;
    (void)session.drainSamples(drained);  // as the GUI does: keep the ring from filling
    lateness.clear();
    (void)session.drainPeriodLatenessMs(lateness);
    for (double ms : lateness) {
      lateMax = std::max(lateMax, ms);
      if (ms > 10.0) {
        ++lateOver10;
        const auto now = HostStallMonitor::Clock::now();
        std::printf("  loop woke %.1f ms late at %.1f s (host stall %.1f ms)\n", ms,
                    static_cast<double>(clock.elapsed()) / 1000.0,
                    stalls.longestStallMsIn(now - HostStallMonitor::kFaultLookback, now));
      }
    }
    status = session.status();
    if (status.rigState == RigState::kFaulted) {
      ++falseTrips;
      const auto now = HostStallMonitor::Clock::now();
      const double stallMs = stalls.longestStallMsIn(now - HostStallMonitor::kFaultLookback, now);
      if (stallMs >= HostStallMonitor::kNamedStallMs) ++tripsInHostStalls;
      std::printf(
          "  false trip %d at %.1f s: %s (longest host stall in the 150 ms before: "
          "%.1f ms)\n",
          falseTrips, static_cast<double>(clock.elapsed()) / 1000.0, qPrintable(status.faultText),
          stallMs);
      std::fflush(stdout);
      session.clearFault();
      for (int i = 0; i < 200 && session.status().rigState != RigState::kDisabled; ++i)
        spinEvents(10);
      session.applyTogether([&] {
        session.enable();
        session.moveTo(0.0);
      });
      continue;
    }
    if (clock.elapsed() < nextStepMs) continue;
    nextStepMs += 2000;
    loadMax = std::max(loadMax, loadAverage());
    switch (step++ % 4) {
      case 0:
        session.moveTo(0.01);
        break;
      case 1:
        session.moveTo(0.0);
        break;
      case 2:
        session.jog(0.005);  // ended by the next step's move or jog(0)
        break;
      default:
        session.jog(0.0);
        session.stepJog(-10);
        break;
    }
  }
  status = session.status();
  session.shutdown();
  std::printf(
      "positioner-serial-bench --soak-minutes %.1f --load %d: the live session (100 Hz, "
      "kRealTime) over positioner-emulator with the default fault policy, a move, a jog or a "
      "step jog every 2 s, %d busy threads at normal priority; load average up to %.1f%s\n",
      minutes, loadThreads, loadThreads, loadMax,
      loosest ? "; the loosest bounds (8 periods, watchdog 20)" : "");
  std::printf("  %.1f min, %d false trips; late drive replies %ld, late encoder frames %ld\n",
              static_cast<double>(clock.elapsed()) / 60000.0, falseTrips,
              lateCount(status, "drive", "late replies"),
              lateCount(status, "encoder", "late frames"));
  std::printf("  loop wake-ups more than a period late: %d (latest %.1f ms)\n", lateOver10,
              lateMax);
  std::printf("  longest: drive silence %ld periods, encoder gap %ld polls, loop silence %ld ms\n",
              lateCount(status, "drive", ", longest silence"),
              lateCount(status, "encoder", "longest gap"),
              lateCount(status, "drive", "loop longest silence"));
  std::printf("  host stalls seen at SCHED_FIFO 99: %s\n", describeStalls(stalls).c_str());
  std::printf("  false trips within 150 ms after a host stall of >= 20 ms: %d of %d\n",
              tripsInHostStalls, falseTrips);
  return falseTrips == 0 ? 0 : 1;
}

int runHostStalls(double seconds, int loadThreads) {
  const CpuLoad load(loadThreads);
  const HostStallMonitor stalls;
  const auto start = HostStallMonitor::Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  std::printf(
      "positioner-serial-bench --host-stalls %.0f --load %d: one SCHED_FIFO 99 thread "
      "per CPU waking every 2 ms, %d busy threads beside; load average %.1f\n",
      seconds, loadThreads, loadThreads, loadAverage());
  for (const HostStallMonitor::Stall& s : stalls.recentStalls())
    if (s.lateMs >= 20.0)
      std::printf("  CPU %d stalled %.1f ms, ending at %.3f s\n", s.cpu, s.lateMs,
                  std::chrono::duration<double>(s.woke - start).count());
  std::printf("  %s\n", describeStalls(stalls).c_str());
  return 0;
}

int runFaultLatencies(int loadThreads) {
  const CpuLoad load(loadThreads);
  // Every fault of the emulator (app/emulator/fault_set.cpp, docs/emulator.md).
  const char* kFaults[] = {"encoder-silence",   "encoder-garbage",     "encoder-partial",
                           "encoder-bad-crc",   "encoder-frozen",      "encoder-disconnected",
                           "drive-silence",     "drive-garbage",       "drive-partial",
                           "drive-query-error", "drive-latched-fault", "hangup"};
  std::printf(
      "positioner-serial-bench --faults --load %d: each fault injected during a 0.5 deg move "
      "(default fault policy); time from the injection to the rig's latched fault, and to the "
      "emulated drive reporting the motor off with no current\n",
      loadThreads);
  int late = 0;
  for (const char* fault : kFaults) {
    std::unique_ptr<Rig> rig = startRig();
    if (!rig->error.isEmpty()) {
      std::fprintf(stderr, "positioner-serial-bench: %s: %s\n", fault, qPrintable(rig->error));
      return 1;
    }
    Session& session = *rig->session;
    session.applyTogether([&] {
      session.enable();
      session.moveTo(0.5);
    });
    spinEvents(300);  // under way, the drive carrying current
    QElapsedTimer clock;
    clock.start();
    (void)rig->emulator.command("fault " + QByteArray(fault), "ok");
    double latchedMs = NAN, motorOffMs = NAN;
    QString text;
    while (clock.elapsed() < 1000 && (std::isnan(latchedMs) || std::isnan(motorOffMs))) {
      QCoreApplication::processEvents();
      const LoopStatus status = session.status();
      if (std::isnan(latchedMs) && status.rigState == RigState::kFaulted) {
        latchedMs = static_cast<double>(clock.nsecsElapsed()) / 1e6;
        text = status.faultText;
      }
      if (std::isnan(motorOffMs)) {
        const QJsonObject state = rig->emulator.command("state", "t_s", 200);
        if (!state.isEmpty() && !state.value("motor_on").toBool() &&
            state.value("current_a").toDouble() == 0.0)
          motorOffMs = static_cast<double>(clock.nsecsElapsed()) / 1e6;
      }
    }
    const bool within = latchedMs <= 100.0 && motorOffMs <= 100.0;
    late += within ? 0 : 1;
    std::printf("  %-20s latched %6.1f ms, motor off %6.1f ms%s  %s\n", fault, latchedMs,
                motorOffMs, within ? "" : "  (over 100 ms)", qPrintable(text));
    std::fflush(stdout);
    session.shutdown();
  }
  return late == 0 ? 0 : 1;
}

}  // namespace ps::bench
