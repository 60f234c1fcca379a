#pragma once
// The results of positioner-cli as a readable table or as one JSON document:
//   {"command": "run"|"compare", "scenario": "fig8" (compare), "runs": [{...}, ...]}
// Each run holds controller, tuning (1..4 for reset, else null), plant, payload_nm, theta0_deg,
// setpoint_deg, duration_s, seed, gains, settled, settling_time_s (null unless settled),
// final_error_counts, hunting, jumps, iae_deg_s, peak_current_a, and csv when a log was written.
#include <QByteArray>
#include <QJsonObject>
#include <QString>
#include <vector>

#include "cli/cli_options.h"
#include "experiment/runner.h"

namespace ps::cli {

[[nodiscard]] QJsonObject runJson(const Job& job, const Metrics& metrics);
[[nodiscard]] QByteArray jsonReport(const Request& request, const std::vector<RunResult>& results);
[[nodiscard]] QString textReport(const Request& request, const std::vector<RunResult>& results);

}  // namespace ps::cli
