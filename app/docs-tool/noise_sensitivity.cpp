#include "docs-tool/noise_sensitivity.h"

#include <QTextStream>
#include <algorithm>
#include <cmath>
#include <vector>

#include "experiment/runner.h"
#include "experiment/spread.h"

namespace ps {

namespace {

struct NoiseRow {
  int runs = 0;
  int settled = 0;
  std::vector<double> settlingS;
  int restingOnTarget = 0;  // true final angle on the target count
  int restingOneOff = 0;
};

NoiseRow runNoiseRow(const PaperSetup& setup, int seeds) {
  std::vector<Scenario> scenarios;
  for (double start : spreadStartsDeg())
    for (int seed = 1; seed <= seeds; ++seed) {
      Scenario s = makeScenario(setup, ControllerKind::kSwitching, 0, kNominalPayloadNm, start);
      s.seed = static_cast<std::uint64_t>(seed);
      scenarios.push_back(s);
    }
  const std::vector<RunResult> results = runScenarios(scenarios, {false, nullptr});
  NoiseRow row;
  for (const RunResult& r : results) {
    ++row.runs;
    if (r.metrics.settled) {
      ++row.settled;
      row.settlingS.push_back(*r.metrics.settlingTimeS);
    }
    const double offCounts = std::abs(*r.metrics.finalErrorTrueCounts);  // simulated: known
    if (offCounts == 0) ++row.restingOnTarget;
    if (offCounts == 1) ++row.restingOneOff;
  }
  std::sort(row.settlingS.begin(), row.settlingS.end());
  return row;
}

QString percent(int part, int whole) {
  return QStringLiteral("%1 %").arg(whole ? 100.0 * part / whole : 0.0, 0, 'f', 0);
}

struct NoiseVariant {
  QString label;
  PaperSetup setup;
};

QString noiseTable(const QString& firstColumn, const std::vector<NoiseVariant>& variants,
                   int seeds) {
  QString md;
  QTextStream out(&md);
  out << "| " << firstColumn
      << " | settled | median settling [s] | true shaft at rest on the target count | one count "
         "off | two or more off |\n|---|---|---|---|---|---|\n";
  for (const NoiseVariant& v : variants) {
    const NoiseRow row = runNoiseRow(v.setup, seeds);
    const QString median = row.settlingS.empty()
                               ? QStringLiteral("–")
                               : QString::number(row.settlingS[row.settlingS.size() / 2], 'f', 1);
    out << "| " << v.label << " | " << row.settled << "/" << row.runs << " ("
        << percent(row.settled, row.runs) << ") | " << median << " | "
        << percent(row.restingOnTarget, row.runs) << " | " << percent(row.restingOneOff, row.runs)
        << " | " << percent(row.runs - row.restingOnTarget - row.restingOneOff, row.runs) << " |\n";
  }
  return md;
}

}  // namespace

QString switchingNoiseSensitivity(const PaperSetup& setup, int seeds) {
  const double tableTwoCounts = setup.encoder.standstillStdDeg / kCountDeg;
  std::vector<NoiseVariant> variants;
  // Below 1/√12 ≈ 0.29 counts (quantization alone) the flicker model has no noise to add.
  for (double stdCounts : {0.0, 0.30, 0.40, 0.50, 0.60, 0.70, tableTwoCounts}) {
    PaperSetup variant = setup;
    variant.encoder.noiseEnabled = stdCounts > 0.0;
    if (stdCounts > 0.0) variant.encoder.standstillStdDeg = stdCounts * kCountDeg;
    variants.push_back({stdCounts == 0.0 ? QStringLiteral("none (quantization only)")
                                         : QString::number(stdCounts, 'f', 2) +
                                               (stdCounts == tableTwoCounts ? " (Table II)" : ""),
                        variant});
  }
  return noiseTable(QStringLiteral("encoder standstill std [counts]"), variants, seeds);
}

QString switchingFlickerHoldSensitivity(const PaperSetup& setup, int seeds) {
  std::vector<NoiseVariant> variants;
  for (double holdS : {0.0, 0.2, 0.5, 1.0, 2.0, 5.0, 20.0}) {
    PaperSetup variant = setup;
    variant.encoder.flickerHoldS = holdS;
    variants.push_back({holdS == 0.0 ? QStringLiteral("white (a new draw every reading)")
                                     : QString::number(holdS, 'g', 3),
                        variant});
  }
  return noiseTable(QStringLiteral("mean flicker hold [s], Table II std"), variants, seeds);
}

}  // namespace ps
