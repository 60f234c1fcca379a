#include "plots/trace_buffer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ps {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// First index in [0, n) whose key is >= t (or > t when `strict`); keys ascend.
template <typename KeyAt>
std::size_t searchIndex(std::size_t n, double t, bool strict, KeyAt keyAt) {
  std::size_t lo = 0;
  std::size_t hi = n;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    const double key = keyAt(mid);
    if (strict ? key <= t : key < t) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

// Appends in time order, keeping only the ends of a run of equal values.
void pushPoint(std::vector<TracePoint>& out, const TracePoint& p) {
  if (!out.empty() && p.tS < out.back().tS) return;
  const std::size_t n = out.size();
  if (n >= 2 && out[n - 1].value == p.value && out[n - 2].value == p.value) {
    out[n - 1] = p;
    return;
  }
  out.push_back(p);
}

// A complete level plus its partial tail, seen as one ascending sequence of buckets.
struct LevelView {
  const BoundedRing<TraceBucket>& ring;
  std::optional<TraceBucket> tail;
  [[nodiscard]] std::size_t size() const { return ring.size() + (tail ? 1 : 0); }
  [[nodiscard]] const TraceBucket& at(std::size_t i) const {
    return i < ring.size() ? ring[i] : *tail;
  }
  [[nodiscard]] std::size_t lower(double t) const {
    return searchIndex(size(), t, false, [this](std::size_t i) { return at(i).firstTS(); });
  }
  [[nodiscard]] std::size_t upper(double t) const {
    return searchIndex(size(), t, true, [this](std::size_t i) { return at(i).firstTS(); });
  }
};

}  // namespace

void TraceBucket::fold(const TraceBucket& other) {
  if (other.min.value < min.value) min = other.min;
  if (other.max.value > max.value) max = other.max;
}

TraceBuffer::TraceBuffer(const TraceBufferLimits& limits)
    : m_limits{std::max<std::size_t>(limits.rawCapacity, 1),
               std::max<std::size_t>(limits.levelCapacity, 1), std::max(limits.levels, 1)},
      m_raw(m_limits.rawCapacity) {
  for (int l = 0; l < m_limits.levels; ++l) m_levels.emplace_back(m_limits.levelCapacity);
  m_partial.resize(static_cast<std::size_t>(m_limits.levels));
  m_partialCount.assign(static_cast<std::size_t>(m_limits.levels), 0);
}

bool TraceBuffer::append(double tS, double value) {
  if (!std::isfinite(tS) || !std::isfinite(value) || (m_count > 0 && tS < m_lastTS)) return false;
  if (m_count == 0) m_firstTS = tS;
  m_lastTS = tS;
  ++m_count;
  m_raw.push({tS, value});
  TraceBucket carry{{tS, value}, {tS, value}};
  for (std::size_t k = 0; k < m_levels.size(); ++k) {
    if (m_partialCount[k] == 0) {
      m_partial[k] = carry;
    } else {
      m_partial[k].fold(carry);
    }
    if (++m_partialCount[k] < kFactor) break;
    m_levels[k].push(m_partial[k]);
    carry = m_partial[k];
    m_partialCount[k] = 0;
  }
  return true;
}

void TraceBuffer::clear() {
  m_raw.clear();
  for (auto& level : m_levels) level.clear();
  std::fill(m_partialCount.begin(), m_partialCount.end(), 0);
  m_count = 0;
  m_firstTS = m_lastTS = 0.0;
}

std::size_t TraceBuffer::memoryBytes() const {
  std::size_t bytes = m_raw.bytes() + m_partial.capacity() * sizeof(TraceBucket) +
                      m_partialCount.capacity() * sizeof(std::size_t);
  for (const auto& level : m_levels) bytes += level.bytes();
  return bytes;
}

std::size_t TraceBuffer::levelSize(int level) const {
  if (level < 1 || level > m_limits.levels) return 0;
  return m_levels[static_cast<std::size_t>(level - 1)].size();
}

TraceBucket TraceBuffer::bucket(int level, std::size_t index) const {
  if (index >= levelSize(level)) return {};
  return m_levels[static_cast<std::size_t>(level - 1)][index];
}

// The samples after the last complete bucket of `level`, as one bucket.
std::optional<TraceBucket> TraceBuffer::tail(int level) const {
  std::optional<TraceBucket> merged;
  for (std::size_t k = 0; k < static_cast<std::size_t>(level); ++k) {
    if (m_partialCount[k] == 0) continue;
    if (merged) {
      merged->fold(m_partial[k]);
    } else {
      merged = m_partial[k];
    }
  }
  return merged;
}

double TraceBuffer::levelStartS(int level) const {
  if (level == 0) return m_raw.empty() ? kInf : m_raw[0].tS;
  const auto& ring = m_levels[static_cast<std::size_t>(level - 1)];
  if (!ring.empty()) return ring[0].firstTS();
  const auto t = tail(level);
  return t ? t->firstTS() : kInf;
}

std::size_t TraceBuffer::countIn(int level, double fromS, double toS) const {
  if (level == 0) {
    auto key = [this](std::size_t i) { return m_raw[i].tS; };
    return searchIndex(m_raw.size(), toS, true, key) - searchIndex(m_raw.size(), fromS, false, key);
  }
  const LevelView view{m_levels[static_cast<std::size_t>(level - 1)], tail(level)};
  return view.upper(toS) - view.lower(fromS);
}

void TraceBuffer::visible(double t0S, double t1S, std::size_t columns,
                          std::vector<TracePoint>& out) const {
  out.clear();
  if (m_count == 0 || !std::isfinite(t0S) || !std::isfinite(t1S) || t1S < t0S) return;
  columns = std::max<std::size_t>(columns, 1);
  // Newest segment first: the finest level that fits the budget over the span it still holds,
  // then coarser levels for what it has forgotten.
  std::vector<Segment> segments;
  double toS = t1S;
  int minLevel = 0;
  while (true) {
    int chosen = m_limits.levels;
    for (int l = minLevel; l <= m_limits.levels; ++l) {
      const double start = levelStartS(l);
      if (start > toS) continue;
      // Raw: up to 2 samples a column. Buckets: up to 2 a column, so with ×4 levels there are
      // 1/2 to 2 a column; coarser than that, the line between one bucket's extremes and the
      // next would draw a sawtooth several pixels wide where the data has a filled envelope.
      const std::size_t budget = 2 * columns;
      if (countIn(l, std::max(t0S, start), toS) <= budget) {
        chosen = l;
        break;
      }
    }
    const double start = levelStartS(chosen);
    const double fromS = std::max(t0S, start);
    segments.push_back({chosen, fromS, toS});
    if (fromS <= t0S || start <= m_firstTS || chosen == m_limits.levels) break;
    toS = fromS;
    minLevel = chosen + 1;
  }
  for (std::size_t i = segments.size(); i-- > 0;) {
    const Segment& s = segments[i];
    const bool before = i + 1 == segments.size();
    const bool after = i == 0;
    if (s.level == 0) {
      emitRaw(s.fromS, s.toS, before, after, out);
    } else {
      emitLevel(s.level, s.fromS, s.toS, before, after, out);
    }
  }
}

void TraceBuffer::emitRaw(double fromS, double toS, bool before, bool after,
                          std::vector<TracePoint>& out) const {
  auto key = [this](std::size_t i) { return m_raw[i].tS; };
  const std::size_t n = m_raw.size();
  std::size_t i0 = searchIndex(n, fromS, false, key);
  if (before && i0 > 0) --i0;
  std::size_t i1 =
      after ? std::min(searchIndex(n, toS, true, key) + 1, n) : searchIndex(n, toS, false, key);
  for (std::size_t i = i0; i < i1; ++i) pushPoint(out, m_raw[i]);
}

void TraceBuffer::emitLevel(int level, double fromS, double toS, bool before, bool after,
                            std::vector<TracePoint>& out) const {
  const LevelView view{m_levels[static_cast<std::size_t>(level - 1)], tail(level)};
  const std::size_t n = view.size();
  std::size_t i0 = view.lower(fromS);
  if (before && i0 > 0) --i0;
  const std::size_t i1 = after ? std::min(view.upper(toS) + 1, n) : view.lower(toS);
  for (std::size_t i = i0; i < i1; ++i) {
    const TraceBucket& b = view.at(i);
    const TracePoint& first = b.min.tS <= b.max.tS ? b.min : b.max;
    const TracePoint& second = b.min.tS <= b.max.tS ? b.max : b.min;
    // A coarse segment stops where the finer one after it starts.
    if (!after && first.tS >= toS) break;
    pushPoint(out, first);
    if (second.tS != first.tS && (after || second.tS < toS)) pushPoint(out, second);
  }
  // The line ends on the newest sample, not on the tail bucket's last extreme.
  if (after && i1 == n && !m_raw.empty()) pushPoint(out, m_raw.back());
}

std::optional<TracePoint> TraceBuffer::nearest(double tS) const {
  if (m_count == 0 || std::isnan(tS)) return std::nullopt;
  const double t = std::max(tS, m_firstTS);
  auto closer = [tS](const TracePoint& a, const TracePoint& b) {
    return std::abs(a.tS - tS) <= std::abs(b.tS - tS) ? a : b;
  };
  if (levelStartS(0) <= t) {
    const std::size_t i =
        searchIndex(m_raw.size(), tS, false, [this](std::size_t k) { return m_raw[k].tS; });
    if (i == 0) return m_raw[0];
    if (i == m_raw.size()) return m_raw.back();
    return closer(m_raw[i - 1], m_raw[i]);
  }
  for (int l = 1; l <= m_limits.levels; ++l) {
    if (levelStartS(l) > t && l < m_limits.levels) continue;
    const LevelView view{m_levels[static_cast<std::size_t>(l - 1)], tail(l)};
    if (view.size() == 0) continue;
    const std::size_t up = view.upper(tS);
    const std::size_t i = up == 0 ? 0 : up - 1;
    TracePoint best = closer(view.at(i).min, view.at(i).max);
    if (i + 1 < view.size()) best = closer(best, closer(view.at(i + 1).min, view.at(i + 1).max));
    return best;
  }
  return std::nullopt;
}

}  // namespace ps
