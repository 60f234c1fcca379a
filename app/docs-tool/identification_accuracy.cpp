#include "docs-tool/identification_accuracy.h"

#include <QTextStream>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "identification/identification.h"
#include "identification/sweep_simulation.h"

namespace ps {

namespace {

using Errors = std::array<double, kFrictionParameterCount>;

// The fit of one sweep under one error model.
struct FitOutcome {
  bool ok = false;
  Errors relative{};   // fitted / true − 1
  Errors halfWidth{};  // of the 95 % interval, relative to the truth
  std::array<bool, kFrictionParameterCount> covered{};
};

// Each sweep fitted twice from the same points: with the drift error model (the default) and
// with independent errors (the fit before it).
struct SweepOutcome {
  FitOutcome drift, independent;
};

FitOutcome outcomeOf(const FrictionFitResult& fit, const FrictionModel& truth) {
  FitOutcome o;
  o.ok = fit.ok;
  const FrictionVector want = truth.toVector();
  for (std::size_t c = 0; c < kFrictionParameterCount; ++c) {
    const FittedParameter& p = fit.parameters[c];
    const double w = want[static_cast<Eigen::Index>(c)];
    o.relative[c] = p.value / w - 1.0;
    o.halfWidth[c] = 0.5 * (p.ciHigh - p.ciLow) / std::abs(w);
    o.covered[c] = p.ciLow <= w && w <= p.ciHigh;
  }
  return o;
}

SweepOutcome sweepOnce(const PlantParams& plant, const EncoderParams& encoder,
                       const SweepPlan& plan, const FrictionModel& truth, std::uint64_t seed) {
  const std::vector<FrictionObservation> observations =
      frictionObservations(runVelocitySweep(plan, plant, encoder, seed).points);
  FrictionFitOptions independent;
  independent.errorModel = FitErrorModel::kIndependent;
  return {outcomeOf(fitFriction(observations), truth),
          outcomeOf(fitFriction(observations, independent), truth)};
}

struct AccuracyRow {
  int runs = 0;
  int refused = 0;
  Errors rms{};                                        // relative, over the accepted fits
  Errors worst{};                                      // largest |relative error|
  std::array<int, kFrictionParameterCount> covered{};  // 95 % interval holds the truth
  Errors medianHalfWidth{};                            // relative to the truth
};

AccuracyRow summarize(const std::vector<FitOutcome>& outcomes) {
  AccuracyRow row;
  row.runs = static_cast<int>(outcomes.size());
  std::array<std::vector<double>, kFrictionParameterCount> widths;
  for (const FitOutcome& o : outcomes) {
    if (!o.ok) {
      ++row.refused;
      continue;
    }
    for (std::size_t c = 0; c < kFrictionParameterCount; ++c) {
      row.rms[c] += o.relative[c] * o.relative[c];
      row.worst[c] = std::max(row.worst[c], std::abs(o.relative[c]));
      row.covered[c] += o.covered[c] ? 1 : 0;
      widths[c].push_back(o.halfWidth[c]);
    }
  }
  const int accepted = row.runs - row.refused;
  for (double& r : row.rms) r = accepted > 0 ? std::sqrt(r / accepted) : 0.0;
  for (std::size_t c = 0; c < kFrictionParameterCount; ++c) {
    std::vector<double>& w = widths[c];
    if (w.empty()) continue;
    std::sort(w.begin(), w.end());
    const std::size_t m = w.size() / 2;
    row.medianHalfWidth[c] = w.size() % 2 ? w[m] : 0.5 * (w[m - 1] + w[m]);
  }
  return row;
}

// The two error models' rows for one set of sweeps.
struct Rows {
  AccuracyRow drift, independent;
};

// Seeds 1..seeds, spread over all cores; deterministic (each seed is its own sweep).
Rows measure(const PlantParams& plant, const EncoderParams& encoder, const SweepPlan& plan,
             const FrictionModel& truth, int seeds) {
  std::vector<SweepOutcome> outcomes(static_cast<std::size_t>(seeds));
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::max(1u, std::thread::hardware_concurrency()); ++t)
    pool.emplace_back([&] {
      for (int i = next++; i < seeds; i = next++)
        outcomes[static_cast<std::size_t>(i)] =
            sweepOnce(plant, encoder, plan, truth, static_cast<std::uint64_t>(i + 1));
    });
  for (std::thread& t : pool) t.join();
  std::vector<FitOutcome> drift, independent;
  for (const SweepOutcome& o : outcomes) {
    drift.push_back(o.drift);
    independent.push_back(o.independent);
  }
  return {summarize(drift), summarize(independent)};
}

QString percent(double fraction) { return QString::number(100.0 * fraction, 'f', 1); }

QString errorCells(const AccuracyRow& row) {
  QString cells;
  for (std::size_t c = 0; c < kFrictionParameterCount; ++c)
    cells += QStringLiteral(" %1 / %2 % |").arg(percent(row.rms[c]), percent(row.worst[c]));
  return cells;
}

QString coverageCells(const AccuracyRow& row) {
  QString cells;
  const int accepted = row.runs - row.refused;
  for (int covered : row.covered)
    cells += QStringLiteral(" %1 % |").arg(accepted ? 100 * covered / accepted : 0);
  return cells;
}

QString widthCells(const AccuracyRow& row) {
  QString cells;
  for (double w : row.medianHalfWidth)
    cells += QStringLiteral(" %1 % |").arg(QString::number(100.0 * w, 'g', 2));
  return cells;
}

QString modelRows(const QString& label, const Rows& rows, QString (*cells)(const AccuracyRow&)) {
  return QStringLiteral(
             "| %1 | drift (now) | %2 | %3 |%4\n| %1 | independent (before) | %5 | %6 |%7\n")
      .arg(label)
      .arg(rows.drift.runs)
      .arg(rows.drift.refused)
      .arg(cells(rows.drift))
      .arg(rows.independent.runs)
      .arg(rows.independent.refused)
      .arg(cells(rows.independent));
}

QString parameterHeader(const QString& first) {
  QString h = QStringLiteral("| ") + first;
  for (const char* name : kFrictionParameterNames)
    h += QStringLiteral(" | ") + (QLatin1String(name) == "delta" ? QStringLiteral("δ") : name);
  h += QStringLiteral(" |\n|");
  const auto leading = static_cast<std::size_t>(first.count(QLatin1Char('|')) + 1);
  for (std::size_t c = 0; c < kFrictionParameterCount + leading; ++c) h += QStringLiteral("---|");
  return h + '\n';
}

QString modelLabel(const FrictionModel& m) {
  return QStringLiteral("[%1, %2, %3, %4, %5, %6]")
      .arg(m.gravityA)
      .arg(m.coulombA)
      .arg(m.staticA)
      .arg(m.viscousAPerDegS)
      .arg(m.stribeckVelocityDegS)
      .arg(m.stribeckExponent);
}

}  // namespace

QString identificationAccuracy(const PlantPreset& rig, int seedsScale) {
  const FrictionModel paper = paperFrictionModel();
  const SweepPlan plan;
  QString md;
  QTextStream out(&md);
  out << "Default sweep (" << plan.velocitiesDegS.size()
      << " points), encoder noise (Table II), dwell-time static friction and gearbox ripple on; "
         "relative error of the fitted value against the plant's truth, RMS / worst over seeds "
         "1..N; refused = fits that declined the data. The fits use the drift error model (the "
         "default); the independent-error fit of the same sweeps (the fit before it) is shown "
         "where the two differ.\n\n";

  out << "**Known parameters, friction drift off**\n\n"
      << parameterHeader(QStringLiteral("true set [k_g, F_c, F_s, F_v, v_s, δ] | seeds | refused"));
  const std::vector<std::pair<FrictionModel, int>> sets = {
      {paper, 2 * seedsScale},
      {FrictionModel{0.25, 0.15, 0.25, 0.12, 0.06, 2.0}, seedsScale},
      {FrictionModel{0.6, 0.4, 0.6, 0.03, 0.2, 1.5}, seedsScale},
      {FrictionModel{-0.2, 0.2, 0.35, 0.05, 0.15, 4.5}, seedsScale}};
  std::vector<Rows> driftFreeRows;
  for (const auto& [truth, seeds] : sets) {
    const Rows rows =
        measure(driftFreePlantWith(rig.plant, truth), rig.encoder, plan, truth, seeds);
    driftFreeRows.push_back(rows);
    out << "| " << modelLabel(truth) << " | " << rows.drift.runs << " | " << rows.drift.refused
        << " |" << errorCells(rows.drift) << "\n";
  }

  const FrictionVariationParams drift = rig.plant.frictionVariation;
  out << "\n**The `paper-rig` preset (friction drift on: "
      << QString::number(100.0 * drift.relativeStd, 'g', 3) << " % std, " << drift.correlationTimeS
      << " s correlation, per direction)**\n\n"
      << parameterHeader(QStringLiteral("sweep | error model | seeds | refused"));
  SweepPlan thrice = plan;
  thrice.velocitiesDegS.clear();
  for (int i = 0; i < 3; ++i)
    thrice.velocitiesDegS.insert(thrice.velocitiesDegS.end(), plan.velocitiesDegS.begin(),
                                 plan.velocitiesDegS.end());
  const Rows once = measure(rig.plant, rig.encoder, plan, paper, 3 * seedsScale);
  const Rows three = measure(rig.plant, rig.encoder, thrice, paper, 2 * seedsScale);
  const QString defaultLabel = QStringLiteral("default");
  const QString thriceLabel = QStringLiteral("the default list three times");
  out << modelRows(defaultLabel, once, errorCells) << modelRows(thriceLabel, three, errorCells)
      << "\nShare of the accepted fits whose 95 % interval holds the truth:\n\n"
      << parameterHeader(QStringLiteral("sweep | error model | seeds | refused"))
      << modelRows(defaultLabel, once, coverageCells)
      << modelRows(thriceLabel, three, coverageCells)
      << modelRows(QStringLiteral("default, drift off, (22)"), driftFreeRows.front(), coverageCells)
      << "\nMedian half-width of the 95 % intervals, relative to the true value:\n\n"
      << parameterHeader(QStringLiteral("sweep | error model | seeds | refused"))
      << modelRows(defaultLabel, once, widthCells) << modelRows(thriceLabel, three, widthCells)
      << modelRows(QStringLiteral("default, drift off, (22)"), driftFreeRows.front(), widthCells)
      << "\nThe other drift-free sets, coverage:\n\n"
      << parameterHeader(QStringLiteral("true set | error model | seeds | refused"));
  for (std::size_t i = 1; i < sets.size(); ++i)
    out << modelRows(modelLabel(sets[i].first), driftFreeRows[i], coverageCells);
  out << "\n";

  out << "**The `paper-rig` preset against the size of the drift** (default sweep, "
      << drift.correlationTimeS << " s correlation; the preset's own is "
      << QString::number(100.0 * drift.relativeStd, 'g', 3)
      << " %; drift error model; errors, then the intervals' coverage)\n\n"
      << parameterHeader(QStringLiteral("drift std | seeds | refused"));
  std::vector<std::pair<double, Rows>> bySize;
  for (double std : {0.0, 0.005, 0.01, 0.015, 0.02, 0.03}) {
    PlantParams plant = rig.plant;
    plant.frictionVariation.enabled = std > 0.0;
    plant.frictionVariation.relativeStd = std;
    // The preset's own drift is the default row above: the same sweeps, not run again.
    const bool preset = drift.enabled && std == drift.relativeStd;
    bySize.emplace_back(std,
                        preset ? once : measure(plant, rig.encoder, plan, paper, 3 * seedsScale));
    const AccuracyRow& row = bySize.back().second.drift;
    out << "| " << QString::number(100.0 * std, 'g', 3) << " % | " << row.runs << " | "
        << row.refused << " |" << errorCells(row) << "\n";
  }
  out << "\n" << parameterHeader(QStringLiteral("drift std | seeds | refused"));
  for (const auto& [std, rows] : bySize)
    out << "| " << QString::number(100.0 * std, 'g', 3) << " % | " << rows.drift.runs << " | "
        << rows.drift.refused << " |" << coverageCells(rows.drift) << "\n";
  return md;
}

}  // namespace ps
