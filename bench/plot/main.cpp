// positioner-plot-bench: how fast the live plot replots its scrolling window while it holds
// 1 h (and 8 h) of 100 Hz samples, offscreen at 1600 × 900, and how much resident memory an
// 8 h session adds. --screenshot FILE renders a LivePlot of a real paper run instead, and
// fig8 overlaid and in panels (FILE-traces, -overlay, -grid .png, -overlay.svg beside it).
#include <qcustomplot.h>

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <chrono>
#include <cstdio>
#include <ctime>

#include "bench_stats.h"
#include "devices/formats/presets.h"
#include "experiment/runner.h"
#include "plots/live_plot.h"
#include "plots/overlay_plot.h"
#include "plots/plot_export.h"
#include "plots/trace_buffer.h"
#include "synthetic_session.h"
#include "version/version.h"

namespace {

using ps::LivePlot;
using ps::bench::Stats;
using Clock = std::chrono::steady_clock;

constexpr int kWidthPx = 1600;
constexpr int kHeightPx = 900;
constexpr std::size_t kHour = 3600 * 100;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// This thread's CPU time: what a replot costs without the waits of a loaded machine.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

// Fills in 1 s drains as the GUI would; returns ns per sample (all seven traces).
double fill(LivePlot& plot, ps::bench::SyntheticSession& session, std::size_t samples) {
  std::vector<ps::Sample> chunk;
  double ms = 0.0;
  for (std::size_t done = 0; done < samples; done += chunk.size()) {
    session.nextInto(chunk, std::min<std::size_t>(100, samples - done));
    const auto start = Clock::now();
    plot.append(chunk);
    ms += msSince(start);
  }
  return ms * 1e6 / static_cast<double>(samples);
}

struct ReplotTimes {
  Stats replotMs;  // LivePlot::replot(): feed the visible points and render the plot
  Stats frameMs;   // the same plus the widget's paint event
  Stats cpuMs;     // CPU time of the replot alone
  int thetaPoints = 0;
};

// Each replot follows a 60 Hz frame of new samples (alternately 1 and 2 at 100 Hz).
ReplotTimes timeReplots(LivePlot& plot, ps::bench::SyntheticSession& session, double windowS,
                        int replots) {
  plot.setWindowS(windowS);
  plot.replot();
  QApplication::processEvents();
  std::vector<double> replot, frame, cpu;
  std::vector<ps::Sample> chunk;
  for (int i = 0; i < replots; ++i) {
    session.nextInto(chunk, i % 3 == 0 ? 1 : 2);
    plot.append(chunk);
    const double cpuStart = threadCpuMs();
    const auto start = Clock::now();
    plot.replot();
    replot.push_back(msSince(start));
    cpu.push_back(threadCpuMs() - cpuStart);
    QApplication::processEvents();
    frame.push_back(msSince(start));
  }
  return {ps::bench::statsOf(replot), ps::bench::statsOf(frame), ps::bench::statsOf(cpu),
          plot.graph(ps::LiveTrace::kTheta)->dataCount()};
}

void printReplots(const char* what, const ReplotTimes& r) {
  std::printf(
      "  %-18s replot wall median %5.2f ms p99 %5.2f ms max %6.2f ms | cpu median %5.2f"
      " ms p99 %5.2f ms | frame p99 %5.2f ms | %d θ points\n",
      what, r.replotMs.median, r.replotMs.p99, r.replotMs.max, r.cpuMs.median, r.cpuMs.p99,
      r.frameMs.p99, r.thetaPoints);
}

// One trace buffer on its own, for the cost of an append.
void benchAppend() {
  ps::TraceBuffer buffer;
  const std::size_t n = 8 * kHour;
  const auto start = Clock::now();
  for (std::size_t i = 0; i < n; ++i)
    buffer.append(double(i) * 0.01, double((i * 2654435761u) % 1000u));
  std::printf("TraceBuffer: %.1f ns an append over 8 h of samples, %.1f MB held\n",
              msSince(start) * 1e6 / double(n), double(buffer.memoryBytes()) / 1e6);
}

std::unique_ptr<LivePlot> newPlot() {
  auto plot = std::make_unique<LivePlot>();
  plot->resize(kWidthPx, kHeightPx);
  if (qEnvironmentVariableIsSet("PS_BENCH_NO_AA"))
    plot->customPlot()->setNotAntialiasedElements(QCP::aePlottables);
  plot->show();
  plot->replot();
  QApplication::processEvents();
  return plot;
}

void benchHour(int replots) {
  ps::bench::SyntheticSession session;
  auto plot = newPlot();
  const double nsPerSample = fill(*plot, session, kHour);
  std::printf("1 h held (%zu samples × 7 traces): append %.0f ns a sample (all traces)\n",
              plot->sampleCount(), nsPerSample);
  printReplots("window 60 s:", timeReplots(*plot, session, 60.0, replots));
  printReplots("window 1 h (all):", timeReplots(*plot, session, 3600.0, replots));
}

void benchEightHours(int replots) {
  ps::bench::SyntheticSession session;
  auto plot = newPlot();
  const long long before = ps::bench::residentBytes();
  std::vector<ps::Sample> chunk;
  const auto start = Clock::now();
  for (std::size_t s = 0; s < 8 * kHour; s += 100) {
    session.nextInto(chunk, 100);
    plot->append(chunk);
    if ((s / 100) % 100 == 0) plot->replot();  // now and then, as a live view does
  }
  const double fillS = msSince(start) / 1000.0;
  const long long after = ps::bench::residentBytes();
  std::printf(
      "8 h held (%zu samples): RSS %.1f → %.1f MB, growth %.1f MB; trace buffers %.1f MB;"
      " fill with a replot every 100 s of data took %.1f s\n",
      plot->sampleCount(), double(before) / 1e6, double(after) / 1e6, double(after - before) / 1e6,
      double(plot->memoryBytes()) / 1e6, fillS);
  printReplots("window 60 s:", timeReplots(*plot, session, 60.0, replots));
  printReplots("window 8 h (all):", timeReplots(*plot, session, 8 * 3600.0, replots));
}

QString siblingPath(const QString& path, const QString& tag) {
  const QFileInfo info(path);
  return info.path() + "/" + info.completeBaseName() + "-" + tag + "." + info.suffix();
}

// The switching PID of Fig. 8 from 0.01°, as the live view would have shown it, then the four
// controllers of Fig. 8 overlaid and in panels.
QString screenshot(const QString& path) {
  const ps::PresetLoadResult presets = ps::loadBuiltinPresets();
  if (!presets.error.isEmpty()) return presets.error;
  const ps::PaperSetup setup = presets.catalog.paperSetup();
  const std::vector<ps::Scenario> fig8 = ps::paperScenarios(ps::PaperFigure::kFig8, setup);
  const std::vector<ps::RunResult> runs = ps::runScenarios(fig8);
  std::vector<ps::OverlayRun> overlay;
  const ps::RunResult* switching = nullptr;
  for (std::size_t i = 0; i < fig8.size(); ++i) {
    overlay.push_back(
        {QString::fromStdString(ps::controllerName(fig8[i].controller.kind)), runs[i].log});
    if (fig8[i].controller.kind == ps::ControllerKind::kSwitching) switching = &runs[i];
  }
  if (switching == nullptr) return QStringLiteral("fig8 has no switching PID run");
  for (bool lower : {false, true}) {
    LivePlot plot;
    plot.resize(1200, 700);
    plot.show();
    plot.setWindowS(setup.durationS);
    for (ps::LiveTrace t : {ps::LiveTrace::kCurrent, ps::LiveTrace::kOmega, ps::LiveTrace::kMode,
                            ps::LiveTrace::kSigma})
      plot.setTraceVisible(t, lower);
    plot.append(switching->log);
    plot.setCursor(0, 2.0);
    plot.setCursor(1, 12.0);
    plot.replot();
    plot.customPlot()->replot();
    QApplication::processEvents();
    const QString file = lower ? siblingPath(path, QStringLiteral("traces")) : path;
    if (!plot.grab().save(file)) return QStringLiteral("cannot write %1").arg(file);
    std::printf("wrote %s\n", qPrintable(file));
  }
  QCustomPlot plot;
  plot.resize(1200, 700);
  ps::plotOverlay(plot, overlay, {QStringLiteral("fig8: θ of each controller from 0.01°"), false});
  for (const QString& file :
       {siblingPath(path, QStringLiteral("overlay")),
        siblingPath(path, QStringLiteral("overlay")).replace(".png", ".svg")}) {
    if (QString e = ps::exportPlot(plot, file, 1200, 700); !e.isEmpty()) return e;
    std::printf("wrote %s\n", qPrintable(file));
  }
  ps::plotRunGrid(plot, overlay, {QStringLiteral("fig8, one panel per controller"), 2});
  const QString grid = siblingPath(path, QStringLiteral("grid"));
  if (QString e = ps::exportPlot(plot, grid, 1400, 900); !e.isEmpty()) return e;
  std::printf("wrote %s\n", qPrintable(grid));
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  if (ps::isVersionRequest(argc, argv)) return ps::printVersion("positioner-plot-bench");
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("Live plot replot time and memory"));
  parser.addHelpOption();
  const QCommandLineOption replotsOption(QStringLiteral("replots"),
                                         QStringLiteral("Replots timed per case (200)."),
                                         QStringLiteral("N"), QStringLiteral("200"));
  const QCommandLineOption shotOption(QStringLiteral("screenshot"),
                                      QStringLiteral("Only render a paper run to FILE (PNG)."),
                                      QStringLiteral("FILE"));
  parser.addOptions({replotsOption, shotOption});
  parser.process(app);
  if (parser.isSet(shotOption)) {
    const QString error = screenshot(parser.value(shotOption));
    if (!error.isEmpty()) std::fprintf(stderr, "%s\n", qPrintable(error));
    return error.isEmpty() ? 0 : 2;
  }
  bool ok = false;
  const int replots = parser.value(replotsOption).toInt(&ok);
  if (!ok || replots < 1 || replots > 100000) {
    std::fprintf(stderr, "--replots must be a whole number from 1 to 100000\n");
    return 2;
  }
  std::printf("positioner-plot-bench: %s, %s, offscreen %d × %d px, %d replots a case\n",
              ps::bench::cpuModel().c_str(), ps::bench::compilerName().c_str(), kWidthPx, kHeightPx,
              replots);
  benchAppend();
  benchEightHours(replots);  // first, so its RSS growth is not hidden by memory freed earlier
  benchHour(replots);
  return 0;
}
