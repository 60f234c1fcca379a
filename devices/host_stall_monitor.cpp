#include "devices/host_stall_monitor.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cstdio>

namespace ps {

namespace {
constexpr auto kProbePeriod = std::chrono::milliseconds(2);
}

HostStallMonitor::HostStallMonitor() {
  const int cpus = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  m_longestMs.assign(static_cast<std::size_t>(cpus), 0.0);
  m_lastWakeNs = std::make_unique<std::atomic<std::int64_t>[]>(static_cast<std::size_t>(cpus));
  const std::int64_t now = Clock::now().time_since_epoch().count();
  for (int cpu = 0; cpu < cpus; ++cpu) m_lastWakeNs[static_cast<std::size_t>(cpu)].store(now);
  for (int cpu = 0; cpu < cpus; ++cpu)
    m_threads.emplace_back([this, cpu](const std::stop_token& stop) { probe(stop, cpu); });
}

HostStallMonitor::~HostStallMonitor() {
  for (std::jthread& t : m_threads) t.request_stop();
}

void HostStallMonitor::probe(const std::stop_token& stop, int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<unsigned>(cpu), &set);
  sched_param param{};
  param.sched_priority = 99;
  const bool pinned = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
  const bool realTime = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  if (!pinned || !realTime) {
    const std::lock_guard lock(m_mutex);
    m_problem += (m_problem.empty() ? "" : "; ") + std::string("CPU ") + std::to_string(cpu) +
                 (pinned ? "" : ": not pinned") +
                 (realTime ? "" : ": normal priority (no privilege for SCHED_FIFO 99)");
  }
  Clock::time_point next = Clock::now() + kProbePeriod;
  while (!stop.stop_requested()) {
    std::this_thread::sleep_until(next);
    const Clock::time_point now = Clock::now();
    m_lastWakeNs[static_cast<std::size_t>(cpu)].store(now.time_since_epoch().count(),
                                                      std::memory_order_relaxed);
    const double lateMs = std::chrono::duration<double, std::milli>(now - next).count();
    if (lateMs >= kRecordedMs) {
      const std::lock_guard lock(m_mutex);
      m_stalls.push_back({now, lateMs, cpu});
      if (m_stalls.size() > kKeptStalls) m_stalls.pop_front();
      double& longest = m_longestMs[static_cast<std::size_t>(cpu)];
      longest = std::max(longest, lateMs);
      ++m_over5;
      if (lateMs >= 20.0) ++m_over20;
      if (lateMs >= 40.0) ++m_over40;
      next = now;  // one stall is one event, not a burst of late wake-ups after it
    }
    next += kProbePeriod;
  }
}

std::string HostStallMonitor::setupProblem() const {
  const std::lock_guard lock(m_mutex);
  return m_problem;
}

double HostStallMonitor::longestStallMsIn(Clock::time_point from, Clock::time_point to) const {
  const std::lock_guard lock(m_mutex);
  double longest = 0.0;
  for (const Stall& s : m_stalls) {
    const auto began = s.woke - std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double, std::milli>(s.lateMs));
    if (s.woke >= from && began <= to) longest = std::max(longest, s.lateMs);
  }
  const Clock::time_point now = Clock::now();
  for (std::size_t cpu = 0; cpu < m_longestMs.size(); ++cpu) {
    const Clock::time_point woke{
        Clock::duration(m_lastWakeNs[cpu].load(std::memory_order_relaxed))};
    const double ongoingMs =
        std::chrono::duration<double, std::milli>(now - woke - kProbePeriod).count();
    if (ongoingMs >= kRecordedMs && woke <= to) longest = std::max(longest, ongoingMs);
  }
  return longest;
}

std::vector<HostStallMonitor::Stall> HostStallMonitor::recentStalls() const {
  const std::lock_guard lock(m_mutex);
  return {m_stalls.begin(), m_stalls.end()};
}

std::vector<double> HostStallMonitor::longestPerCpuMs() const {
  const std::lock_guard lock(m_mutex);
  return m_longestMs;
}

std::vector<std::uint64_t> HostStallMonitor::countsOver() const {
  const std::lock_guard lock(m_mutex);
  return {m_over5, m_over20, m_over40};
}

std::string describeStalls(const HostStallMonitor& monitor) {
  std::string text;
  const std::vector<double> longest = monitor.longestPerCpuMs();
  for (std::size_t cpu = 0; cpu < longest.size(); ++cpu) {
    char part[64];
    std::snprintf(part, sizeof part, "%sCPU %zu longest %.1f ms", cpu == 0 ? "" : ", ", cpu,
                  longest[cpu]);
    text += part;
  }
  const std::vector<std::uint64_t> counts = monitor.countsOver();
  char tail[128];
  std::snprintf(tail, sizeof tail, "; stalls >= 5 ms: %llu, >= 20 ms: %llu, >= 40 ms: %llu",
                static_cast<unsigned long long>(counts[0]),
                static_cast<unsigned long long>(counts[1]),
                static_cast<unsigned long long>(counts[2]));
  const std::string problem = monitor.setupProblem();
  return text + tail + (problem.empty() ? "" : " (" + problem + ")");
}

}  // namespace ps
