// The host-stall monitor sees a stop of the whole process as a stall of every CPU's probe, and
// a quiet process as none (devices/host_stall_monitor.h).
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QtTest>
#include <atomic>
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

  // A CPU taken away right now counts before its probe can record it: a thread of the probe's
  // priority spinning on CPU 0 keeps the probe from running, and a query from CPU 1 sees it.
  void cpuStalledRightNowCounts() {
    if (std::thread::hardware_concurrency() < 2) QSKIP("needs two CPUs");
    ps::HostStallMonitor monitor;
    if (!monitor.seesCpuStalls()) QSKIP("no privilege for SCHED_FIFO 99");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::atomic<bool> spinning{false};
    std::thread spinner([&] {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(0, &set);
      sched_param param{};
      param.sched_priority = 99;
      pthread_setaffinity_np(pthread_self(), sizeof set, &set);
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      spinning = true;
      const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(80);
      while (std::chrono::steady_clock::now() < end) {
      }
    });
    while (!spinning) std::this_thread::yield();
    // Pinned away from CPU 0, the asking thread runs while the spinner holds it.
    cpu_set_t other;
    CPU_ZERO(&other);
    CPU_SET(1, &other);
    pthread_setaffinity_np(pthread_self(), sizeof other, &other);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto now = ps::HostStallMonitor::Clock::now();
    const double seen = monitor.longestStallMsIn(now - std::chrono::milliseconds(150), now);
    spinner.join();
    QVERIFY2(seen >= 30.0, qPrintable(QString::number(seen)));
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
