#pragma once
// What every bench shares: order statistics of repeated timings, wall-clock timing, resident
// memory and the machine's description (docs/performance.md quotes them).
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "version/version.h"

namespace ps::bench {

struct Stats {
  double median = 0.0;
  double p99 = 0.0;
  double min = 0.0;
  double max = 0.0;
};

[[nodiscard]] Stats statsOf(std::vector<double> values);  // values must not be empty
// "  <what> p50 … p99 … max … ms (n = …)", the latency line every bench prints; nothing when
// values is empty but the count.
void printLatencyMs(const char* what, const std::vector<double>& values);

// Wall time of fn in seconds; what fn returns is destroyed after the clock stops.
template <typename Fn>
double wallS(Fn&& fn) {
  const auto start = std::chrono::steady_clock::now();
  const auto kept = std::forward<Fn>(fn)();
  const auto stop = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(stop - start).count();
}

[[nodiscard]] long long residentBytes();  // VmRSS of this process, -1 when unknown
[[nodiscard]] std::string cpuModel();
using ps::compilerName;  // core/version/version.h

struct LinearFit {
  double slope = 0.0;
  double r2 = 0.0;
};

// Least-squares line through (x, y) points; at least two distinct x.
[[nodiscard]] LinearFit fitLine(const std::vector<std::pair<double, double>>& points);

}  // namespace ps::bench
