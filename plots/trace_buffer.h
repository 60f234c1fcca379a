#pragma once
// One plotted trace held as a min/max decimation pyramid: the raw samples of the recent past and
// levels of buckets of 4, 16, 64 … samples, each bucket keeping its minimum and maximum and when
// they occurred, so a spike survives any zoom-out. visible() picks, for a time span and a pixel
// width, the finest level that gives one to four points per pixel column (the raw samples
// themselves when at most two a column fall in the span) and stitches coarser levels in where a
// finer one has already forgotten the oldest data. Appends are amortized O(1): a bucket completes
// every 4 elements of the level below. Plain C++, no Qt.
//
// Memory, with the default limits and 100 Hz samples (16 B a raw sample, 32 B a bucket):
//   raw      2^17 samples          2 MiB     the last 21.8 min exactly
//   level 1  2^14 buckets of 4     0.5 MiB   0.04 s resolution over the last 10.9 min
//   level 2  2^14 buckets of 16    0.5 MiB   0.16 s over 43.7 min
//   level 3  2^14 buckets of 64    0.5 MiB   0.64 s over 2.9 h
//   level 4  2^14 buckets of 256   0.5 MiB   2.56 s over 11.7 h
//   level 5… each 0.5 MiB at most, 4× coarser and 4× longer; level 8 reaches 1.4 years.
// The levels are short because a live view of hours needs few points (an 8 h span on 1600
// pixels is 18 s a column) and every run's full log is kept by the run list. An 8 h session
// fills raw and levels 1–3 and most of level 4: about 4 MiB a trace; the bound after any time
// is 2 + 8 × 0.5 = 6 MiB.
#include <cstddef>
#include <optional>
#include <vector>

namespace ps {

struct TracePoint {
  double tS = 0.0;
  double value = 0.0;
};

// Consecutive samples reduced to their extremes (both are real samples).
struct TraceBucket {
  TracePoint min;
  TracePoint max;
  [[nodiscard]] double firstTS() const { return min.tS < max.tS ? min.tS : max.tS; }
  void fold(const TraceBucket& other);
};

// A bounded FIFO on a vector: grows until full, then overwrites the oldest element.
template <typename T>
class BoundedRing {
 public:
  explicit BoundedRing(std::size_t capacity) : m_capacity(capacity) {}
  void push(const T& value) {
    if (m_items.size() < m_capacity) {
      m_items.push_back(value);
      if (m_items.size() == m_capacity) m_items.shrink_to_fit();
      return;
    }
    m_items[m_head] = value;
    m_head = (m_head + 1) % m_capacity;
  }
  [[nodiscard]] std::size_t size() const { return m_items.size(); }
  [[nodiscard]] bool empty() const { return m_items.empty(); }
  [[nodiscard]] const T& operator[](std::size_t i) const {  // 0 = oldest
    return m_items[(m_head + i) % m_items.size()];
  }
  [[nodiscard]] const T& back() const { return (*this)[m_items.size() - 1]; }
  [[nodiscard]] std::size_t bytes() const { return m_items.capacity() * sizeof(T); }
  void clear() {
    m_items = {};
    m_head = 0;
  }

 private:
  std::size_t m_capacity;
  std::size_t m_head = 0;
  std::vector<T> m_items;
};

struct TraceBufferLimits {
  std::size_t rawCapacity = std::size_t{1} << 17;    // raw samples kept
  std::size_t levelCapacity = std::size_t{1} << 14;  // buckets kept per level
  int levels = 8;                                    // levels of ×4 above the raw samples
};

class TraceBuffer {
 public:
  static constexpr std::size_t kFactor = 4;  // elements of a level per bucket of the next

  explicit TraceBuffer(const TraceBufferLimits& limits = {});

  // Refuses (returns false) a non-finite sample or one older than the newest.
  bool append(double tS, double value);
  void clear();

  // The points to draw over [t0S, t1S] at `columns` pixel columns, oldest first: raw samples
  // when at most 2 × columns of them fall in the span, else bucket extremes (two per bucket,
  // from columns/2 to 2 × columns buckets: 1 to 4 points a column). One point either side of the
  // span is included so lines reach the edges; interior points of a run of equal values are left
  // out (nothing visible changes). Replaces `out`.
  void visible(double t0S, double t1S, std::size_t columns, std::vector<TracePoint>& out) const;

  // The stored point nearest in time to tS (a raw sample, or a bucket extreme where the raw
  // samples are gone); empty when the buffer is.
  [[nodiscard]] std::optional<TracePoint> nearest(double tS) const;

  [[nodiscard]] std::size_t size() const { return m_count; }  // samples appended since clear
  [[nodiscard]] bool empty() const { return m_count == 0; }
  [[nodiscard]] double firstTS() const { return m_firstTS; }
  [[nodiscard]] double lastTS() const { return m_lastTS; }
  [[nodiscard]] std::size_t memoryBytes() const;  // heap held by the samples and buckets

  // For tests: the raw samples still held, and the complete buckets of a level (1…levels).
  [[nodiscard]] std::size_t rawSize() const { return m_raw.size(); }
  [[nodiscard]] std::size_t levelSize(int level) const;
  [[nodiscard]] TraceBucket bucket(int level, std::size_t index) const;  // 0 = oldest held

 private:
  struct Segment {
    int level;
    double fromS;
    double toS;
  };
  [[nodiscard]] double levelStartS(int level) const;
  [[nodiscard]] std::size_t countIn(int level, double fromS, double toS) const;
  [[nodiscard]] std::optional<TraceBucket> tail(int level) const;
  void emitRaw(double fromS, double toS, bool before, bool after,
               std::vector<TracePoint>& out) const;
  void emitLevel(int level, double fromS, double toS, bool before, bool after,
                 std::vector<TracePoint>& out) const;

  TraceBufferLimits m_limits;
  BoundedRing<TracePoint> m_raw;
  std::vector<BoundedRing<TraceBucket>> m_levels;  // [0] is level 1
  std::vector<TraceBucket> m_partial;              // bucket being filled, per level
  std::vector<std::size_t> m_partialCount;
  std::size_t m_count = 0;
  double m_firstTS = 0.0;
  double m_lastTS = 0.0;
};

}  // namespace ps
