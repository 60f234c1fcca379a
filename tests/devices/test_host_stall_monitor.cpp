// The host-stall monitor sees a stop of the whole process as a stall of every CPU's probe, and
// a quiet process as none (devices/host_stall_monitor.h).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QtTest>
#include <chrono>
#include <cstdio>
#include <thread>

#include "devices/host_stall_monitor.h"

namespace {

struct ChildReport {
  double shortestLongestMs = -1.0;  // the least of the CPUs' longest stalls
  double inWindowMs = -1.0;         // longestStallMsIn over the whole run
  bool ok = false;
};

// Forks a child that runs a monitor for 400 ms; stops it with SIGSTOP for `stopMs` (0: never)
// 150 ms in, and reads back what its monitor saw.
ChildReport runChild(int stopMs) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    double least = 1e9;
    double inWindow = 0.0;
    {
      const auto start = ps::HostStallMonitor::Clock::now();
      ps::HostStallMonitor monitor;
      std::this_thread::sleep_for(std::chrono::milliseconds(400));
      for (double ms : monitor.longestPerCpuMs()) least = std::min(least, ms);
      inWindow = monitor.longestStallMsIn(start, ps::HostStallMonitor::Clock::now());
    }
    char line[64];
    const int n = std::snprintf(line, sizeof line, "%f %f\n", least, inWindow);
    (void)!write(fds[1], line, static_cast<std::size_t>(n));
    _exit(0);
  }
  close(fds[1]);
  if (stopMs > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    kill(pid, SIGSTOP);
    std::this_thread::sleep_for(std::chrono::milliseconds(stopMs));
    kill(pid, SIGCONT);
  }
  char buffer[64] = {};
  const ssize_t got = read(fds[0], buffer, sizeof buffer - 1);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ChildReport report;
  report.ok =
      got > 0 && std::sscanf(buffer, "%lf %lf", &report.shortestLongestMs, &report.inWindowMs) == 2;
  return report;
}

}  // namespace

class TestHostStallMonitor : public QObject {
  Q_OBJECT

 private slots:
  void stoppedProcessIsAStallOnEveryCpu() {
    const ChildReport r = runChild(80);
    QVERIFY(r.ok);
    // Every probe was stopped for the 80 ms: each CPU's longest stall covers most of it.
    QVERIFY2(r.shortestLongestMs >= 60.0, qPrintable(QString::number(r.shortestLongestMs)));
    QVERIFY2(r.inWindowMs >= 60.0, qPrintable(QString::number(r.inWindowMs)));
  }

  void windowBeforeAStallSeesNone() {
    ps::HostStallMonitor monitor;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    // Nothing can have stalled before the monitor existed.
    const auto longAgo = ps::HostStallMonitor::Clock::now() - std::chrono::hours(1);
    QCOMPARE(monitor.longestStallMsIn(longAgo, longAgo + std::chrono::seconds(1)), 0.0);
    QVERIFY(monitor.longestPerCpuMs().size() >= 1);
    QVERIFY(ps::describeStalls(monitor).find("CPU 0 longest") != std::string::npos);
  }
};

QTEST_GUILESS_MAIN(TestHostStallMonitor)
#include "test_host_stall_monitor.moc"
