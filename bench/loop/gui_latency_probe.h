#pragma once
// GUI event-loop latency: a 10 ms precise QTimer records how late each tick comes (interval
// − 10 ms) and posts a queued call whose delay until delivery it records as well.
#include <QObject>
#include <QTimer>
#include <chrono>
#include <vector>

namespace ps::bench {

class GuiLatencyProbe {
 public:
  explicit GuiLatencyProbe(QObject* context);
  void start();
  void stop();
  [[nodiscard]] const std::vector<double>& timerLatenessMs() const { return m_timerLateMs; }
  [[nodiscard]] const std::vector<double>& postedDelayMs() const { return m_postedDelayMs; }

 private:
  using Clock = std::chrono::steady_clock;
  QObject* m_context;
  QTimer m_timer;
  Clock::time_point m_lastTick{};
  bool m_running = false;
  std::vector<double> m_timerLateMs;
  std::vector<double> m_postedDelayMs;
};

}  // namespace ps::bench
