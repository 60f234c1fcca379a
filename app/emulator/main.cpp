// positioner-emulator: the ELMO drive and the E201-9B encoder on two pseudo-terminals, backed by
// the simulated plant in real time (docs/architecture.md, "The real rig"; docs/emulator.md).
#include <pthread.h>
#include <sched.h>

#include <QCoreApplication>
#include <cstdio>

#include "emulator/emulator.h"
#include "emulator/emulator_options.h"

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  QCoreApplication::setApplicationName(QStringLiteral("positioner-emulator"));
  const ps::emu::OptionsResult parsed =
      ps::emu::parseEmulatorOptions(QCoreApplication::arguments());
  if (!parsed.error.empty()) {
    std::fprintf(stderr, "positioner-emulator: %s\n", parsed.error.c_str());
    return 2;
  }
  if (!parsed.text.empty()) {
    std::fputs(parsed.text.c_str(), stdout);
    return 0;
  }
  // Real devices answer in hardware time: where allowed, the emulator's one thread runs at a
  // real-time priority just above the control loop's (40), so a loaded machine delays its
  // replies as little as possible. Refused (no privilege): it runs as an ordinary process.
  sched_param param{};
  param.sched_priority = 41;
  (void)pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  ps::emu::Emulator emulator(parsed.options);
  return emulator.run();
}
