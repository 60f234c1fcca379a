#include "cli/cli_study_report.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>

#include "devices/formats/json_reader.h"
#include "devices/formats/study_csv.h"
#include "devices/formats/study_plan.h"

namespace ps::cli {

namespace {

QString shortest(double v) { return QString::number(v, 'g', QLocale::FloatingPointShortest); }
QJsonValue orNull(const std::optional<double>& v) {
  return v ? QJsonValue(*v) : QJsonValue(QJsonValue::Null);
}
QString orDash(const std::optional<double>& v, int decimals) {
  return v ? QString::number(*v, 'f', decimals) : QStringLiteral("-");
}

QString rateText(int hits, int runs, const RateInterval& ci) {
  if (runs == 0) return QStringLiteral("-");
  return QStringLiteral("%1 [%2, %3]")
      .arg(100.0 * hits / runs, 0, 'f', 1)
      .arg(100.0 * ci.low, 0, 'f', 1)
      .arg(100.0 * ci.high, 0, 'f', 1);
}

// "100.0 / 50.0": the settled rate from below and from above ("-" for a side without runs).
QString sidesText(const StudyCell& cell) {
  const auto rate = [](const SpreadOutcome& side) {
    return side.runs ? QString::number(100.0 * side.settled / side.runs, 'f', 1)
                     : QStringLiteral("-");
  };
  return rate(cell.fromBelow) + QStringLiteral(" / ") + rate(cell.fromAbove);
}

QStringList headers(const StudyPlan& plan) {
  QStringList h{"controller", "payload [Nm]"};
  if (plan.grid)
    h << QLatin1String(kGainFields[plan.grid->rows.gain].label)
      << QLatin1String(kGainFields[plan.grid->columns.gain].label);
  h << "runs"
    << "settled [%, 95% CI]"
    << "on target [%]"
    << "hunting [%]"
    << "settled below / above [%]"
    << "median settling [s]"
    << "p90 settling [s]"
    << "final error [counts:runs]";
  return h;
}

QStringList textRow(const StudyCell& cell, const QStringList& headers) {
  QStringList row{QString::fromStdString(controllerLabel(cell.controller)),
                  shortest(cell.payloadNm)};
  if (cell.gridValues) row << shortest((*cell.gridValues)[0]) << shortest((*cell.gridValues)[1]);
  if (!cell.allowed()) {
    row << QStringLiteral("0") << QStringLiteral("not allowed (Assumption 1)");
    while (row.size() < headers.size()) row << QStringLiteral("-");
    return row;
  }
  const SpreadOutcome& o = cell.outcome;
  return row << QString::number(o.runs) << rateText(o.settled, o.runs, cell.settledInterval)
             << rateText(o.onTarget, o.runs, cell.onTargetInterval)
             << rateText(o.hunting, o.runs, cell.huntingInterval) << sidesText(cell)
             << orDash(o.medianSettlingS, 2) << orDash(o.p90SettlingS, 2)
             << studyHistogramText(cell);
}

QJsonArray intervalJson(const RateInterval& ci) { return {ci.low, ci.high}; }

QJsonObject sideJson(const SpreadOutcome& side, const RateInterval& ci) {
  return {{"runs", side.runs}, {"settled", side.settled}, {"settled_ci", intervalJson(ci)}};
}

QJsonObject cellJson(std::size_t index, const StudyPlan& plan, const StudyCell& cell) {
  const SpreadOutcome& o = cell.outcome;
  const PidGains& g = cell.controller.tunedGains();
  QJsonObject grid;
  if (cell.gridValues) {
    grid[QLatin1String(kGainFields[plan.grid->rows.gain].key)] = (*cell.gridValues)[0];
    grid[QLatin1String(kGainFields[plan.grid->columns.gain].key)] = (*cell.gridValues)[1];
  }
  QJsonArray histogram;
  for (const auto& [error, runs] : cell.finalErrorHistogram)
    histogram.append(QJsonObject{{"error_counts", static_cast<double>(error)}, {"runs", runs}});
  const bool reset = cell.controller.kind == ControllerKind::kReset;
  return {{"cell", static_cast<double>(index)},
          {"controller", QString::fromStdString(controllerName(cell.controller.kind))},
          {"tuning", reset ? QJsonValue(cell.controller.resetTuning) : QJsonValue()},
          {"gains", fieldsJson(g, kGainFields)},
          {"payload_nm", cell.payloadNm},
          {"grid", cell.gridValues ? QJsonValue(grid) : QJsonValue()},
          {"allowed", cell.allowed()},
          {"not_allowed", cell.allowed() ? QJsonValue() : QString::fromStdString(cell.notAllowed)},
          {"runs", o.runs},
          {"settled", o.settled},
          {"settled_ci", intervalJson(cell.settledInterval)},
          {"on_target", o.onTarget},
          {"on_target_ci", intervalJson(cell.onTargetInterval)},
          {"hunting", o.hunting},
          {"hunting_ci", intervalJson(cell.huntingInterval)},
          {"from_below", sideJson(cell.fromBelow, cell.settledFromBelowInterval)},
          {"from_above", sideJson(cell.fromAbove, cell.settledFromAboveInterval)},
          {"median_settling_time_s", orNull(o.medianSettlingS)},
          {"p90_settling_time_s", orNull(o.p90SettlingS)},
          {"final_error_histogram", histogram}};
}

QJsonObject runJson(std::size_t cell, const SpreadRun& run) {
  const Metrics& m = run.metrics;
  return {{"cell", static_cast<double>(cell)},
          {"theta0_deg", run.theta0Deg},
          {"seed", static_cast<double>(run.seed)},
          {"settled", m.settled},
          {"settling_time_s", orNull(m.settlingTimeS)},
          {"on_target", m.onTarget},
          {"final_error_counts", m.finalErrorCounts},
          {"hunting", m.hunting},
          {"jumps", m.jumps},
          {"iae_deg_s", m.iaeDegS},
          {"peak_current_a", m.peakCurrentA}};
}

}  // namespace

QString studyText(const StudyPlan& plan, const StudyResult& result) {
  QString out =
      QStringLiteral("study: plant %1, %2 s runs, %3 starts x %4 seeds, %5 of %6 runs%7\n\n")
          .arg(QString::fromStdString(plan.plantPreset), shortest(plan.durationS))
          .arg(plan.resolvedStartsDeg().size())
          .arg(plan.lastSeed - plan.firstSeed + 1)
          .arg(result.runsDone)
          .arg(result.runsTotal)
          .arg(result.partial ? QStringLiteral(" (partial: cancelled)") : QString());
  const QStringList head = headers(plan);
  std::vector<QStringList> rows;
  for (const StudyCell& cell : result.cells) rows.push_back(textRow(cell, head));
  std::vector<qsizetype> widths(static_cast<std::size_t>(head.size()));
  for (qsizetype c = 0; c < head.size(); ++c) {
    widths[c] = head[c].size();
    for (const QStringList& row : rows) widths[c] = std::max(widths[c], row[c].size());
  }
  auto line = [&](const QStringList& cells) {
    QString text;
    for (qsizetype c = 0; c < cells.size(); ++c) {
      if (c > 0) text += QStringLiteral("  ");
      text += cells[c].leftJustified(static_cast<int>(widths[c]));
    }
    while (text.endsWith(QLatin1Char(' '))) text.chop(1);
    return text + QLatin1Char('\n');
  };
  out += line(head);
  for (const QStringList& row : rows) out += line(row);
  return out;
}

QByteArray studyJson(const StudyPlan& plan, const StudyResult& result) {
  QJsonArray cells, runs;
  for (std::size_t i = 0; i < result.cells.size(); ++i) {
    cells.append(cellJson(i, plan, result.cells[i]));
    for (const SpreadRun& run : result.cells[i].runs) runs.append(runJson(i, run));
  }
  const QJsonObject root{{"command", "study"},
                         {"plan", QJsonDocument::fromJson(studyPlanToJson(plan)).object()},
                         {"runs_done", result.runsDone},
                         {"runs_total", result.runsTotal},
                         {"partial", result.partial},
                         {"cells", cells},
                         {"runs", runs}};
  return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

}  // namespace ps::cli
