#pragma once
// The batch runner's measurements (docs/performance.md §1–3), each a plain result the report
// prints as text or JSON.
#include <string>
#include <vector>

#include "bench_stats.h"
#include "experiment/paper_scenarios.h"
#include "experiment/runner.h"

namespace ps::bench {

inline constexpr double kRequiredRealTimeRatio = 2000.0;
inline constexpr double kRequiredFigWallS = 1.0;
inline constexpr double kRequiredBytesPerSample = 100.0;
inline constexpr double kRequiredLinearR2 = 0.99;
inline constexpr unsigned kFigThreads = 2;

// Every effect of the simulated rig on: the preset's own levels when it has them, else the
// paper-rig levels. Returns what had to be switched on.
[[nodiscard]] std::vector<std::string> forceEffectsOn(PaperSetup& setup);

struct ControllerRow {
  std::string name;
  ControllerKind kind;
  int resetTuning;
  Stats wall;
  std::size_t samples = 0;
  Metrics metrics;
};

struct MemoryPoint {
  double durationS = 0.0;
  std::size_t samples = 0;
  double containerBytes = 0.0;  // log.capacity() * sizeof(Sample)
  double rssDeltaBytes = 0.0;   // median over repeats, result alive
};

struct MemoryResult {
  std::vector<MemoryPoint> points;
  int repeats = 0;
  double noLogDurationS = 0.0;
  double noLogRssDeltaBytes = 0.0;  // the longest run without its log: the growth is the log's
  LinearFit container;
  LinearFit rss;
  [[nodiscard]] bool pass() const;
};

struct FigureResult {
  std::vector<std::string> names;
  Stats wallThreads;  // on kFigThreads
  Stats wallOneThread;
  [[nodiscard]] bool pass() const { return wallThreads.median < kRequiredFigWallS; }
};

// A scenario of the setup at the nominal payload; exits with a message if it does not validate.
[[nodiscard]] Scenario benchScenario(const PaperSetup& setup, ControllerKind kind, int tuning);

[[nodiscard]] MemoryResult measureMemory(const PaperSetup& setup, bool quick, int repeat);
[[nodiscard]] std::vector<ControllerRow> measureControllers(const PaperSetup& setup, int repeat);
[[nodiscard]] FigureResult measureFigures(const PaperSetup& setup, int repeat);

}  // namespace ps::bench
