#pragma once
// What positioner-cli identify prints and writes. The JSON and the CSV folder (--csv-dir) are
// devices/identification_export's, shared with the studio's wizard; the table is the CLI's own.
#include <QByteArray>
#include <QString>
#include <QStringList>
#include <span>

#include "cli/cli_identify.h"
#include "devices/formats/identification_export.h"
#include "identification/identification.h"

namespace ps::cli {

// Every file --csv-dir will hold, in writing order (the summary last).
[[nodiscard]] QStringList identifyCsvPaths(const IdentifyRequest& request);
// Writes them; an empty string, or why a file could not be written.
[[nodiscard]] QString writeIdentifyCsv(const IdentifyRequest& request,
                                       std::span<const SweepPoint> points,
                                       const SweepAnalysis& analysis);

[[nodiscard]] QByteArray identifyJson(const IdentifyRequest& request,
                                      std::span<const SweepPoint> points,
                                      const SweepAnalysis& analysis);
[[nodiscard]] QString identifyText(const IdentifyRequest& request,
                                   std::span<const SweepPoint> points,
                                   const SweepAnalysis& analysis);

}  // namespace ps::cli
