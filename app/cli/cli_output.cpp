#include "cli/cli_output.h"

#include <QDir>
#include <QFileInfo>

namespace ps::cli {

void printError(QTextStream& err, const QString& why) {
  err << "positioner-cli: " << why << '\n';
  err.flush();
}

int refuse(QTextStream& err, const QString& why, int exitCode) {
  printError(err, why);
  return exitCode;
}

QString prepareCsvDir(const QString& dir) {
  if (dir.isEmpty()) return {};
  if (const QFileInfo info(dir); info.exists() && !info.isDir())
    return QStringLiteral("--csv-dir ") + dir + QStringLiteral(" is not a folder");
  if (!QDir().mkpath(dir)) return QStringLiteral("cannot create the folder ") + dir;
  return {};
}

}  // namespace ps::cli
