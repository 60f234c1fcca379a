#pragma once
// Runs a binary of ours as a child process, for the suites that test a command line.
#include <QProcess>
#include <QString>
#include <QStringList>

namespace ps::test {

struct ProcessResult {
  int exitCode = -1;  // -1 when the process did not finish normally within the timeout
  QString out;
  QString err;
};

inline ProcessResult runProcess(const QString& program, const QStringList& args,
                                int timeoutMs = 300000) {
  QProcess p;
  p.start(program, args);
  ProcessResult r;
  if (!p.waitForFinished(timeoutMs) || p.exitStatus() != QProcess::NormalExit) return r;
  r.exitCode = p.exitCode();
  r.out = QString::fromUtf8(p.readAllStandardOutput());
  r.err = QString::fromUtf8(p.readAllStandardError());
  return r;
}

}  // namespace ps::test
