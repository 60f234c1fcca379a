#include "gui_latency_probe.h"

#include <algorithm>

namespace ps::bench {

namespace {
constexpr int kTickMs = 10;
double msBetween(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

GuiLatencyProbe::GuiLatencyProbe(QObject* context) : m_context(context) {
  m_timer.setTimerType(Qt::PreciseTimer);
  m_timer.setInterval(kTickMs);
  QObject::connect(&m_timer, &QTimer::timeout, m_context, [this] {
    const Clock::time_point now = Clock::now();
    if (m_lastTick != Clock::time_point{})
      m_timerLateMs.push_back(std::max(0.0, msBetween(m_lastTick, now) - kTickMs));
    m_lastTick = now;
    QMetaObject::invokeMethod(
        m_context,
        [this, now] {
          if (m_running) m_postedDelayMs.push_back(msBetween(now, Clock::now()));
        },
        Qt::QueuedConnection);
  });
}

void GuiLatencyProbe::start() {
  m_running = true;
  m_lastTick = {};
  m_timer.start();
}

void GuiLatencyProbe::stop() {
  m_running = false;
  m_timer.stop();
}

}  // namespace ps::bench
