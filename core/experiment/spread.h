#pragma once
// Judges a paper scenario over a spread of starts and seeds instead of one run: each case of a
// figure (controller, tuning, payload) is run from every start with every seed.
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "experiment/paper_scenarios.h"
#include "experiment/rates.h"
#include "experiment/runner.h"

namespace ps {

struct SpreadCase {
  ControllerKind kind;
  int resetTuning = 0;
  double payloadNm = kNominalPayloadNm;
  [[nodiscard]] std::string label() const;  // e.g. "reset t2 @ 411.85 Nm"
};

// One run of a spread, kept as its metrics only.
struct SpreadRun {
  double theta0Deg = 0.0;
  std::uint64_t seed = 1;
  Metrics metrics;
};

// The direction of the last approach from a start: towards +θ from below the setpoint.
enum class ApproachSide { kAll, kFromBelow, kFromAbove };

// Where the gravity residual (compensation − payload gravity) helps: +1 when it pushes +θ (an
// approach from below is then the easy one), −1 towards −θ, 0 when there is none.
[[nodiscard]] int easyDirection(const Scenario& scenario);

struct SpreadOutcome {
  SpreadCase spreadCase;
  ApproachSide side = ApproachSide::kAll;
  int easyDirection = 0;  // of the case's payload, see easyDirection()
  int runs = 0;
  int settled = 0;                        // on the estimated count
  int settledTrue = 0;                    // on the true count, over the runs that know it
  int truthRuns = 0;                      // runs with the true angle (the simulation: all)
  int onTarget = 0;                       // estimated count at the end is the target
  int hunting = 0;                        // all runs
  int huntingWhereUnsettled = 0;          // unsettled runs in which hunting was detected
  std::optional<double> medianSettlingS;  // over settled runs
  std::optional<double> p90SettlingS;
  std::optional<double> medianSettlingTrueS;  // on the true count, over the runs it settled
  double medianAbsFinalErrorCounts = 0.0;
  double medianJumps = 0.0;
  std::vector<SpreadRun> disagreements;  // settled on the estimate ≠ settled on the truth
  [[nodiscard]] double settledRate() const { return runs ? double(settled) / runs : 0.0; }
  [[nodiscard]] bool fromEasySide() const;  // a one-sided outcome whose approach is the easy one
};

// The summary of a case's runs, those of `side` only (runs with θ0 at the setpoint count as
// neither side).
[[nodiscard]] SpreadOutcome summarizeSpread(const SpreadCase& spreadCase, int easyDirection,
                                            const std::vector<SpreadRun>& runs, double setpointDeg,
                                            ApproachSide side = ApproachSide::kAll);

struct SpreadOptions {
  int seeds = 3;  // seeds firstSeed..firstSeed+seeds−1 for every start
  std::uint64_t firstSeed = 1;
  std::vector<double> startsDeg;  // empty: spreadStartsDeg(), or the far starts for fig11
  unsigned threads = 0;           // 0: all cores
  // Once set, the runs under way stop and the rest do not start; only finished runs are kept.
  const std::atomic<bool>* cancel = nullptr;
  // Runs finished so far and in all, called from the worker threads one at a time.
  std::function<void(int done, int total)> onProgress;
};

[[nodiscard]] std::vector<double> farSpreadStartsDeg();

// Every case's runs, from every start with every seed (options.startsDeg must not be empty),
// in the cases' order; the same options give the same runs whatever the thread count.
struct SpreadCaseRuns {
  Scenario scenario;  // the case (its θ0 and seed are the first run's)
  std::vector<SpreadRun> runs;
  [[nodiscard]] SpreadOutcome outcome(ApproachSide side = ApproachSide::kAll) const;
};
[[nodiscard]] std::vector<SpreadCaseRuns> runSpreadCases(const std::vector<Scenario>& cases,
                                                         const SpreadOptions& options);

// Overall outcomes, in the cases' order.
[[nodiscard]] std::vector<SpreadOutcome> runSpread(const std::vector<Scenario>& cases,
                                                   const SpreadOptions& options);

// The spread of one figure; outcomes in the figure's case order.
[[nodiscard]] std::vector<SpreadCaseRuns> runFigureSpread(PaperFigure figure,
                                                          const PaperSetup& setup,
                                                          const SpreadOptions& options = {});
[[nodiscard]] std::vector<SpreadOutcome> runSpread(PaperFigure figure, const PaperSetup& setup,
                                                   const SpreadOptions& options = {});

}  // namespace ps
