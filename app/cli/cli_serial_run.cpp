#include "cli/cli_serial_run.h"
#include "cli/cli_output.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <optional>

#include "cli/cli_report.h"
#include "cli/cli_serial_options.h"
#include "cli/cli_serial_session.h"
#include "devices/formats/csv_log.h"
#include "session/session.h"

namespace ps::cli {

namespace {

constexpr qint64 kFinishMarginMs = 10000;  // beyond the run's duration

struct Outcome {
  std::optional<SessionRun> run;
  SerialWait wait;
};

// Connects, runs the move and waits for it.
Outcome runMove(const SerialSettings& serial, const SessionSettings& settings) {
  Outcome o;
  SerialJob job;
  const double setpointDeg = settings.scenario.setpointDeg;
  job.noun = QStringLiteral("run");
  job.begin = [setpointDeg](Session& s) { s.moveTo(setpointDeg); };
  job.hasStarted = [](const LoopStatus& status) { return status.activeRunId != 0; };
  job.finishLimitMs = static_cast<qint64>(settings.runDurationS * 1000.0) + kFinishMarginMs;
  job.watchEnd = [&o](Session& s, QObject* context, std::function<void()> ended) {
    QObject::connect(&s, &Session::runFinished, context, [&o, ended](const SessionRun& run) {
      o.run = run;
      ended();
    });
  };
  o.wait = runSerialJob(serial, settings, job);
  return o;
}

// {"device", "kind", "message", "t_s", "host_stall_ms"} of what ended the run, or null.
QJsonValue faultJson(const std::optional<RunFault>& fault) {
  if (!fault) return QJsonValue::Null;
  QJsonObject f;
  f["device"] = fault->device;
  f["kind"] = fault->kind;
  f["message"] = fault->message;
  f["t_s"] = fault->tS;
  f["host_stall_ms"] = fault->hostStallMs;
  return f;
}

QByteArray serialJson(const Job& job, const SessionRun& session) {
  QJsonObject run = runJson(job, session.result.metrics);
  run["rig"] = QStringLiteral("serial");
  run["fault"] = faultJson(session.fault);
  QJsonObject root;
  root["command"] = QStringLiteral("run");
  root["rig"] = QStringLiteral("serial");
  root["fault"] = faultJson(session.fault);  // the one run's, as at the run level
  root["runs"] = QJsonArray{run};
  return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

}  // namespace

int runSerial(const Request& request, const QString& command, QTextStream& out, QTextStream& err) {
  const SerialSettings serial = *request.serial;
  Job job = request.jobs.front();
  SessionSettings settings;
  settings.scenario = job.scenario;
  settings.runDurationS = job.scenario.durationS;
  settings.liveLogPath = request.liveLogPath;
  warnWithoutDriveTimeout(serial, err);
  const Outcome outcome = runMove(serial, settings);
  if (!outcome.wait.connectError.isEmpty()) {
    printError(err,
               QStringLiteral("cannot connect to the serial rig: ") + outcome.wait.connectError);
    return kExitUsage;
  }
  if (!outcome.run) {
    printError(err, outcome.wait.failure);
    return kExitFailure;
  }
  const SessionRun& run = *outcome.run;
  job.scenario = run.scenario;  // θ0 where the shaft started; a cut-short run's duration
  if (!job.csvPath.isEmpty()) {
    const CsvLogInfo info{run.startUtc, command, run.rigHeader, run.fault};
    if (const CsvWriteResult written = writeRunCsv(job.csvPath, run.scenario, run.result, info);
        !written.ok) {
      printError(err, written.error);
      return kExitFailure;
    }
  }
  if (request.json) {
    out << QString::fromUtf8(serialJson(job, run));
  } else {
    Request shown = request;
    shown.jobs = {job};
    out << QStringLiteral("rig: serial (drive %1, encoder %2), %3\n")
               .arg(QString::fromStdString(serial.drive.path),
                    QString::fromStdString(serial.encoder.path), run.endReason)
        << textReport(shown, {run.result});
  }
  out.flush();
  if (run.endReason == QLatin1String("completed") && !outcome.wait.interrupted) return kExitOk;
  const QString fault = QStringLiteral("fault: ");
  if (outcome.wait.interrupted)
    printError(err, QStringLiteral("interrupted: motor stopped, the log kept up to the stop"));
  else
    printError(err, run.endReason.startsWith(fault)
                        ? run.endReason.mid(fault.size())
                        : QStringLiteral("run ended: ") + run.endReason);
  return kExitFailure;
}

}  // namespace ps::cli
