// RigWatchdog: it stops the motor when not fed within its timeout, once per arm, and stays
// quiet while disarmed. It is fed every 5 ms against 20 ms here, in real time, so the suite runs
// alone.
#include <QtTest>
#include <atomic>
#include <chrono>
#include <thread>

#include "devices/rig_watchdog.h"

using namespace ps;
using namespace std::chrono_literals;

class TestRigWatchdog : public QObject {
  Q_OBJECT

 private slots:
  void watchdogStopsWhenNotFed() {
    std::atomic<int> stops{0};
    RigWatchdog watchdog(20ms, [&stops] { ++stops; });
    watchdog.arm();
    for (int i = 0; i < 10; ++i) {  // fed every 5 ms for 50 ms: no trip
      watchdog.feed();
      std::this_thread::sleep_for(5ms);
    }
    QCOMPARE(stops.load(), 0);
    QTRY_VERIFY_WITH_TIMEOUT(watchdog.tripped(), 500);
    QCOMPARE(stops.load(), 1);
    QVERIFY(watchdog.silenceAtTripMs() > 20.0);
    QVERIFY(!watchdog.armed());
    std::this_thread::sleep_for(50ms);
    QCOMPARE(stops.load(), 1);  // once per arm
  }

  void watchdogIsQuietWhileDisarmed() {
    std::atomic<int> stops{0};
    RigWatchdog watchdog(10ms, [&stops] { ++stops; });
    watchdog.arm();
    watchdog.disarm();
    std::this_thread::sleep_for(50ms);
    QCOMPARE(stops.load(), 0);
    QVERIFY(!watchdog.tripped());
  }
};

QTEST_GUILESS_MAIN(TestRigWatchdog)
#include "test_rig_watchdog.moc"
