// positioner-study-bench (docs/performance.md, "Studies"):
//   (default)  the wall time of a 1000-run study: switching and pid at 411.85 Nm, 50 starts from
//              -0.05 to 0.05 deg, seeds 1..10, 150 s runs on paper-rig;
//   --grid     the wall time of a gain-grid study: switching over 10 k_p x 10 k_i around Table
//              III at its k_d, 16 starts, seeds 1..3, 150 s runs (the cells that break
//              Assumption 1 are not run);
//   --plan F   the wall time of the study plan file F (docs/studies.md), e.g.
//              bench/study/grid-4800.json: a 10 x 10 grid whose 100 cells are all allowed;
//   --memory   the heap a study's kept summaries take per run, counted by this program's own
//              operator new: the peak growth while runStudy runs and what its result keeps.
// Both timings over --repeat repeats on --threads threads.
#include <QCoreApplication>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

#include "devices/formats/presets.h"
#include "devices/formats/study_plan.h"
#include "experiment/study.h"
#include "version/version.h"

namespace {

// Heap bytes in use and their peak, over every operator new of the program.
std::atomic<long long> g_heapBytes{0};
std::atomic<long long> g_heapPeak{0};
constexpr std::size_t kHeader = alignof(std::max_align_t);  // keeps the size before the block

void* countedNew(std::size_t size) {
  void* block = std::malloc(size + kHeader);
  if (!block) throw std::bad_alloc();
  *static_cast<std::size_t*>(block) = size;
  const long long now = g_heapBytes += static_cast<long long>(size);
  long long peak = g_heapPeak.load(std::memory_order_relaxed);
  while (now > peak && !g_heapPeak.compare_exchange_weak(peak, now)) {
  }
  return static_cast<char*>(block) + kHeader;
}

void countedDelete(void* p) noexcept {
  if (!p) return;
  void* block = static_cast<char*>(p) - kHeader;
  g_heapBytes -= static_cast<long long>(*static_cast<std::size_t*>(block));
  std::free(block);
}

}  // namespace

void* operator new(std::size_t size) { return countedNew(size); }
void* operator new[](std::size_t size) { return countedNew(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedNew(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return operator new(size, std::nothrow);
}
void operator delete(void* p) noexcept { countedDelete(p); }
void operator delete[](void* p) noexcept { countedDelete(p); }
void operator delete(void* p, std::size_t) noexcept { countedDelete(p); }
void operator delete[](void* p, std::size_t) noexcept { countedDelete(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { countedDelete(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { countedDelete(p); }

namespace {

int optionValue(const QStringList& args, const char* name, int fallback) {
  const qsizetype at = args.indexOf(QLatin1String(name));
  if (at < 0) return fallback;
  bool ok = false;
  const int value = at + 1 < args.size() ? args[at + 1].toInt(&ok) : 0;
  if (!ok || value < 1) {
    std::fprintf(stderr, "positioner-study-bench: %s needs a positive integer\n", name);
    std::exit(2);
  }
  return value;
}

ps::ControllerSpec tableIII(const ps::PaperSetup& setup, ps::ControllerKind kind) {
  return ps::makeScenario(setup, kind, 0, ps::kNominalPayloadNm, 0.0).controller;
}

// switching and pid, 50 starts (or `starts`), seeds 1..10.
ps::StudyPlan twoControllerPlan(const ps::PaperSetup& setup, int starts, double durationS) {
  ps::StudyPlan plan;
  for (ps::ControllerKind kind : {ps::ControllerKind::kSwitching, ps::ControllerKind::kPid})
    plan.controllers.push_back(tableIII(setup, kind));
  plan.startRange = ps::StartRange{-0.05, 0.05, starts};
  plan.firstSeed = 1;
  plan.lastSeed = 10;
  plan.durationS = durationS;
  return plan;
}

// k_p 15..33 and k_i 2.5..7 at Table III's k_d = 0.2: the cells with k_p·k_d ≤ k_i break
// Assumption 1.
ps::StudyPlan gridPlan(const ps::PaperSetup& setup) {
  ps::StudyPlan plan;
  plan.controllers.push_back(tableIII(setup, ps::ControllerKind::kSwitching));
  ps::GainGrid grid;
  grid.rows.gain = 0;
  grid.columns.gain = 1;
  for (int k = 0; k < 10; ++k) {
    grid.rows.values.push_back(15.0 + 2.0 * k);
    grid.columns.values.push_back(2.5 + 0.5 * k);
  }
  plan.grid = grid;
  plan.startRange = ps::StartRange{-0.05, 0.05, 16};
  plan.firstSeed = 1;
  plan.lastSeed = 3;
  plan.durationS = 150.0;
  return plan;
}

void timeStudies(const ps::StudyPlan& plan, const ps::PaperSetup& setup, unsigned threads,
                 int repeat, const char* what) {
  ps::StudyOptions options;
  options.threads = threads;
  std::vector<double> seconds;
  int runs = 0;
  for (int k = 0; k < repeat; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const ps::StudyResult result = ps::runStudy(plan, setup, options);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    runs = result.runsDone;
    std::printf("repeat %d: %d runs in %.2f s (", k + 1, result.runsDone, seconds.back());
    if (plan.grid) {
      int allowed = 0, settled = 0;
      for (const ps::StudyCell& cell : result.cells) {
        allowed += cell.allowed() ? 1 : 0;
        settled += cell.outcome.settled;
      }
      std::printf("%d of %zu cells allowed, so %d of %zu runs; settled %d/%d)\n", allowed,
                  result.cells.size(), result.runsTotal,
                  result.cells.size() * plan.resolvedStartsDeg().size() *
                      static_cast<std::size_t>(plan.lastSeed - plan.firstSeed + 1),
                  settled, result.runsDone);
    } else {
      std::printf("switching settled %d/%d, pid %d/%d)\n", result.cells[0].outcome.settled,
                  result.cells[0].outcome.runs, result.cells[1].outcome.settled,
                  result.cells[1].outcome.runs);
    }
  }
  const auto [low, high] = std::minmax_element(seconds.begin(), seconds.end());
  std::printf("%s: %d runs of 150 s on %u threads: %.2f-%.2f s wall over %d repeats\n", what, runs,
              threads, *low, *high, repeat);
}

// Heap per run of a study's result: its peak growth while running and what it keeps, for two
// sizes (the slope between them leaves out what does not grow with the runs). The runs are 2 s:
// a run keeps its summary only, whatever its length.
void measureMemory(const ps::PaperSetup& setup, unsigned threads) {
  ps::StudyOptions options;
  options.threads = threads;
  std::printf("sizeof(SpreadRun) %zu B, sizeof(Metrics) %zu B\n", sizeof(ps::SpreadRun),
              sizeof(ps::Metrics));
  long long lastPeak = 0, lastKept = 0;
  int lastRuns = 0;
  for (int starts : {50, 250}) {
    const ps::StudyPlan plan = twoControllerPlan(setup, starts, 2.0);
    const long long before = g_heapBytes.load();
    g_heapPeak = before;
    const ps::StudyResult result = ps::runStudy(plan, setup, options);
    const long long peak = g_heapPeak.load() - before;
    const long long kept = g_heapBytes.load() - before;
    const int runs = result.runsDone;
    std::printf("%d runs: peak growth %lld B (%.0f B/run), result keeps %lld B (%.0f B/run)\n",
                runs, peak, double(peak) / runs, kept, double(kept) / runs);
    if (lastRuns > 0)
      std::printf("per added run: peak %.0f B, kept %.0f B\n",
                  double(peak - lastPeak) / (runs - lastRuns),
                  double(kept - lastKept) / (runs - lastRuns));
    lastPeak = peak;
    lastKept = kept;
    lastRuns = runs;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (ps::isVersionRequest(argc, argv)) return ps::printVersion("positioner-study-bench");
  QCoreApplication app(argc, argv);
  const QStringList args = QCoreApplication::arguments();
  const int repeat = optionValue(args, "--repeat", 3);
  const auto threads = static_cast<unsigned>(
      optionValue(args, "--threads", static_cast<int>(std::thread::hardware_concurrency())));
  const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
  if (!presets.error.isEmpty()) {
    std::fprintf(stderr, "positioner-study-bench: %s\n", qPrintable(presets.error));
    return 1;
  }
  const ps::PaperSetup setup = presets.catalog.paperSetup("paper-rig");
  if (const qsizetype at = args.indexOf(QLatin1String("--plan")); at >= 0) {
    const ps::StudyPlanLoad load = ps::loadStudyPlanFile(args.value(at + 1), presets.catalog);
    if (!load.plan) {
      std::fprintf(stderr, "positioner-study-bench: %s\n", qPrintable(load.error));
      return 2;
    }
    timeStudies(*load.plan, presets.catalog.paperSetup(load.plan->plantPreset), threads, repeat,
                qPrintable(args.value(at + 1)));
  } else if (args.contains(QLatin1String("--memory"))) {
    measureMemory(setup, threads);
  } else if (args.contains(QLatin1String("--grid"))) {
    timeStudies(gridPlan(setup), setup, threads, repeat, "10 x 10 gain grid");
  } else {
    timeStudies(twoControllerPlan(setup, 50, 150.0), setup, threads, repeat, "1000-run study");
  }
  return 0;
}
