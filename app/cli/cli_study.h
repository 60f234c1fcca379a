#pragma once
// positioner-cli study: outcome rates over many runs (core/experiment/study.h, docs/studies.md).
//   positioner-cli study --plan FILE [--json] [--csv-dir DIR] [--threads N]
//   positioner-cli study --controllers switching,pid [--payloads 411.85,200]
//       [--starts -0.05:0.05:16 | --starts A,B,...] [--seeds 1..3] [--duration 150]
//       [--plant paper-rig] [--json] [--csv-dir DIR] [--threads N]
// Everything is validated before anything runs or any file is written; a progress line goes to
// stderr when it is a terminal.
#include <QStringList>
#include <QTextStream>

#include "devices/formats/presets.h"

namespace ps::cli {

[[nodiscard]] int runStudyCommand(const QStringList& arguments, const PresetCatalog& catalog,
                                  QTextStream& out, QTextStream& err);

}  // namespace ps::cli
