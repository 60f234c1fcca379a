#include "docs-tool/reproduction.h"

#include <QFile>
#include <QTextStream>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "devices/formats/presets.h"
#include "docs-tool/identification_accuracy.h"
#include "docs-tool/noise_sensitivity.h"
#include "experiment/spread.h"
#include "plots/run_plot.h"

namespace ps {

namespace {

// "45/48 (94 %; 83–98 %)": the count, the rate and its 95 % Wilson interval.
QString rate(int hits, int runs) {
  if (runs == 0) return QStringLiteral("–");
  const RateInterval ci = wilsonInterval(hits, runs);
  return QStringLiteral("%1/%2 (%3 %; %4–%5 %)")
      .arg(hits)
      .arg(runs)
      .arg(100.0 * hits / runs, 0, 'f', 0)
      .arg(100.0 * ci.low, 0, 'f', 0)
      .arg(100.0 * ci.high, 0, 'f', 0);
}

QString seconds(const std::optional<double>& s) {
  return s ? QString::number(*s, 'f', 1) : QStringLiteral("–");
}

QString sideLabel(const SpreadOutcome& o) {
  switch (o.side) {
    case ApproachSide::kAll:
      return QStringLiteral("all");
    case ApproachSide::kFromBelow:
    case ApproachSide::kFromAbove: {
      QString label = o.side == ApproachSide::kFromBelow ? QStringLiteral("from below (θ0 < θ_d)")
                                                         : QStringLiteral("from above (θ0 > θ_d)");
      if (o.easyDirection != 0)
        label += o.fromEasySide() ? QStringLiteral(", easy") : QStringLiteral(", hard");
      return label;
    }
  }
  return {};
}

QString tableFor(const std::vector<SpreadCaseRuns>& cases, bool bySide) {
  QString md;
  QTextStream out(&md);
  out << "| case | starts | settled | on target | hunting | hunting where unsettled | median "
         "settling [s] | p90 settling [s] | settled on the true count | its median [s] | median "
         "jumps |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SpreadCaseRuns& c : cases) {
    std::vector<ApproachSide> sides{ApproachSide::kAll};
    if (bySide) sides.insert(sides.end(), {ApproachSide::kFromBelow, ApproachSide::kFromAbove});
    for (ApproachSide side : sides) {
      const SpreadOutcome o = c.outcome(side);
      out << "| " << QString::fromStdString(o.spreadCase.label()) << " | " << sideLabel(o) << " | "
          << rate(o.settled, o.runs) << " | " << rate(o.onTarget, o.runs) << " | "
          << rate(o.hunting, o.runs) << " | " << o.huntingWhereUnsettled << "/"
          << (o.runs - o.settled) << " | " << seconds(o.medianSettlingS) << " | "
          << seconds(o.p90SettlingS) << " | " << rate(o.settledTrue, o.truthRuns) << " | "
          << seconds(o.medianSettlingTrueS) << " | " << QString::number(o.medianJumps, 'f', 0)
          << " |\n";
    }
  }
  return md;
}

// Settled runs and the median settling time per start distance |θ0 − θ_d|: what the spread's
// overall median is made of.
QString settlingByStart(const std::vector<SpreadCaseRuns>& cases) {
  std::vector<double> distances;
  for (const SpreadRun& r : cases.front().runs) {
    const double d = std::abs(r.theta0Deg - cases.front().scenario.setpointDeg);
    if (std::find(distances.begin(), distances.end(), d) == distances.end()) distances.push_back(d);
  }
  std::sort(distances.begin(), distances.end());
  QString md;
  QTextStream out(&md);
  out << "| start from θ_d [deg] | [counts] |";
  for (const SpreadCaseRuns& c : cases) {
    SpreadCase sc{c.scenario.controller.kind, c.scenario.controller.resetTuning,
                  c.scenario.payloadNm};
    out << " " << QString::fromStdString(sc.label()) << ": settled, median [s] |";
  }
  out << "\n|---|---|" << QString("---|").repeated(static_cast<int>(cases.size())) << "\n";
  for (double d : distances) {
    out << "| " << d << " | " << QString::number(d / kCountDeg, 'f', 0) << " |";
    for (const SpreadCaseRuns& c : cases) {
      int runs = 0;
      std::vector<double> times;
      for (const SpreadRun& r : c.runs) {
        if (std::abs(std::abs(r.theta0Deg - c.scenario.setpointDeg) - d) > 1e-12) continue;
        ++runs;
        if (r.metrics.settlingTimeS) times.push_back(*r.metrics.settlingTimeS);
      }
      out << " " << times.size() << "/" << runs << ", "
          << (times.empty() ? QStringLiteral("–") : seconds(quantile(times, 0.5))) << " |";
    }
    out << "\n";
  }
  return md;
}

// How often "settled" on the estimated count says what the true count says, and the runs where
// it does not.
class AgreementTally {
 public:
  void add(const std::vector<SpreadCaseRuns>& cases) {
    for (const SpreadCaseRuns& c : cases) {
      const SpreadOutcome o = c.outcome();
      m_runs += o.truthRuns;
      for (const SpreadRun& r : o.disagreements)
        m_rows << QStringLiteral("| %1 | %2 | %3 | %4 | %5 | %6 | %7 |")
                      .arg(QString::fromStdString(o.spreadCase.label()))
                      .arg(r.theta0Deg)
                      .arg(r.seed)
                      .arg(r.metrics.settled ? "yes" : "no")
                      .arg(*r.metrics.settledTrue ? "yes" : "no")
                      .arg(r.metrics.finalErrorCounts)
                      .arg(*r.metrics.finalErrorTrueCounts);
    }
  }
  [[nodiscard]] QString markdown() const {
    QString md;
    QTextStream out(&md);
    const int agree = m_runs - static_cast<int>(m_rows.size());
    out << "The estimate and the true count agree on \"settled\" in " << rate(agree, m_runs)
        << " of the runs above (fig8–fig11 on `paper-rig`).";
    if (m_rows.isEmpty()) return md + "\n";
    out << " The others:\n\n| case | θ0 [deg] | seed | settled (estimate) | settled (true) | "
           "final error, estimate [counts] | final error, true [counts] |\n"
           "|---|---|---|---|---|---|---|\n"
        << m_rows.join('\n') << "\n";
    return md;
  }

 private:
  int m_runs = 0;
  QStringList m_rows;
};

// One representative run per case, like the paper's single-run figures.
QString plotFigure(const QDir& docs, PaperFigure figure, const PaperSetup& setup, QString* md) {
  const std::vector<Scenario> scenarios = paperScenarios(figure, setup);
  const std::vector<RunResult> results = runScenarios(scenarios);
  QTextStream out(md);
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const Scenario& s = scenarios[i];
    SpreadCase c{s.controller.kind, s.controller.resetTuning, s.payloadNm};
    QString name = QString::fromStdString(paperFigureName(figure) + "-" + controllerName(c.kind));
    if (c.kind == ControllerKind::kReset) name += QStringLiteral("-t%1").arg(c.resetTuning);
    if (figure == PaperFigure::kFig10) name += QStringLiteral("-%1Nm").arg(s.payloadNm);
    name += QStringLiteral(".png");
    RunPlotStyle style;
    style.title =
        QStringLiteral("%1: %2, θ0 = %3°, seed %4")
            .arg(QString::fromStdString(paperFigureName(figure)), QString::fromStdString(c.label()))
            .arg(s.theta0Deg)
            .arg(s.seed);
    if (QString e = saveRunPng(docs.filePath("figures/" + name), results[i].log, style);
        !e.isEmpty())
      return e;
    out << "![" << style.title << "](figures/" << name << ")\n";
  }
  return {};
}

}  // namespace

QString replaceGeneratedSection(const QString& path, const QString& generated) {
  QFile file(path);
  QString text;
  if (file.open(QIODevice::ReadOnly)) text = QString::fromUtf8(file.readAll());
  file.close();
  const QString begin = QStringLiteral("<!-- BEGIN GENERATED by scripts/reproduce -->");
  const QString end = QStringLiteral("<!-- END GENERATED -->");
  const auto b = text.indexOf(begin);
  const auto e = text.indexOf(end);
  if (b < 0 || e < b) return QStringLiteral("%1 has no GENERATED markers").arg(path);
  text = text.left(b + begin.size()) + "\n" + generated + text.mid(e);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate))
    return QStringLiteral("cannot write %1").arg(path);
  file.write(text.toUtf8());
  return {};
}

QString regenerateReproduction(const QDir& docs, int seeds) {
  const PresetLoadResult presets = loadBuiltinPresets();
  if (!presets.error.isEmpty()) return presets.error;
  if (!docs.mkpath("figures")) return QStringLiteral("cannot create %1/figures").arg(docs.path());
  QString md;
  QTextStream out(&md);
  SpreadOptions options;
  options.seeds = seeds;
  const PaperSetup rig = presets.catalog.paperSetup("paper-rig");
  out << "Spread: starts " << spreadStartsDeg().size() << " (±0.002 … ±0.05°; fig11: ±0.2 … ±5°)"
      << " × seeds 1.." << seeds << ", 150 s each, θ_d = 0, preset `paper-rig`.\n\n";
  AgreementTally agreement;
  for (PaperFigure f :
       {PaperFigure::kFig8, PaperFigure::kFig9, PaperFigure::kFig10, PaperFigure::kFig11}) {
    out << "### " << QString::fromStdString(paperFigureName(f)) << "\n\n";
    const std::vector<SpreadCaseRuns> cases = runFigureSpread(f, rig, options);
    agreement.add(cases);
    out << tableFor(cases, f == PaperFigure::kFig10 || f == PaperFigure::kFig11) << "\n";
    if (f == PaperFigure::kFig8)
      out << "By the start's distance from the setpoint:\n\n" << settlingByStart(cases) << "\n";
    if (QString e = plotFigure(docs, f, rig, &md); !e.isEmpty()) return e;
    out << "\n";
    std::fprintf(stderr, "positioner-docs: %s done\n", paperFigureName(f).c_str());
  }
  out << "### The estimate against the true count\n\n" << agreement.markdown() << "\n";
  out << "### Sensitivity: fig8 on variants of the rig\n\n";
  struct Variant {
    const char* title;
    PaperSetup setup;
  };
  std::vector<Variant> variants;
  variants.push_back({"`ideal-stribeck` (rigid inertia, curve (22) only, no noise)",
                      presets.catalog.paperSetup("ideal-stribeck")});
  PaperSetup quiet = rig;
  quiet.encoder.noiseEnabled = false;
  variants.push_back({"`paper-rig` with a noise-free encoder (quantization only)", quiet});
  PaperSetup slowNoise = rig;
  slowNoise.encoder.flickerHoldS = 0.2;
  variants.push_back({"`paper-rig` with the flicker held 0.2 s on average (same std)", slowNoise});
  for (const Variant& v : variants) {
    out << "**" << v.title << "**\n\n"
        << tableFor(runFigureSpread(PaperFigure::kFig8, v.setup, options), false) << "\n";
  }
  out << "### Sensitivity: the switching PID (fig8) against the encoder's noise\n\n"
      << switchingNoiseSensitivity(rig, seeds) << "\n";
  out << "### Sensitivity: the switching PID (fig8) against the flicker's speed\n\n"
      << switchingFlickerHoldSensitivity(rig, seeds) << "\n";
  out << "### Sensitivity: fig9–fig11 with a noise-free encoder\n\n";
  for (PaperFigure f : {PaperFigure::kFig9, PaperFigure::kFig10, PaperFigure::kFig11})
    out << "**" << QString::fromStdString(paperFigureName(f)) << "**\n\n"
        << tableFor(runFigureSpread(f, quiet, options), f != PaperFigure::kFig9) << "\n";
  return replaceGeneratedSection(docs.filePath("paper-reproduction.md"), md);
}

QString regenerateIdentificationAccuracy(const QDir& docs) {
  const PresetLoadResult presets = loadBuiltinPresets();
  if (!presets.error.isEmpty()) return presets.error;
  constexpr int kSeedsScale = 10;
  return replaceGeneratedSection(
      docs.filePath("identification.md"),
      identificationAccuracy(presets.catalog.plants.at("paper-rig"), kSeedsScale));
}

}  // namespace ps
