#include "bench_stats.h"

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace ps::bench {

Stats statsOf(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  const double median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  // Nearest-rank percentile: the smallest value with at least 99 % of the values at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n)));
  return {median, values[std::max<std::size_t>(rank, 1) - 1], values.front(), values.back()};
}

long long residentBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6)) * 1024;  // "… kB"
  return -1;
}

std::string cpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  return "unknown";
}

LinearFit fitLine(const std::vector<std::pair<double, double>>& points) {
  double mx = 0.0, my = 0.0;
  for (const auto& [x, y] : points) {
    mx += x;
    my += y;
  }
  const auto n = static_cast<double>(points.size());
  mx /= n;
  my /= n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (const auto& [x, y] : points) {
    sxy += (x - mx) * (y - my);
    sxx += (x - mx) * (x - mx);
    syy += (y - my) * (y - my);
  }
  return {sxy / sxx, syy > 0.0 ? (sxy * sxy) / (sxx * syy) : 1.0};
}

void printLatencyMs(const char* what, const std::vector<double>& values) {
  if (values.empty()) {
    std::printf("  %-44s (n = 0)\n", what);
    return;
  }
  const Stats s = statsOf(values);
  std::printf("  %-44s p50 %7.3f  p99 %7.3f  max %7.3f ms  (n = %zu)\n", what, s.median, s.p99,
              s.max, values.size());
}

}  // namespace ps::bench
