#pragma once
// A SerialRig that records, once per control period, the serial rig's own timings (encoder
// poll, TC echo) and the time read() + commandCurrent() took, into preallocated storage the
// bench reads after the session's thread has stopped.
#include <atomic>
#include <chrono>
#include <vector>

#include "devices/serial_rig.h"

namespace ps::bench {

class PeriodRecord {
 public:
  explicit PeriodRecord(std::size_t capacity);
  void startMeasuring() { m_measuring.store(true, std::memory_order_release); }
  // Loop thread; dropped when full or not measuring.
  void add(double encoderMs, double torqueMs, double rigMs);
  // After the loop thread has stopped.
  [[nodiscard]] const std::vector<double>& encoderMs() const { return m_encoderMs; }
  [[nodiscard]] const std::vector<double>& torqueMs() const { return m_torqueMs; }
  [[nodiscard]] const std::vector<double>& rigMs() const { return m_rigMs; }

 private:
  std::atomic<bool> m_measuring{false};
  std::size_t m_capacity;
  std::vector<double> m_encoderMs, m_torqueMs, m_rigMs;
};

class RecordingRig : public SerialRig {
 public:
  RecordingRig(SerialSettings settings, PeriodRecord* record)
      : SerialRig(std::move(settings)), m_record(record) {}
  [[nodiscard]] std::optional<RigReading> read() override;
  void commandCurrent(double currentA) override;

 private:
  PeriodRecord* m_record;
  std::chrono::steady_clock::time_point m_readStart;
};

}  // namespace ps::bench
