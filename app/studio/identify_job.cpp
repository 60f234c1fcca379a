#include "studio/identify_job.h"

#include <QLoggingCategory>
#include <QThread>
#include <memory>

#include "identification/sweep_simulation.h"

Q_LOGGING_CATEGORY(lcIdentify, "ps.studio.identify", QtInfoMsg)

namespace ps {

IdentifyJob::IdentifyJob(QObject* parent) : QObject(parent) {}

IdentifyJob::~IdentifyJob() {
  m_cancel.store(true);
  waitForWorker();
}

void IdentifyJob::waitForWorker() {
  if (!m_worker) return;
  m_worker->wait();
  delete m_worker;
  m_worker = nullptr;
}

bool IdentifyJob::start(const IdentificationSetup& setup) {
  if (m_running) return false;
  if (!setup.plan.validate().empty() || !setup.plant.validate().empty() ||
      !setup.encoder.validate().empty())
    return false;
  waitForWorker();  // a finished worker may not have been deleted yet
  m_cancel.store(false);
  m_running = true;
  const int total = static_cast<int>(setup.plan.velocitiesDegS.size());
  emit progress(0, total, 0.0, 1);
  auto outcome = std::make_shared<IdentifyOutcome>();
  outcome->setup = setup;
  qCDebug(lcIdentify) << "identifying with" << total << "points";
  // The worker touches only `outcome`, m_cancel and queued calls to this object, which Qt drops
  // if the job is destroyed first (the destructor waits for the worker before that).
  m_worker = QThread::create([this, outcome, total] {
    SweepRunOptions options;
    options.cancel = &m_cancel;
    int lastPoint = -1;
    int lastAttempt = 1;
    int lastPermille = -1;
    options.onProgress = [&](const SweepProgress& p) {
      const int point = static_cast<int>(p.point);
      const int permille = static_cast<int>(p.fraction * 1000.0);
      const int attempt = p.attempt;
      if (point == lastPoint && attempt == lastAttempt && permille - lastPermille < 5)
        return;  // at most ~200 updates
      lastPoint = point;
      lastAttempt = attempt;
      lastPermille = permille;
      const double fraction = p.fraction;
      QMetaObject::invokeMethod(
          this,
          [this, point, total, fraction, attempt] {
            emit progress(point, total, fraction, attempt);
          },
          Qt::QueuedConnection);
    };
    const IdentificationSetup& s = outcome->setup;
    SweepRunResult run = runVelocitySweep(s.plan, s.plant, s.encoder, s.seed, options);
    outcome->cancelled = run.cancelled;
    outcome->points = std::move(run.points);
    if (!outcome->cancelled) outcome->analysis = analyzeSweep(outcome->points);
    QMetaObject::invokeMethod(
        this,
        [this, outcome] {
          waitForWorker();
          m_running = false;
          emit finished(*outcome);
        },
        Qt::QueuedConnection);
  });
  m_worker->setObjectName(QStringLiteral("identify"));
  m_worker->start();
  return true;
}

void IdentifyJob::cancel() {
  if (m_running) m_cancel.store(true);
}

}  // namespace ps
