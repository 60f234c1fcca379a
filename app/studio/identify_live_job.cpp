#include "studio/identify_live_job.h"

#include <QLoggingCategory>
#include <QThread>
#include <QTimer>
#include <memory>

Q_LOGGING_CATEGORY(lcIdentifyLive, "ps.studio.identify.live", QtInfoMsg)

namespace ps {

namespace {

constexpr int kPollMs = 50;
constexpr int kStartPollLimit = 100;  // 5 s without the sweep starting nor a refusal

const QString kCompleted = QStringLiteral("completed");
const QString kCancelled = QStringLiteral("cancelled");

}  // namespace

IdentifyLiveJob::IdentifyLiveJob(Session* session, QObject* parent)
    : QObject(parent), m_session(session) {
  m_poll = new QTimer(this);
  m_poll->setInterval(kPollMs);
  connect(m_poll, &QTimer::timeout, this, &IdentifyLiveJob::poll);
  if (!session) return;
  connect(session, &Session::sweepFinished, this, &IdentifyLiveJob::onSweepFinished);
  connect(session, &Session::message, this, [this](const QString& level, const QString& text) {
    // The loop refuses a start with an error naming the sweep; nothing else ends a start.
    if (m_phase == Phase::kStarting && level == QLatin1String("error") &&
        text.startsWith(QLatin1String("sweep refused")))
      end(text, {});
  });
  connect(session, &Session::rigStateChanged, this, [this](RigState state, const QString&) {
    // A restarted rig drops the loop with its sweep; its sweepFinished may never come.
    if ((m_phase == Phase::kStarting || m_phase == Phase::kRunning) &&
        state == RigState::kDisconnected)
      end(QStringLiteral("session stopped"), {});
  });
}

IdentifyLiveJob::~IdentifyLiveJob() {
  if ((m_phase == Phase::kStarting || m_phase == Phase::kRunning) && m_session)
    m_session->cancelSweep();
  waitForWorker();
}

void IdentifyLiveJob::waitForWorker() {
  if (!m_worker) return;
  m_worker->wait();
  delete m_worker;
  m_worker = nullptr;
}

QString IdentifyLiveJob::start(const IdentificationSetup& setup) {
  if (isRunning()) return tr("a sweep is already running");
  if (!m_session) return tr("there is no live session");
  const LoopStatus status = m_session->status();
  if (status.rigState != RigState::kEnabled || status.emergencyStopLatched)
    return tr(
        "the motor is off: enable it in the Motion panel first (the wizard does not "
        "enable it)");
  if (status.sweep.active) return tr("the session is already running a sweep");
  if (const std::string why = setup.plan.validate(); !why.empty())
    return QString::fromStdString(why);
  waitForWorker();
  m_setup = setup;
  m_cancelled = false;
  m_startPolls = 0;
  m_phase = Phase::kStarting;
  emit progress(0, static_cast<int>(setup.plan.velocitiesDegS.size()), 0.0, 1);
  qCDebug(lcIdentifyLive) << "sweep of" << setup.plan.velocitiesDegS.size()
                          << "points to the session";
  m_session->startSweep(setup.plan);
  m_poll->start();
  return {};
}

void IdentifyLiveJob::cancel() {
  if (m_phase == Phase::kAnalysing) m_cancelled = true;
  if ((m_phase == Phase::kStarting || m_phase == Phase::kRunning) && m_session)
    m_session->cancelSweep();  // sweepFinished("cancelled") follows
}

void IdentifyLiveJob::poll() {
  if (!m_session || (m_phase != Phase::kStarting && m_phase != Phase::kRunning)) return;
  const SweepStatus s = m_session->status().sweep;
  if (s.active) {
    m_phase = Phase::kRunning;
    emit progress(static_cast<int>(s.point), static_cast<int>(s.points), s.fraction, s.attempt);
  } else if (m_phase == Phase::kStarting && ++m_startPolls > kStartPollLimit) {
    end(tr("the sweep did not start"), {});
  }
}

void IdentifyLiveJob::onSweepFinished(const SweepOutcome& sweep) {
  if (m_phase != Phase::kStarting && m_phase != Phase::kRunning) return;  // not ours
  if (sweep.endReason != kCompleted) return end(sweep.endReason, sweep.points);
  m_poll->stop();
  m_phase = Phase::kAnalysing;
  const int points = static_cast<int>(sweep.points.size());
  emit progress(points, points, 1.0, 1);
  auto outcome = std::make_shared<IdentifyOutcome>();
  outcome->setup = m_setup;
  outcome->points = sweep.points;
  outcome->endReason = kCompleted;
  // As IdentifyJob: the worker touches only `outcome` and queues its end to this object, which
  // the destructor outlives by waiting for it.
  m_worker = QThread::create([this, outcome] {
    outcome->analysis = analyzeSweep(outcome->points);
    QMetaObject::invokeMethod(
        this,
        [this, outcome] {
          waitForWorker();
          m_phase = Phase::kIdle;
          if (m_cancelled) {
            outcome->cancelled = true;
            outcome->endReason = kCancelled;
            outcome->analysis = {};
          }
          emit finished(*outcome);
        },
        Qt::QueuedConnection);
  });
  m_worker->setObjectName(QStringLiteral("identify-live"));
  m_worker->start();
}

void IdentifyLiveJob::end(const QString& reason, std::vector<SweepPoint> points) {
  m_poll->stop();
  m_phase = Phase::kIdle;
  IdentifyOutcome outcome;
  outcome.setup = m_setup;
  outcome.points = std::move(points);
  outcome.cancelled = reason == kCancelled;
  outcome.endReason = reason;
  emit finished(outcome);
}

}  // namespace ps
