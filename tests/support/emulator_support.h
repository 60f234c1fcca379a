#pragma once
// build/bin/positioner-emulator as a child process (QProcess) for the suites that drive the
// serial path end to end: its two pty paths, and the control lines on its stdin (faults,
// `state`), each answered by one JSON line on its stdout (docs/emulator.md).
#include <QElapsedTimer>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QString>
#include <QStringList>

namespace ps::test {

inline QString emulatorProgram() {
#ifdef POSITIONER_EMULATOR
  return QStringLiteral(POSITIONER_EMULATOR);
#else
  return {};
#endif
}

class EmulatorProcess {
 public:
  EmulatorProcess() = default;
  EmulatorProcess(const EmulatorProcess&) = delete;
  EmulatorProcess& operator=(const EmulatorProcess&) = delete;
  ~EmulatorProcess() { stop(); }
  // Ends it (it can be started again).
  void stop() {
    if (m_process.state() == QProcess::NotRunning) return;
    m_process.write("quit\n");  // the end of its stdin alone does not end it
    m_process.closeWriteChannel();
    if (!m_process.waitForFinished(3000)) m_process.kill();
    m_process.waitForFinished(1000);
  }

  // Starts it with `args` plus --json and reads the path line; false when it did not print one.
  [[nodiscard]] bool start(const QStringList& args) {
    m_process.start(emulatorProgram(), args + QStringList{QStringLiteral("--json")});
    if (!m_process.waitForStarted(5000)) return false;
    return takePaths(next("drive", 5000));
  }
  // After a hangup: two new ptys, their paths printed again.
  [[nodiscard]] bool reopen() { return takePaths(command("reopen", "drive")); }

  // One control line and its answer: the next JSON object holding `key`.
  QJsonObject command(const QByteArray& line, const char* key = "ok") {
    m_process.write(line + '\n');
    m_process.waitForBytesWritten(1000);
    return next(key, 3000);
  }
  QJsonObject state() { return command("state", "t_s"); }
  [[nodiscard]] bool inject(const QByteArray& fault) {
    return command("fault " + fault).value("ok").toBool();
  }
  [[nodiscard]] bool clearFaults() { return command("clear").value("ok").toBool(); }

  // A control line written without waiting for its answer (a paced loop keeps its pace).
  void send(const QByteArray& line) {
    m_process.write(line + '\n');
    m_process.waitForBytesWritten(100);
  }
  // Whether an {"ok": true} answer has come in, without waiting.
  [[nodiscard]] bool okArrived() {
    m_process.waitForReadyRead(0);
    while (m_process.canReadLine())
      if (QJsonDocument::fromJson(m_process.readLine()).object().value("ok").toBool()) return true;
    return false;
  }

  [[nodiscard]] const QString& drivePath() const { return m_drive; }
  [[nodiscard]] const QString& encoderPath() const { return m_encoder; }
  // The line the paths came in, as printed (its shape is part of the emulator's contract).
  [[nodiscard]] const QByteArray& pathsLine() const { return m_pathsLine; }
  // For the tests of how the process itself ends.
  QProcess& process() { return m_process; }

 private:
  bool takePaths(const QJsonObject& paths) {
    m_drive = paths.value("drive").toString();
    m_encoder = paths.value("encoder").toString();
    return !m_drive.isEmpty() && !m_encoder.isEmpty();
  }

  QJsonObject next(const char* key, int timeoutMs) {
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < timeoutMs) {
      while (m_process.canReadLine()) {
        const QByteArray line = m_process.readLine().trimmed();
        const QJsonObject object = QJsonDocument::fromJson(line).object();
        if (!object.contains(QLatin1String(key))) continue;
        if (object.contains(QLatin1String("drive"))) m_pathsLine = line;
        return object;
      }
      m_process.waitForReadyRead(20);
    }
    return {};
  }

  QProcess m_process;
  QString m_drive;
  QString m_encoder;
  QByteArray m_pathsLine;
};

// The loosest fault bounds the rig accepts, for the suites that run beside others on 2 cores;
// the README's example runs with the defaults (test_cli_serial). The bounds themselves are tested
// in test_serial_rig.
inline constexpr int kLooseWatchdogPeriods = 20;
inline constexpr int kLooseEncoderBadPolls = 9;
inline constexpr int kLooseDriveSilentPeriods = 8;
// The drive-side timeout (the drive's program WDOG, docs/serial-rig.md) at its longest: a VM
// stall of the test's host must not stop the emulated motor. Its own tests use the default.
inline constexpr int kLooseDriveTimeoutMs = 1000;

// positioner-cli's --rig serial options for `emu`'s ports, with the loose bounds above.
inline QStringList serialRigArgs(const EmulatorProcess& emu) {
  return {QStringLiteral("--rig"),
          QStringLiteral("serial"),
          QStringLiteral("--drive-port"),
          emu.drivePath(),
          QStringLiteral("--encoder-port"),
          emu.encoderPath(),
          QStringLiteral("--watchdog-periods"),
          QString::number(kLooseWatchdogPeriods),
          QStringLiteral("--encoder-bad-polls"),
          QString::number(kLooseEncoderBadPolls),
          QStringLiteral("--drive-silent-periods"),
          QString::number(kLooseDriveSilentPeriods),
          QStringLiteral("--drive-timeout-ms"),
          QString::number(kLooseDriveTimeoutMs)};
}

}  // namespace ps::test

// Skips a test when the emulator is not part of this build, else starts it.
#define PS_START_EMULATOR(emulator, ...)                                                \
  if (ps::test::emulatorProgram().isEmpty())                                            \
    QSKIP("positioner-emulator is not a target of this build");                         \
  if (!QFileInfo::exists(ps::test::emulatorProgram()))                                  \
    QSKIP(qPrintable("positioner-emulator not built: " + ps::test::emulatorProgram())); \
  QVERIFY2((emulator).start(QStringList{__VA_ARGS__}), "the emulator did not print its ports")

// Starts positioner-cli with `args` and waits until the emulated drive has taken `count` TC
// commands (the loop is running on the rig).
#define PS_START_CLI_UNTIL_TC(cli, args, emulator, count, timeoutMs) \
  (cli).start(QStringLiteral(POSITIONER_CLI), args);                 \
  QVERIFY((cli).waitForStarted(5000));                               \
  QTRY_VERIFY_WITH_TIMEOUT((emulator).state().value("tc_count").toInt() >= (count), timeoutMs)
