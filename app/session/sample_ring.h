#pragma once
// Loop → GUI: a bounded lock-free ring for exactly one producer (the loop thread) and one
// consumer (the GUI thread). A push never waits: when the GUI has not drained in time the value
// is dropped and counted.
#include <atomic>
#include <bit>
#include <cstddef>
#include <vector>

#include "experiment/sample.h"

namespace ps {

template <typename T>
class SpscRing {
 public:
  explicit SpscRing(std::size_t capacity)
      : m_slots(std::bit_ceil(capacity < 2 ? std::size_t{2} : capacity)),
        m_mask(m_slots.size() - 1) {}

  // Producer only. False (and one more drop) when the ring is full.
  bool push(const T& value) {
    const std::size_t head = m_head.load(std::memory_order_relaxed);
    const std::size_t tail = m_tail.load(std::memory_order_acquire);
    if (head - tail >= m_slots.size()) {
      m_dropped.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    m_slots[head & m_mask] = value;
    m_head.store(head + 1, std::memory_order_release);  // publishes the slot to the consumer
    return true;
  }

  // Consumer only: appends every value available now, oldest first; returns how many.
  std::size_t drainInto(std::vector<T>& out) {
    const std::size_t tail = m_tail.load(std::memory_order_relaxed);
    const std::size_t head = m_head.load(std::memory_order_acquire);
    out.reserve(out.size() + (head - tail));
    for (std::size_t i = tail; i != head; ++i) out.push_back(m_slots[i & m_mask]);
    m_tail.store(head, std::memory_order_release);  // hands the slots back to the producer
    return head - tail;
  }

  [[nodiscard]] long dropped() const { return m_dropped.load(std::memory_order_relaxed); }
  [[nodiscard]] std::size_t capacity() const { return m_slots.size(); }

 private:
  std::vector<T> m_slots;
  std::size_t m_mask;
  alignas(64) std::atomic<std::size_t> m_head{0};  // next write, owned by the producer
  alignas(64) std::atomic<std::size_t> m_tail{0};  // next read, owned by the consumer
  alignas(64) std::atomic<long> m_dropped{0};
};

using SampleRing = SpscRing<Sample>;

}  // namespace ps
