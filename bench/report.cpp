#include "report.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cstdio>
#include <thread>

namespace ps::bench {

namespace {

QJsonObject toJson(const Stats& s) {
  return {{"median", s.median}, {"min", s.min}, {"max", s.max}};
}

const char* passText(bool pass) { return pass ? "PASS" : "FAIL"; }

// Real-time ratios of a run of durationS: the median wall gives the median ratio, the largest
// wall the smallest ratio.
Stats ratioStats(double durationS, const Stats& wall) {
  return {durationS / wall.median, durationS / wall.p99, durationS / wall.max,
          durationS / wall.min};
}

QJsonObject machineJson() {
  return {{"nproc", static_cast<int>(std::thread::hardware_concurrency())},
          {"cpuModel", QString::fromStdString(cpuModel())},
          {"compiler", QString::fromStdString(compilerName())},
          {"qt", qVersion()}};
}

QJsonObject effectsJson(const BenchReport& r) {
  QJsonArray forced;
  for (const auto& f : r.forced) forced.append(QString::fromStdString(f));
  const PlantParams& p = r.setup.plant;
  return {{"plantPreset", QString::fromStdString(r.setup.plantPreset)},
          {"vibrationEnabled", p.vibration.enabled},
          {"vibrationAmplitudeA", p.vibration.amplitudeA},
          {"frictionVariationEnabled", p.frictionVariation.enabled},
          {"frictionVariationRelativeStd", p.frictionVariation.relativeStd},
          {"encoderNoiseEnabled", r.setup.encoder.noiseEnabled},
          {"forcedOn", forced}};
}

QJsonObject memoryJson(const MemoryResult& m) {
  QJsonArray points;
  for (const MemoryPoint& p : m.points) {
    const auto n = static_cast<double>(p.samples);
    points.append(QJsonObject{{"durationS", p.durationS},
                              {"samples", n},
                              {"containerBytes", p.containerBytes},
                              {"containerBytesPerSample", p.containerBytes / n},
                              {"rssDeltaBytes", p.rssDeltaBytes},
                              {"rssBytesPerSample", p.rssDeltaBytes / n}});
  }
  return {{"sizeofSample", static_cast<int>(sizeof(Sample))},
          {"repeats", m.repeats},
          {"points", points},
          {"containerBytesPerSampleSlope", m.container.slope},
          {"rssBytesPerSampleSlope", m.rss.slope},
          {"rssLinearFitR2", m.rss.r2},
          {"noLogDurationS", m.noLogDurationS},
          {"noLogRssDeltaBytes", m.noLogRssDeltaBytes},
          {"requiredBytesPerSample", kRequiredBytesPerSample},
          {"requiredLinearR2", kRequiredLinearR2},
          {"pass", m.pass()}};
}

}  // namespace

const ControllerRow& BenchReport::headline() const {
  return *std::find_if(controllers.begin(), controllers.end(),
                       [](const auto& row) { return row.kind == ControllerKind::kSwitching; });
}

bool BenchReport::singlePass() const {
  return setup.durationS / headline().wall.median >= kRequiredRealTimeRatio;
}

void printJson(const BenchReport& r) {
  const double durationS = r.setup.durationS;
  QJsonArray controllers;
  for (const ControllerRow& row : r.controllers)
    controllers.append(QJsonObject{{"name", QString::fromStdString(row.name)},
                                   {"samples", static_cast<double>(row.samples)},
                                   {"wallS", toJson(row.wall)},
                                   {"realTimeRatio", toJson(ratioStats(durationS, row.wall))},
                                   {"settled", row.metrics.settled},
                                   {"jumps", row.metrics.jumps}});
  const ControllerRow& head = r.headline();
  QJsonArray names;
  for (const auto& n : r.figures.names) names.append(QString::fromStdString(n));
  QJsonObject out{
      {"quick", r.quick},
      {"repeat", r.repeat},
      {"machine", machineJson()},
      {"effects", effectsJson(r)},
      {"controllers", controllers},
      {"singleRun", QJsonObject{{"controller", "switching"},
                                {"durationS", durationS},
                                {"samples", static_cast<double>(head.samples)},
                                {"threads", 1},
                                {"keepLog", true},
                                {"wallS", toJson(head.wall)},
                                {"realTimeRatio", toJson(ratioStats(durationS, head.wall))},
                                {"requiredRealTimeRatio", kRequiredRealTimeRatio},
                                {"pass", r.singlePass()}}},
      {"fig8fig9",
       QJsonObject{{"runs", static_cast<int>(r.figures.names.size())},
                   {"names", names},
                   {"threads", static_cast<int>(kFigThreads)},
                   {"wallS", toJson(r.figures.wallThreads)},
                   {"threads1WallS", toJson(r.figures.wallOneThread)},
                   {"speedup", r.figures.wallOneThread.median / r.figures.wallThreads.median},
                   {"requiredWallS", kRequiredFigWallS},
                   {"pass", r.figures.pass()}}},
      {"memory", memoryJson(r.memory)}};
  std::fputs(QJsonDocument(out).toJson(QJsonDocument::Indented).constData(), stdout);
}

void printText(const BenchReport& r) {
  const double durationS = r.setup.durationS;
  std::printf("positioner-bench%s: %d repeat(s) per figure, median [min, max]\n",
              r.quick ? " (quick)" : "", r.repeat);
  std::printf("machine: %u cores, %s, %s, Qt %s\n", std::thread::hardware_concurrency(),
              cpuModel().c_str(), compilerName().c_str(), qVersion());
  std::string forcedText = r.forced.empty() ? "as the preset has them" : "forced on:";
  for (const auto& f : r.forced) forcedText += " " + f;
  std::printf("plant: %s, vibration %.3g A, friction variation %.3g, encoder noise %s (%s)\n\n",
              r.setup.plantPreset.c_str(), r.setup.plant.vibration.amplitudeA,
              r.setup.plant.frictionVariation.relativeStd,
              r.setup.encoder.noiseEnabled ? "on" : "off", forcedText.c_str());

  const ControllerRow& head = r.headline();
  const Stats headRatio = ratioStats(durationS, head.wall);
  std::printf("1. One %.0f s paper-rig run, switching PID, all effects on, log kept, 1 thread\n",
              durationS);
  std::printf(
      "   wall %.2f ms [%.2f, %.2f]   real-time ratio %.0fx [%.0f, %.0f]   need >= %.0fx  %s\n",
      head.wall.median * 1e3, head.wall.min * 1e3, head.wall.max * 1e3, headRatio.median,
      headRatio.min, headRatio.max, kRequiredRealTimeRatio, passText(r.singlePass()));
  std::printf("\n   %-16s %10s %20s %10s %22s %8s %6s\n", "controller", "wall ms", "[min, max]",
              "ratio x", "[min, max]", "settled", "jumps");
  for (const ControllerRow& row : r.controllers) {
    const Stats ratio = ratioStats(durationS, row.wall);
    std::printf("   %-16s %10.2f   [%7.2f, %7.2f] %10.0f   [%8.0f, %8.0f] %8s %6d\n",
                row.name.c_str(), row.wall.median * 1e3, row.wall.min * 1e3, row.wall.max * 1e3,
                ratio.median, ratio.min, ratio.max, row.metrics.settled ? "yes" : "no",
                row.metrics.jumps);
  }

  const FigureResult& f = r.figures;
  std::printf("\n2. fig8 + fig9: %zu runs of %.0f s, log kept (", f.names.size(), durationS);
  for (std::size_t i = 0; i < f.names.size(); ++i)
    std::printf("%s%s", i ? ", " : "", f.names[i].c_str());
  std::printf(")\n");
  std::printf("   %u threads: wall %.1f ms [%.1f, %.1f]   need < %.0f ms  %s\n", kFigThreads,
              f.wallThreads.median * 1e3, f.wallThreads.min * 1e3, f.wallThreads.max * 1e3,
              kRequiredFigWallS * 1e3, passText(f.pass()));
  std::printf("   1 thread:  wall %.1f ms [%.1f, %.1f]   speedup %.2fx\n",
              f.wallOneThread.median * 1e3, f.wallOneThread.min * 1e3, f.wallOneThread.max * 1e3,
              f.wallOneThread.median / f.wallThreads.median);

  const MemoryResult& m = r.memory;
  std::printf("\n3. Memory of the log: sizeof(Sample) = %zu bytes; RSS delta median of %d\n",
              sizeof(Sample), m.repeats);
  std::printf("   %10s %10s %16s %10s %16s %10s\n", "duration s", "samples", "container bytes",
              "B/sample", "RSS delta bytes", "B/sample");
  for (const MemoryPoint& p : m.points) {
    const auto n = static_cast<double>(p.samples);
    std::printf("   %10.0f %10zu %16.0f %10.1f %16.0f %10.1f\n", p.durationS, p.samples,
                p.containerBytes, p.containerBytes / n, p.rssDeltaBytes, p.rssDeltaBytes / n);
  }
  std::printf("   control: %.0f s without the log, RSS delta %.0f bytes\n", m.noLogDurationS,
              m.noLogRssDeltaBytes);
  std::printf(
      "   fit: container %.1f B/sample, RSS %.1f B/sample (R^2 %.5f)   need <= %.0f B/sample, "
      "linear  %s\n",
      m.container.slope, m.rss.slope, m.rss.r2, kRequiredBytesPerSample, passText(m.pass()));
}

}  // namespace ps::bench
