#include "experiment/spread.h"

#include <cmath>
#include <sstream>

namespace ps {

std::string SpreadCase::label() const {
  std::ostringstream s;
  s << controllerName(kind);
  if (kind == ControllerKind::kReset) s << " t" << resetTuning;
  if (kind == ControllerKind::kSwitchingPlus) s << " (ours)";
  s << " @ " << payloadNm << " Nm";
  return s.str();
}

int easyDirection(const Scenario& scenario) {
  const double residualA = scenario.compensationA - scenario.plant.gravityA;
  // Below a milliampere the residual moves nothing a count's friction would notice.
  if (std::abs(residualA) < 1e-3) return 0;
  return residualA > 0 ? 1 : -1;
}

bool SpreadOutcome::fromEasySide() const {
  if (easyDirection == 0 || side == ApproachSide::kAll) return false;
  return (side == ApproachSide::kFromBelow) == (easyDirection > 0);
}

std::vector<double> farSpreadStartsDeg() {
  std::vector<double> starts;
  for (double magnitude : {0.2, 0.5, 1.0, 2.0, 5.0})
    for (double sign : {1.0, -1.0}) starts.push_back(sign * magnitude);
  return starts;
}

SpreadOutcome summarizeSpread(const SpreadCase& spreadCase, int easy,
                              const std::vector<SpreadRun>& runs, double setpointDeg,
                              ApproachSide side) {
  SpreadOutcome o;
  o.spreadCase = spreadCase;
  o.side = side;
  o.easyDirection = easy;
  std::vector<double> times, trueTimes, finals, jumps;
  for (const SpreadRun& run : runs) {
    if (side == ApproachSide::kFromBelow && !(run.theta0Deg < setpointDeg)) continue;
    if (side == ApproachSide::kFromAbove && !(run.theta0Deg > setpointDeg)) continue;
    const Metrics& m = run.metrics;
    ++o.runs;
    if (m.settled) {
      ++o.settled;
      times.push_back(*m.settlingTimeS);
    } else if (m.hunting) {
      ++o.huntingWhereUnsettled;
    }
    o.hunting += m.hunting ? 1 : 0;
    o.onTarget += m.onTarget ? 1 : 0;
    if (m.settledTrue) {
      ++o.truthRuns;
      o.settledTrue += *m.settledTrue ? 1 : 0;
      if (*m.settledTrue != m.settled) o.disagreements.push_back(run);
      if (m.settlingTimeTrueS) trueTimes.push_back(*m.settlingTimeTrueS);
    }
    finals.push_back(std::abs(m.finalErrorCounts));
    jumps.push_back(m.jumps);
  }
  if (!times.empty()) {
    o.medianSettlingS = quantile(times, 0.5);
    o.p90SettlingS = quantile(times, 0.9);
  }
  if (!trueTimes.empty()) o.medianSettlingTrueS = quantile(trueTimes, 0.5);
  if (!finals.empty()) {
    o.medianAbsFinalErrorCounts = quantile(finals, 0.5);
    o.medianJumps = quantile(jumps, 0.5);
  }
  return o;
}

SpreadOutcome SpreadCaseRuns::outcome(ApproachSide side) const {
  const ControllerSpec& c = scenario.controller;
  return summarizeSpread({c.kind, c.resetTuning, scenario.payloadNm}, easyDirection(scenario), runs,
                         scenario.setpointDeg, side);
}

std::vector<SpreadCaseRuns> runSpreadCases(const std::vector<Scenario>& cases,
                                           const SpreadOptions& options) {
  const std::vector<double>& starts = options.startsDeg;
  std::vector<Scenario> all;
  for (const Scenario& c : cases)
    for (double start : starts)
      for (int k = 0; k < options.seeds; ++k) {
        Scenario s = c;
        s.theta0Deg = start;
        s.seed = options.firstSeed + static_cast<std::uint64_t>(k);
        all.push_back(s);
      }
  std::vector<char> finished(all.size(), 1);
  int done = 0;
  const auto onDone = [&](int index) {
    // A run cut short by the cancel flag is not a run of the spread.
    if (options.cancel && options.cancel->load()) {
      finished[static_cast<std::size_t>(index)] = 0;
      return;
    }
    if (options.onProgress) options.onProgress(++done, static_cast<int>(all.size()));
  };
  const std::vector<RunResult> results =
      runScenarios(all, {false, options.cancel}, options.threads, onDone);
  std::vector<SpreadCaseRuns> out;
  const std::size_t perCase = starts.size() * static_cast<std::size_t>(options.seeds);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    SpreadCaseRuns caseRuns;
    caseRuns.scenario = cases[c];
    for (std::size_t k = c * perCase; k < (c + 1) * perCase; ++k)
      if (finished[k]) caseRuns.runs.push_back({all[k].theta0Deg, all[k].seed, results[k].metrics});
    out.push_back(std::move(caseRuns));
  }
  return out;
}

std::vector<SpreadOutcome> runSpread(const std::vector<Scenario>& cases,
                                     const SpreadOptions& options) {
  std::vector<SpreadOutcome> outcomes;
  for (const SpreadCaseRuns& c : runSpreadCases(cases, options)) outcomes.push_back(c.outcome());
  return outcomes;
}

std::vector<SpreadCaseRuns> runFigureSpread(PaperFigure figure, const PaperSetup& setup,
                                            const SpreadOptions& options) {
  SpreadOptions resolved = options;
  if (resolved.startsDeg.empty())
    resolved.startsDeg = figure == PaperFigure::kFig11 ? farSpreadStartsDeg() : spreadStartsDeg();
  return runSpreadCases(paperScenarios(figure, setup), resolved);
}

std::vector<SpreadOutcome> runSpread(PaperFigure figure, const PaperSetup& setup,
                                     const SpreadOptions& options) {
  std::vector<SpreadOutcome> outcomes;
  for (const SpreadCaseRuns& c : runFigureSpread(figure, setup, options))
    outcomes.push_back(c.outcome());
  return outcomes;
}

}  // namespace ps
