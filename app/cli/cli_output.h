#pragma once
// What every positioner-cli command does the same way at its edges: the one-line error on
// stderr, and the --csv-dir folder made (or refused) before anything runs.
#include <QString>
#include <QTextStream>

namespace ps::cli {

// "positioner-cli: <why>" and a line break on err, flushed.
void printError(QTextStream& err, const QString& why);

// printError, then the exit code, for `return refuse(err, why, kExitUsage);`.
int refuse(QTextStream& err, const QString& why, int exitCode);

// Creates dir for --csv-dir ("" when dir is empty or ready), or says why it cannot be used.
[[nodiscard]] QString prepareCsvDir(const QString& dir);

}  // namespace ps::cli
