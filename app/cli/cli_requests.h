#pragma once
// From the options of a command to its validated jobs: `run` builds one scenario with
// ps::makeScenario and the overrides, `compare` takes ps::paperScenarios of a figure. Reset
// tunings come from the catalog. Every scenario is validated; the reader keeps the first problem.
#include <QString>

#include "cli/cli_options.h"
#include "cli/cli_reader.h"

namespace ps::cli {

[[nodiscard]] Request buildRunRequest(OptionReader& r);
[[nodiscard]] Request buildCompareRequest(OptionReader& r);

// The log name of a scenario of a paper figure: fig8-pid, fig9-reset-t2, fig10-switching-200Nm.
[[nodiscard]] QString figureLogName(const QString& figure, const Scenario& scenario,
                                    bool payloadInName);

}  // namespace ps::cli
