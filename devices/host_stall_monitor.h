#pragma once
// Host stalls as the highest real-time priority sees them (docs/serial-rig.md, "Host stalls"):
// one thread per CPU, pinned to it, at SCHED_FIFO 99, waking every 2 ms. Inside the machine
// nothing delays such a thread by more than a short kernel section, so a wake-up tens of ms late
// means the CPU itself was taken away (a virtual machine's CPU descheduled by its host). A
// silence fault that follows such a stall says so, so that an operator, a test or a soak can
// tell a PC that stalls from a device that fails. Without the privilege for SCHED_FIFO the
// probes run at normal priority and see ordinary scheduling delays too (setupProblem()).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ps {

class HostStallMonitor {
 public:
  using Clock = std::chrono::steady_clock;
  struct Stall {
    Clock::time_point woke;  // when the probe ran again
    double lateMs = 0.0;     // how long after its wake-up time
    int cpu = 0;
  };
  static constexpr double kRecordedMs = 5.0;       // shorter delays are not stalls
  static constexpr std::size_t kKeptStalls = 512;  // the latest; older ones only in the counts
  // A silence fault looks back this far for a stall (longer than the widest fault bound, 9
  // periods, plus a stall) and names one of at least two periods.
  static constexpr std::chrono::milliseconds kFaultLookback{150};
  static constexpr double kNamedStallMs = 20.0;

  HostStallMonitor();
  ~HostStallMonitor();
  HostStallMonitor(const HostStallMonitor&) = delete;
  HostStallMonitor& operator=(const HostStallMonitor&) = delete;

  // "" when every probe got its CPU and SCHED_FIFO 99, else what it lacks.
  [[nodiscard]] std::string setupProblem() const;
  // Every probe runs pinned at SCHED_FIFO 99: a stall it sees is the CPU's, not the scheduler's.
  [[nodiscard]] bool seesCpuStalls() const { return setupProblem().empty(); }
  // The longest stall on any CPU that overlaps [from, to]; 0 when none was recorded. A CPU
  // stalled right now counts too (its probe cannot record a stall before it runs again).
  [[nodiscard]] double longestStallMsIn(Clock::time_point from, Clock::time_point to) const;
  [[nodiscard]] std::vector<Stall> recentStalls() const;
  [[nodiscard]] std::vector<double> longestPerCpuMs() const;
  // Stalls of at least 5, 20 and 40 ms since the start.
  [[nodiscard]] std::vector<std::uint64_t> countsOver() const;

 private:
  void probe(const std::stop_token& stop, int cpu);

  mutable std::mutex m_mutex;
  std::deque<Stall> m_stalls;
  std::vector<double> m_longestMs;
  // Per CPU: when its probe last woke (steady-clock ns), read without the lock.
  std::unique_ptr<std::atomic<std::int64_t>[]> m_lastWakeNs;
  std::uint64_t m_over5 = 0, m_over20 = 0, m_over40 = 0;
  std::string m_problem;
  std::vector<std::jthread> m_threads;  // last: stopped and joined before the rest goes
};

// "CPU 0 longest 23.0 ms, CPU 1 longest 4.1 ms; stalls >= 5 ms: 6, >= 20 ms: 1, >= 40 ms: 0",
// followed by " (…)" with setupProblem() when the probes lack their CPU or priority.
std::string describeStalls(const HostStallMonitor& monitor);

}  // namespace ps
