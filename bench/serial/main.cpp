// positioner-serial-bench: the serial path per control period, end to end. It starts
// positioner-emulator, runs the live session (kRealTime, 100 Hz) over a SerialRig on its two
// ptys with the switching PID making moves, and reports per period: encoder '4' → frame,
// TC written → echo, and the period jitter beside a bare sleep_until loop in the same run.
// ptys ignore baud rates, so the wire time at 57600 / 2 000 000 baud is printed as the floor.
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QEventLoop>
#include <QTimer>
#include <cmath>
#include <cstdio>

#include "bare_loop.h"
#include "bench_stats.h"
#include "emulator_process.h"
#include "event_spin.h"
#include "recording_rig.h"
#include "session/session.h"
#include "soak.h"
#include "version/version.h"

namespace {

// Wire time of `chars` characters of 8N1 (10 bits each) at `baud`, in ms.
double wireMs(int chars, double baud) { return chars * 10.0 / baud * 1000.0; }

}  // namespace

int main(int argc, char** argv) {
  if (ps::isVersionRequest(argc, argv)) return ps::printVersion("positioner-serial-bench");
  QCoreApplication app(argc, argv);
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("Serial-path latency and jitter bench."));
  parser.addHelpOption();
  parser.addOption({QStringLiteral("periods"), QStringLiteral("Control periods measured."),
                    QStringLiteral("n"), QStringLiteral("3000")});
  parser.addOption({QStringLiteral("soak-minutes"),
                    QStringLiteral("Instead: false trips over M minutes of moves and jogs with the "
                                   "default fault policy."),
                    QStringLiteral("M")});
  parser.addOption({QStringLiteral("loosest"),
                    QStringLiteral("With --soak-minutes: the widest fault bounds instead of the "
                                   "defaults (measures the tails).")});
  parser.addOption({QStringLiteral("faults"),
                    QStringLiteral("Instead: each injected fault's time to the latched fault and "
                                   "to the motor off.")});
  parser.addOption({QStringLiteral("host-stalls"),
                    QStringLiteral("Instead: the CPU stalls a SCHED_FIFO 99 thread per CPU sees "
                                   "over S seconds."),
                    QStringLiteral("S")});
  parser.addOption({QStringLiteral("load"),
                    QStringLiteral("With --soak-minutes or --faults: busy threads beside (default "
                                   "2, both cores)."),
                    QStringLiteral("n"), QStringLiteral("2")});
  parser.process(app);
  const int load = std::clamp(parser.value(QStringLiteral("load")).toInt(), 0, 16);
  if (parser.isSet(QStringLiteral("soak-minutes")))
    return ps::bench::runSoak(
        std::clamp(parser.value(QStringLiteral("soak-minutes")).toDouble(), 0.1, 600.0), load,
        parser.isSet(QStringLiteral("loosest")));
  if (parser.isSet(QStringLiteral("faults"))) return ps::bench::runFaultLatencies(load);
  if (parser.isSet(QStringLiteral("host-stalls")))
    return ps::bench::runHostStalls(
        std::clamp(parser.value(QStringLiteral("host-stalls")).toDouble(), 1.0, 36000.0), load);
  const int periods = std::max(200, parser.value(QStringLiteral("periods")).toInt());

  ps::bench::EmulatorProcess emulator;
  if (QString why = emulator.start({"--theta0", "0.01", "--seed", "1"}); !why.isEmpty()) {
    std::fprintf(stderr, "positioner-serial-bench: %s\n", qPrintable(why));
    return 1;
  }
  ps::SerialSettings serial;
  serial.drive.path = emulator.drivePath().toStdString();
  serial.encoder.path = emulator.encoderPath().toStdString();

  ps::SessionSettings settings;
  settings.scenario.controller.kind = ps::ControllerKind::kSwitching;
  settings.limits = {-1.0, 1.0};
  settings.runDurationS = 10.0;
  settings.pacing = ps::Pacing::kRealTime;
  ps::bench::PeriodRecord record(static_cast<std::size_t>(periods) + 2000);
  ps::Session session;
  session.start(
      [serial, &record] { return std::make_unique<ps::bench::RecordingRig>(serial, &record); },
      settings);
  for (int i = 0; i < 300 && session.status().rigState != ps::RigState::kDisabled; ++i)
    ps::bench::spinEvents(10);
  if (session.status().rigState != ps::RigState::kDisabled) {
    std::fprintf(stderr, "positioner-serial-bench: the serial rig did not connect: %s\n",
                 qPrintable(session.status().faultText));
    return 1;
  }
  session.applyTogether([&] {
    session.enable();
    session.moveTo(0.0);
  });
  ps::bench::spinEvents(500);  // the first move under way
  std::vector<double> discard, loopLateMs;
  (void)session.drainPeriodLatenessMs(discard);
  record.startMeasuring();
  ps::bench::BareLoop bare(periods, std::chrono::milliseconds(10));
  bool up = false;
  QTimer mover;
  QObject::connect(&mover, &QTimer::timeout, &app, [&] {
    up = !up;
    session.moveTo(up ? 0.01 : 0.0);
  });
  mover.start(4000);
  std::vector<ps::Sample> samples;
  while (loopLateMs.size() < static_cast<std::size_t>(periods)) {
    ps::bench::spinEvents(20);
    samples.clear();
    (void)session.drainSamples(samples);  // as the GUI does: keep the ring from filling
    (void)session.drainPeriodLatenessMs(loopLateMs);
    if (session.status().rigState == ps::RigState::kFaulted) {
      std::fprintf(stderr, "positioner-serial-bench: the rig faulted: %s\n",
                   qPrintable(session.status().faultText));
      return 1;
    }
  }
  mover.stop();
  const std::vector<double> bareLateMs = bare.finish();
  session.shutdown();
  loopLateMs.resize(static_cast<std::size_t>(periods));

  std::printf(
      "positioner-serial-bench: %d periods at 100 Hz (kRealTime) over positioner-emulator's ptys,\n"
      "switching PID moving 0 <-> 0.01 deg every 4 s, encoder noise on\n",
      periods);
  std::printf("  machine: %s, %s\n", ps::bench::cpuModel().c_str(),
              ps::bench::compilerName().c_str());
  std::printf("Per period:\n");
  ps::bench::printLatencyMs("encoder '4' -> frame (line end)", record.encoderMs());
  ps::bench::printLatencyMs("TC=...; written -> echo", record.torqueMs());
  ps::bench::printLatencyMs("read() + commandCurrent()", record.rigMs());
  std::printf("Period jitter |wake - deadline|:\n");
  ps::bench::printLatencyMs("session loop over the serial rig", loopLateMs);
  ps::bench::printLatencyMs("bare sleep_until loop (same run)", bareLateMs);
  std::printf(
      "Physical floor on real ports (8N1; ptys ignore baud rates):\n"
      "  encoder at 2 000 000 baud: '4' %.3f ms, the 16-hex frame + CR LF (18 chars) %.3f ms\n"
      "  drive at 57 600 baud: 'TC=0.1234;' (10 chars) %.2f ms out, its echo %.2f ms back;\n"
      "  echoed char by char the echo overlaps the send: >= %.2f ms for TC and its echo\n",
      wireMs(1, 2e6), wireMs(18, 2e6), wireMs(10, 57600), wireMs(10, 57600),
      wireMs(10, 57600) + wireMs(1, 57600));
  return 0;
}
