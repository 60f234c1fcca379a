// positioner-cli: headless experiments on the simulated rig (see cli_app.h).
#include <QCoreApplication>
#include <QTextStream>
#include <cstdio>

#include "cli/cli_app.h"
#include "version/version.h"

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  QCoreApplication::setApplicationName(QStringLiteral("positioner-cli"));
  QCoreApplication::setApplicationVersion(QString::fromStdString(ps::versionText()));
  QTextStream out(stdout);
  QTextStream err(stderr);
  return ps::cli::runCli(QCoreApplication::arguments(), out, err);
}
