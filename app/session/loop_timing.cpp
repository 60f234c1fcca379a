#include "session/loop_timing.h"

#include <algorithm>
#include <cmath>

namespace ps {

void LoopTiming::reset(Clock::time_point now) {
  m_count = m_next = m_sinceUpdate = 0;
  m_p99Ms = m_maxMs = m_rateHz = 0.0;
  m_rateStart = now;
  m_rateCount = 0;
}

void LoopTiming::addWake(double latenessMs) {
  m_lateMs[m_next] = std::abs(latenessMs);
  m_next = (m_next + 1) % kWindow;
  m_count = std::min(m_count + 1, kWindow);
  // The order statistic over 1000 values costs a few µs: done every 100 periods, not each one.
  if (++m_sinceUpdate >= 100 || m_count < 100) updateStatistics();
}

void LoopTiming::updateStatistics() {
  m_sinceUpdate = 0;
  std::copy_n(m_lateMs.begin(), m_count, m_scratch.begin());
  const auto end = m_scratch.begin() + static_cast<std::ptrdiff_t>(m_count);
  const auto rank = static_cast<std::ptrdiff_t>(std::ceil(0.99 * static_cast<double>(m_count))) - 1;
  std::nth_element(m_scratch.begin(), m_scratch.begin() + rank, end);
  m_p99Ms = m_scratch[static_cast<std::size_t>(rank)];
  m_maxMs = *std::max_element(m_scratch.begin() + rank, end);
}

void LoopTiming::addPeriod(Clock::time_point now) {
  ++m_rateCount;
  const double elapsedS = std::chrono::duration<double>(now - m_rateStart).count();
  if (elapsedS >= 1.0) {
    m_rateHz = static_cast<double>(m_rateCount) / elapsedS;
    m_rateCount = 0;
    m_rateStart = now;
  }
}

}  // namespace ps
