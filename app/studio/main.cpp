// positioner-studio: the operator and experiment GUI on the simulated rig. With --scenario or
// --move and --screenshot it runs that one job, saves the window and quits (docs, tests).
#include <QApplication>
#include <QTimer>
#include <cstdio>
#include <memory>

#include "devices/formats/csv_log.h"
#include "plots/live_plot.h"
#include "studio/compare_view.h"
#include "studio/main_window.h"
#include "studio/studio_options.h"

namespace {

constexpr int kJobTimeoutMs = 180'000;  // a scripted job that has not ended by then failed
constexpr int kSettleMs = 150;

void printLine(std::FILE* stream, const QString& text) {
  std::fputs(qPrintable(text.endsWith('\n') ? text : text + '\n'), stream);
  std::fflush(stream);
}

// Saves the screenshot (when asked) after the job and ends the event loop with the result. The
// grab waits a moment so the views' pending layouts and replots are on screen.
void finishJob(ps::MainWindow& window, const ps::StudioOptions& options) {
  if (options.screenshotPath.isEmpty()) return;
  QTimer::singleShot(kSettleMs, &window, [&window, options] {
    window.drain();  // the last samples and status on screen
    const QString why = window.saveScreenshot(options.screenshotPath);
    if (!why.isEmpty()) printLine(stderr, QStringLiteral("positioner-studio: ") + why);
    QCoreApplication::exit(why.isEmpty() ? 0 : 1);
  });
}

bool startScenario(ps::MainWindow& window, const ps::StudioOptions& options) {
  window.showCompareTab();
  QObject::connect(window.compareView(), &ps::CompareView::finished, &window,
                   [&window, options] { finishJob(window, options); });
  if (const QString why = window.compareView()->run(options.scenario); !why.isEmpty()) {
    printLine(stderr, QStringLiteral("positioner-studio: ") + why);
    return false;
  }
  return true;
}

// Enables the rig once it is up, moves, and finishes when that move's run has ended.
void startMove(ps::MainWindow& window, const ps::StudioOptions& options) {
  window.livePlot()->setWindowS(window.appliedSettings().runDurationS);  // the whole move
  auto started = std::make_shared<bool>(false);
  QObject::connect(&window, &ps::MainWindow::drained, &window,
                   [&window, options, started](const ps::LoopStatus& status) {
                     if (*started || status.rigState != ps::RigState::kDisabled) return;
                     *started = true;
                     ps::Session& session = window.session();
                     session.applyTogether([&session, &options] {
                       session.enable();
                       session.moveTo(*options.moveDeg);
                     });
                   });
  QObject::connect(&window.session(), &ps::Session::runFinished, &window,
                   [&window, options] { finishJob(window, options); });
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("PositionerStudio"));
  QApplication::setApplicationName(QStringLiteral("positioner-studio"));
  QApplication::setApplicationVersion(QString::fromLatin1(ps::kAppVersion));
  qRegisterMetaType<ps::SessionRun>();

  const ps::StudioOptionsOutcome parsed = ps::parseStudioOptions(QApplication::arguments());
  if (!parsed.options) {
    if (!parsed.out.isEmpty()) printLine(stdout, parsed.out);
    if (!parsed.err.isEmpty()) printLine(stderr, parsed.err);
    return parsed.exitCode;
  }
  const ps::StudioOptions& options = *parsed.options;
  ps::MainWindow window(options);
  window.show();
  if (!options.scenario.isEmpty() && !startScenario(window, options)) return 1;
  if (options.moveDeg) startMove(window, options);
  if (!options.screenshotPath.isEmpty())
    QTimer::singleShot(kJobTimeoutMs, &window, [] {
      printLine(stderr, QStringLiteral("positioner-studio: the job did not end in time"));
      QCoreApplication::exit(1);
    });
  return QApplication::exec();
}
