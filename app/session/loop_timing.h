#pragma once
// The loop's own timing record: lateness of each wake against its deadline over the last 1000
// periods, periods per wall second, overruns. No allocation after construction.
#include <array>
#include <chrono>
#include <cstddef>

namespace ps {

class LoopTiming {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kWindow = 1000;

  void reset(Clock::time_point now);
  void addWake(double latenessMs);  // |wake − deadline| of a paced period
  void addPeriod(Clock::time_point now);
  void addOverrun() { ++m_overruns; }

  [[nodiscard]] double jitterP99Ms() const { return m_p99Ms; }
  [[nodiscard]] double jitterMaxMs() const { return m_maxMs; }
  [[nodiscard]] double rateHz() const { return m_rateHz; }
  [[nodiscard]] long overruns() const { return m_overruns; }

 private:
  void updateStatistics();

  std::array<double, kWindow> m_lateMs{};
  std::array<double, kWindow> m_scratch{};
  std::size_t m_count = 0;  // wakes recorded, saturating at kWindow
  std::size_t m_next = 0;
  std::size_t m_sinceUpdate = 0;
  double m_p99Ms = 0.0;
  double m_maxMs = 0.0;
  Clock::time_point m_rateStart{};
  long m_rateCount = 0;
  double m_rateHz = 0.0;
  long m_overruns = 0;
};

}  // namespace ps
